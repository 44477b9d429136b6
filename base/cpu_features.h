// What the CPU can run, asked once: the one place the runtime-dispatched
// kernels (the checksum, the row scatter, CRC-32C) learn whether their SIMD
// version may run. Kernels the compiler dispatches itself (target_clones in
// select/dtw.cc and search/pose_scan.cc) do not ask here.
#pragma once

namespace mocapdb {

struct CpuFeatures {
  bool avx2 = false;
  bool sse42 = false;
};

// The features of this CPU, detected on first use (thread-safe); all false
// off x86-64.
inline const CpuFeatures& Cpu() {
  static const CpuFeatures features = [] {
    CpuFeatures detected;
#if defined(__x86_64__)
    __builtin_cpu_init();
    detected.avx2 = __builtin_cpu_supports("avx2");
    detected.sse42 = __builtin_cpu_supports("sse4.2");
#endif
    return detected;
  }();
  return features;
}

}  // namespace mocapdb
