#include "engine/row_scatter.h"

#include <cstring>

#include "base/cpu_features.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace mocapdb::internal {
namespace {

using PairFn = void (*)(const std::byte*, const std::byte*, uint32_t, std::byte*, size_t);

void PairPortable(const std::byte* a, const std::byte* b, uint32_t count, std::byte* out,
                  size_t stride) {
  for (uint32_t i = 0; i < count; ++i, out += stride) {
    std::memcpy(out, a + size_t{i} * 16, 16);
    std::memcpy(out + 16, b + size_t{i} * 16, 16);
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void PairAvx2(const std::byte* a, const std::byte* b,
                                              uint32_t count, std::byte* out, size_t stride) {
  uint32_t i = 0;
  for (; i + 2 <= count; i += 2, out += 2 * stride) {
    // x = [a_i | a_i+1], y = [b_i | b_i+1]  ->  [a_i | b_i], [a_i+1 | b_i+1]
    __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + size_t{i} * 16));
    __m256i y = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + size_t{i} * 16));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_permute2x128_si256(x, y, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + stride),
                        _mm256_permute2x128_si256(x, y, 0x31));
  }
  if (i < count) PairPortable(a + size_t{i} * 16, b + size_t{i} * 16, count - i, out, stride);
}
#endif

template <size_t kBytes>
void FillFramesOf(const std::byte* value, uint32_t count, std::byte* destination, size_t stride) {
  std::byte element[kBytes];
  std::memcpy(element, value, kBytes);
  for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, element, kBytes);
}

PairFn SelectPair() {
#if defined(__x86_64__)
  if (Cpu().avx2) return PairAvx2;
#endif
  return PairPortable;
}

}  // namespace

void CopyFrames(const std::byte* source, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride) {
  if (count == 0) return;
  if (stride == element_bytes) {
    std::memcpy(destination, source, size_t{count} * element_bytes);
  } else if (element_bytes == 16) {
    for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, source + i * 16, 16);
  } else {
    for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, source + i * 12, 12);
  }
}

void FillFrames(const std::byte* value, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride) {
  if (element_bytes == 16) {
    FillFramesOf<16>(value, count, destination, stride);
  } else {
    FillFramesOf<12>(value, count, destination, stride);
  }
}

void ScatterColumnPair16(const std::byte* a, const std::byte* b, uint32_t count, std::byte* out,
                         size_t stride) {
  static const PairFn pair = SelectPair();
  pair(a, b, count, out, stride);
}

}  // namespace mocapdb::internal
