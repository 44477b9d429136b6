// Random and constructed rotations for the selection tests.
#pragma once

#include <cmath>

#include "generated_corpus/splitmix.h"
#include "mocapdb/motion_window.h"
#include "mocapdb/quaternion.h"

namespace mocapdb::testing {

// The rotation by `angle` radians about the axis (x, y, z), canonical.
inline Quat AxisAngle(double x, double y, double z, double angle) {
  double n = std::sqrt(x * x + y * y + z * z);
  double s = std::sin(angle / 2) / n;
  return Canonical(Quat{static_cast<float>(std::cos(angle / 2)), static_cast<float>(x * s),
                        static_cast<float>(y * s), static_cast<float>(z * s)});
}

// Uniform on the rotation group (Shoemake), canonical.
inline Quat RandomUnitQuat(synth::SplitMix64& rng) {
  constexpr double kTwoPi = 6.283185307179586;
  double u1 = rng.Unit(), u2 = rng.Unit() * kTwoPi, u3 = rng.Unit() * kTwoPi;
  double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Canonical(
      Normalized(Quat{static_cast<float>(a * std::sin(u2)), static_cast<float>(a * std::cos(u2)),
                      static_cast<float>(b * std::sin(u3)), static_cast<float>(b * std::cos(u3))}));
}

// A window of random rotations, each a small random step from a random start
// when `smooth`, independent otherwise.
inline void RandomWindow(synth::SplitMix64& rng, uint32_t frames, uint32_t joints, bool smooth,
                         MotionWindow* window) {
  window->Reset(frames, joints);
  for (uint32_t j = 0; j < joints; ++j) {
    Quat q = RandomUnitQuat(rng);
    for (uint32_t f = 0; f < frames; ++f) {
      if (smooth) {
        q = Canonical(
            Normalized(Multiply(q, AxisAngle(rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                                             rng.Uniform(-1, 1) + 1e-3, rng.Uniform(0, 0.05)))));
      } else {
        q = RandomUnitQuat(rng);
      }
      window->Set(j, f, q);
    }
  }
}

}  // namespace mocapdb::testing
