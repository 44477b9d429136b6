#include "format/checksum.h"

#include <array>
#include <bit>
#include <cstring>

#include "base/cpu_features.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace mocapdb {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the checksum reads little-endian words in place");

alignas(32) constexpr uint64_t kLaneKeys[8] = {
    0x9E3779B185EBCA87ull, 0xC2B2AE3D27D4EB4Full, 0x165667B19E3779F9ull, 0x85EBCA77C2B2AE63ull,
    0x27D4EB2F165667C5ull, 0xD6E8FEB86659FD93ull, 0xFF51AFD7ED558CCDull, 0xC4CEB9FE1A85EC53ull};
constexpr uint64_t kLengthPrime = 0x9FB21C651E98DF25ull;
// What a lane of fresh lanes holds, less the seed, after one stripe whose
// word i is zero (ChecksumOneStripe's padding).
constexpr auto kZeroWordLanes = [] {
  std::array<uint64_t, 8> lanes{};
  for (int i = 0; i < 8; ++i)
    lanes[i] = kLaneKeys[i] + (kLaneKeys[i] & 0xFFFFFFFFull) * (kLaneKeys[i] >> 32);
  return lanes;
}();

struct Lanes {
  uint64_t* acc;
  uint64_t* sum;
  uint64_t* wsum;
};

using AccumulateFn = void (*)(Lanes lanes, const unsigned char* p, size_t stripes);

void AccumulateScalar(Lanes lanes, const unsigned char* p, size_t stripes) {
  for (size_t s = 0; s < stripes; ++s, p += 64) {
    for (int i = 0; i < 8; ++i) {
      uint64_t d;
      std::memcpy(&d, p + 8 * i, 8);
      uint64_t x = d ^ kLaneKeys[i];
      lanes.acc[i] += (x & 0xFFFFFFFFull) * (x >> 32);
      lanes.sum[i] += d;
      lanes.wsum[i] += lanes.sum[i];
    }
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) inline __m256i Load256(const void* p) {
  return _mm256_loadu_si256(static_cast<const __m256i*>(p));
}
__attribute__((target("avx2"))) inline void Store256(void* p, __m256i v) {
  _mm256_storeu_si256(static_cast<__m256i*>(p), v);
}

// The eight lanes of one stream in registers: lanes 0-3 and 4-7 of each array.
struct LaneRegisters {
  __m256i acc0, acc1, sum0, sum1, wsum0, wsum1;
};

__attribute__((target("avx2"))) inline LaneRegisters LoadLanes(Lanes lanes) {
  return LaneRegisters{Load256(lanes.acc),     Load256(lanes.acc + 4), Load256(lanes.sum),
                       Load256(lanes.sum + 4), Load256(lanes.wsum),    Load256(lanes.wsum + 4)};
}

__attribute__((target("avx2"))) inline void StoreLanes(const LaneRegisters& r, Lanes lanes) {
  Store256(lanes.acc, r.acc0);
  Store256(lanes.acc + 4, r.acc1);
  Store256(lanes.sum, r.sum0);
  Store256(lanes.sum + 4, r.sum1);
  Store256(lanes.wsum, r.wsum0);
  Store256(lanes.wsum + 4, r.wsum1);
}

// One 64-byte stripe (d0 = bytes 0-31, d1 = 32-63): AccumulateScalar's arithmetic.
__attribute__((target("avx2"))) inline void AddStripe(LaneRegisters& r, __m256i d0, __m256i d1) {
  const __m256i key0 = Load256(kLaneKeys), key1 = Load256(kLaneKeys + 4);
  __m256i x0 = _mm256_xor_si256(d0, key0);
  __m256i x1 = _mm256_xor_si256(d1, key1);
  r.acc0 = _mm256_add_epi64(r.acc0, _mm256_mul_epu32(x0, _mm256_srli_epi64(x0, 32)));
  r.acc1 = _mm256_add_epi64(r.acc1, _mm256_mul_epu32(x1, _mm256_srli_epi64(x1, 32)));
  r.sum0 = _mm256_add_epi64(r.sum0, d0);
  r.sum1 = _mm256_add_epi64(r.sum1, d1);
  r.wsum0 = _mm256_add_epi64(r.wsum0, r.sum0);
  r.wsum1 = _mm256_add_epi64(r.wsum1, r.sum1);
}

__attribute__((target("avx2"))) void AccumulateAvx2(Lanes lanes, const unsigned char* p,
                                                    size_t stripes) {
  LaneRegisters r = LoadLanes(lanes);
  for (size_t s = 0; s < stripes; ++s, p += 64) AddStripe(r, Load256(p), Load256(p + 32));
  StoreLanes(r, lanes);
}

// Fused variants: each stripe is hashed and stored (contiguous, or as four
// 16-byte elements `stride` apart) while it is in registers.
__attribute__((target("avx2"))) void AccumulateCopyAvx2(Lanes lanes, const unsigned char* p,
                                                        size_t stripes, unsigned char* out,
                                                        size_t stride) {
  LaneRegisters r = LoadLanes(lanes);
  for (size_t s = 0; s < stripes; ++s, p += 64) {
    __m256i d0 = Load256(p);
    __m256i d1 = Load256(p + 32);
    if (stride == 0) {
      Store256(out, d0);
      Store256(out + 32, d1);
      out += 64;
    } else {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm256_castsi256_si128(d0));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + stride), _mm256_extracti128_si256(d0, 1));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 2 * stride), _mm256_castsi256_si128(d1));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 3 * stride),
                       _mm256_extracti128_si256(d1, 1));
      out += 4 * stride;
    }
    AddStripe(r, d0, d1);
  }
  StoreLanes(r, lanes);
}

