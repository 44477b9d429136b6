// The mocapdb checksum H (spec/format.md section 4): a 64-bit hash over eight
// independent u64 lanes, fast enough to verify data at memory speed (SSE2/AVX2
// process a 64-byte stripe in one or two vector steps; the implementation is
// chosen at run time and always gives the value of the scalar definition).
// It detects damage; it is not an authenticator.
//
// Thread safety: the functions are pure; a ChecksumStream is a value owned by
// one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mocapdb {

// The seeds of spec/format.md section 4.2: one per kind of structure, so that
// bytes of one kind never verify as another.
enum class ChecksumSeed : uint64_t {
  kSuperblock = 1,
  kTable = 2,
  kKey = 3,
  kEntry = 4,
  kHeader = 5,
  kChunk = 6,
  kFragment = 7,
  kSkeleton = 8,
  kSection = 9,
};

// The finalizer of spec section 4.3 (a bijection on u64).
inline uint64_t Mix64(uint64_t x) {
  x ^= x >> 33;
  x *= 0xFF51AFD7ED558CCDull;
  x ^= x >> 33;
  x *= 0xC4CEB9FE1A85EC53ull;
  x ^= x >> 33;
  return x;
}

// H(data[0, length), seed).
uint64_t Checksum64(const void* data, size_t length, uint64_t seed);
inline uint64_t Checksum64(const void* data, size_t length, ChecksumSeed seed) {
  return Checksum64(data, length, static_cast<uint64_t>(seed));
}

// H computed over input given in pieces: Update(a); Update(b) equals
// Checksum64(a + b). Pieces whose lengths are multiples of 64 bytes are hashed
// in place without buffering.
class ChecksumStream {
 public:
  explicit ChecksumStream(uint64_t seed = 0) { Reset(seed); }
  void Reset(uint64_t seed);
  void Update(const void* data, size_t length);
  // Update(data, length) that also copies the bytes to `out`, in the same pass
  // over them (verification fused with the copy: the bytes are loaded once).
  void UpdateAndCopy(const void* data, size_t length, void* out);
  // Update(data, length) that also scatters the 16-byte elements of data to
  // out, out + stride, out + 2 * stride, ... (a column into frame-major rows).
  // REQUIRES: length % 16 == 0; the destinations do not overlap data.
  void UpdateAndScatter16(const void* data, size_t length, void* out, size_t stride);
  // Update(a, length) on this stream and other.Update(b, length), fused with
  // writing the 16-byte elements of a and b side by side into rows: element i
  // of a to out + i * stride, of b to out + i * stride + 16 (two joints'
  // columns into frame-major rows, in one pass over the bytes).
  // REQUIRES: length % 16 == 0; &other != this; no overlap with the output.
  void UpdatePairAndInterleave16(ChecksumStream& other, const void* a, const void* b, size_t length,
                                 void* out, size_t stride);
  uint64_t Finish() const;

 private:
  uint64_t acc_[8];
  uint64_t sum_[8];
  uint64_t wsum_[8];
  uint64_t seed_ = 0;
  uint64_t length_ = 0;
  unsigned char partial_[64];
  size_t partial_length_ = 0;
};

namespace internal {
// The portable definition, exposed for the test that pins the dispatched
// implementation to it.
uint64_t ChecksumScalarForTest(const void* data, size_t length, uint64_t seed);
}  // namespace internal

}  // namespace mocapdb
