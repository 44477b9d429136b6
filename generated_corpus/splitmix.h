// SplitMix64: a tiny deterministic generator for the synthetic corpus. Unlike
// std:: distributions its output is the same on every platform and standard
// library, so a seed names one corpus everywhere.
#pragma once

#include <cstdint>

namespace mocapdb::synth {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 bits.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Uniform in [0, n). REQUIRES: n > 0.
  uint32_t Below(uint32_t n) { return static_cast<uint32_t>((Next() >> 32) * n >> 32); }
  bool Chance(double p) { return Unit() < p; }

 private:
  uint64_t state_;
};

// A seed for item `index` of a corpus made from `seed`: independent streams.
inline uint64_t DeriveSeed(uint64_t seed, uint64_t index) {
  SplitMix64 mix(seed ^ (index * 0xD1B54A32D192ED03ull));
  mix.Next();
  return mix.Next();
}

}  // namespace mocapdb::synth