// Two streams at once: stripe s of a and of b are hashed into their lanes and
// their four 16-byte elements stored side by side in four rows (a 2x2 block
// transpose of 128-bit halves per pair of rows).
__attribute__((target("avx2"))) void AccumulatePairAvx2(Lanes a_lanes, Lanes b_lanes,
                                                        const unsigned char* a,
                                                        const unsigned char* b, size_t stripes,
                                                        unsigned char* out, size_t stride) {
  LaneRegisters ra = LoadLanes(a_lanes);
  LaneRegisters rb = LoadLanes(b_lanes);
  for (size_t s = 0; s < stripes; ++s, a += 64, b += 64, out += 4 * stride) {
    __m256i a0 = Load256(a), a1 = Load256(a + 32);
    __m256i b0 = Load256(b), b1 = Load256(b + 32);
    Store256(out, _mm256_permute2x128_si256(a0, b0, 0x20));
    Store256(out + stride, _mm256_permute2x128_si256(a0, b0, 0x31));
    Store256(out + 2 * stride, _mm256_permute2x128_si256(a1, b1, 0x20));
    Store256(out + 3 * stride, _mm256_permute2x128_si256(a1, b1, 0x31));
    AddStripe(ra, a0, a1);
    AddStripe(rb, b0, b1);
  }
  StoreLanes(ra, a_lanes);
  StoreLanes(rb, b_lanes);
}
#endif

using AccumulateCopyFn = void (*)(Lanes lanes, const unsigned char* p, size_t stripes,
                                  unsigned char* out, size_t stride);
using AccumulatePairFn = void (*)(Lanes a_lanes, Lanes b_lanes, const unsigned char* a,
                                  const unsigned char* b, size_t stripes, unsigned char* out,
                                  size_t stride);

AccumulateFn Accumulate();

void AccumulateCopyPortable(Lanes lanes, const unsigned char* p, size_t stripes, unsigned char* out,
                            size_t stride) {
  Accumulate()(lanes, p, stripes);
  if (stride == 0) {
    std::memcpy(out, p, stripes * 64);
    return;
  }
  for (size_t i = 0; i < stripes * 4; ++i) std::memcpy(out + i * stride, p + i * 16, 16);
}

void AccumulatePairPortable(Lanes a_lanes, Lanes b_lanes, const unsigned char* a,
                            const unsigned char* b, size_t stripes, unsigned char* out,
                            size_t stride) {
  Accumulate()(a_lanes, a, stripes);
  Accumulate()(b_lanes, b, stripes);
  for (size_t i = 0; i < stripes * 4; ++i) {
    std::memcpy(out + i * stride, a + i * 16, 16);
    std::memcpy(out + i * stride + 16, b + i * 16, 16);
  }
}

// The kernels in use, chosen once on first use (not at static
// initialization, which other files' initializers might precede).
struct Kernels {
  AccumulateFn accumulate;
  AccumulateCopyFn copy;
  AccumulatePairFn pair;
};

const Kernels& ChosenKernels() {
  static const Kernels kernels = [] {
#if defined(__x86_64__)
    if (Cpu().avx2) {
      return Kernels{AccumulateAvx2, AccumulateCopyAvx2, AccumulatePairAvx2};
    }
#endif
    return Kernels{AccumulateScalar, AccumulateCopyPortable, AccumulatePairPortable};
  }();
  return kernels;
}

AccumulateFn Accumulate() { return ChosenKernels().accumulate; }
AccumulateCopyFn AccumulateCopy() { return ChosenKernels().copy; }
AccumulatePairFn AccumulatePair() { return ChosenKernels().pair; }

void InitLanes(uint64_t seed, uint64_t* acc, uint64_t* sum, uint64_t* wsum) {
  for (int i = 0; i < 8; ++i) {
    acc[i] = kLaneKeys[i] + seed;
    sum[i] = 0;
    wsum[i] = 0;
  }
}

// A tree of three Mix levels (not a chain of eight), so that short inputs
// such as keys and entries hash in a few tens of cycles.
inline uint64_t MixLanes(uint64_t seed, uint64_t length, const uint64_t* v) {
  uint64_t a[4];
  for (int k = 0; k < 4; ++k) a[k] = Mix64(v[2 * k] + std::rotl(v[2 * k + 1], 31));
  uint64_t b0 = Mix64(a[0] ^ std::rotl(a[1], 17));
  uint64_t b1 = Mix64(a[2] ^ std::rotl(a[3], 17));
  return Mix64((b0 + std::rotl(b1, 23)) ^ seed ^ (length * kLengthPrime));
}

uint64_t Finalize(uint64_t seed, uint64_t length, const uint64_t* acc, const uint64_t* sum,
                  const uint64_t* wsum) {
  uint64_t v[8];
  for (int i = 0; i < 8; ++i) v[i] = acc[i] + std::rotl(sum[i], 29) + std::rotl(wsum[i], 47);
  return MixLanes(seed, length, v);
}

// The n < 8 bytes at p as the low bytes of a little-endian word (zero above),
// read without touching a byte past them: two overlapping loads of 4 bytes,
// or of 1 byte, instead of a variable-length copy.
inline uint64_t LoadTailWord(const unsigned char* p, size_t n) {
  if (n >= 4) {
    uint32_t low, high;
    std::memcpy(&low, p, 4);
    std::memcpy(&high, p + n - 4, 4);
    return uint64_t{low} | uint64_t{high} << (8 * (n - 4));
  }
  if (n == 0) return 0;
  return uint64_t{p[0]} | uint64_t{p[n / 2]} << (8 * (n / 2)) | uint64_t{p[n - 1]} << (8 * (n - 1));
}

// The same value as ChecksumWith for 1 to 64 bytes (one zero-padded stripe
// into fresh lanes, after which sum and wsum both equal the word), computed in
// registers: keys and directory lookups hash a few bytes on every Find, where
// the lane arrays, the dispatched call, a padded copy of the input and their
// store-to-load round trips cost more than the arithmetic. The words are read
// in place, the last partial one by LoadTailWord; the lanes of the zero
// padding words are constants (kZeroWordLanes).
uint64_t ChecksumOneStripe(const void* data, size_t length, uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  auto lane = [seed](size_t i, uint64_t d) {
    const uint64_t x = d ^ kLaneKeys[i];
    return kLaneKeys[i] + seed + (x & 0xFFFFFFFFull) * (x >> 32) + std::rotl(d, 29) +
           std::rotl(d, 47);
  };
  uint64_t v[8];
  for (size_t i = 0; i < 8; ++i) v[i] = kZeroWordLanes[i] + seed;
  const size_t whole = length / 8;
  for (size_t i = 0; i < whole; ++i) {
    uint64_t d;
    std::memcpy(&d, p + 8 * i, 8);
    v[i] = lane(i, d);
  }
  if (length % 8 != 0) v[whole] = lane(whole, LoadTailWord(p + 8 * whole, length % 8));
  return MixLanes(seed, length, v);
}

uint64_t ChecksumWith(AccumulateFn accumulate, const void* data, size_t length, uint64_t seed) {
  uint64_t acc[8], sum[8], wsum[8];
  InitLanes(seed, acc, sum, wsum);
  const auto* p = static_cast<const unsigned char*>(data);
  size_t stripes = length / 64;
  Lanes lanes{acc, sum, wsum};
  if (stripes > 0) accumulate(lanes, p, stripes);
  size_t rest = length % 64;
  if (rest > 0) {
    unsigned char last[64] = {};
    std::memcpy(last, p + stripes * 64, rest);
    accumulate(lanes, last, 1);
  }
  return Finalize(seed, length, acc, sum, wsum);
}

}  // namespace

uint64_t Checksum64(const void* data, size_t length, uint64_t seed) {
  if (length > 0 && length <= 64) return ChecksumOneStripe(data, length, seed);
  return ChecksumWith(Accumulate(), data, length, seed);
}

namespace internal {
uint64_t ChecksumScalarForTest(const void* data, size_t length, uint64_t seed) {
  return ChecksumWith(AccumulateScalar, data, length, seed);
}
}  // namespace internal

void ChecksumStream::Reset(uint64_t seed) {
  InitLanes(seed, acc_, sum_, wsum_);
  seed_ = seed;
  length_ = 0;
  partial_length_ = 0;
}

void ChecksumStream::Update(const void* data, size_t length) {
  const auto* p = static_cast<const unsigned char*>(data);
  length_ += length;
  Lanes lanes{acc_, sum_, wsum_};
  if (partial_length_ > 0) {
    size_t take = 64 - partial_length_;
    if (take > length) take = length;
    std::memcpy(partial_ + partial_length_, p, take);
    partial_length_ += take;
    p += take;
    length -= take;
    if (partial_length_ < 64) return;
    Accumulate()(lanes, partial_, 1);
    partial_length_ = 0;
  }
  size_t stripes = length / 64;
  if (stripes > 0) Accumulate()(lanes, p, stripes);
  size_t rest = length % 64;
  if (rest > 0) {
    std::memcpy(partial_, p + stripes * 64, rest);
    partial_length_ = rest;
  }
}

void ChecksumStream::UpdateAndCopy(const void* data, size_t length, void* out) {
  if (partial_length_ != 0) {
    std::memcpy(out, data, length);
    Update(data, length);
    return;
  }
  size_t whole = length / 64 * 64;
  if (whole > 0) {
    AccumulateCopy()(Lanes{acc_, sum_, wsum_}, static_cast<const unsigned char*>(data), whole / 64,
                     static_cast<unsigned char*>(out), 0);
    length_ += whole;
  }
  if (whole < length) {
    std::memcpy(static_cast<unsigned char*>(out) + whole,
                static_cast<const unsigned char*>(data) + whole, length - whole);
    Update(static_cast<const unsigned char*>(data) + whole, length - whole);
  }
}

void ChecksumStream::UpdateAndScatter16(const void* data, size_t length, void* out, size_t stride) {
  const auto* in = static_cast<const unsigned char*>(data);
  auto* to = static_cast<unsigned char*>(out);
  size_t whole = partial_length_ == 0 ? length / 64 * 64 : 0;
  if (whole > 0) {
    AccumulateCopy()(Lanes{acc_, sum_, wsum_}, in, whole / 64, to, stride);
    length_ += whole;
  }
  for (size_t at = whole; at < length; at += 16) {
    std::memcpy(to + at / 16 * stride, in + at, 16);
  }
  if (whole < length) Update(in + whole, length - whole);
}

void ChecksumStream::UpdatePairAndInterleave16(ChecksumStream& other, const void* a, const void* b,
                                               size_t length, void* out, size_t stride) {
  const auto* pa = static_cast<const unsigned char*>(a);
  const auto* pb = static_cast<const unsigned char*>(b);
  auto* to = static_cast<unsigned char*>(out);
  size_t whole = partial_length_ == 0 && other.partial_length_ == 0 ? length / 64 * 64 : 0;
  if (whole > 0) {
    AccumulatePair()(Lanes{acc_, sum_, wsum_}, Lanes{other.acc_, other.sum_, other.wsum_}, pa, pb,
                     whole / 64, to, stride);
    length_ += whole;
    other.length_ += whole;
  }
  for (size_t at = whole; at < length; at += 16) {
    std::memcpy(to + at / 16 * stride, pa + at, 16);
    std::memcpy(to + at / 16 * stride + 16, pb + at, 16);
  }
  if (whole < length) {
    Update(pa + whole, length - whole);
    other.Update(pb + whole, length - whole);
  }
}

uint64_t ChecksumStream::Finish() const {
  uint64_t acc[8], sum[8], wsum[8];
  std::memcpy(acc, acc_, sizeof(acc));
  std::memcpy(sum, sum_, sizeof(sum));
  std::memcpy(wsum, wsum_, sizeof(wsum));
  if (partial_length_ > 0) {
    unsigned char last[64] = {};
    std::memcpy(last, partial_, partial_length_);
    Accumulate()(Lanes{acc, sum, wsum}, last, 1);
  }
  return Finalize(seed_, length_, acc, sum, wsum);
}

}  // namespace mocapdb
