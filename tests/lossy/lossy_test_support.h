// Motions of the shapes the lossy encoding must bound (deep chains, long
// offsets, fast spins, constant joints) and an independent forward kinematics
// for its error: rotation matrices in binary64, written here and not taken from
// lossy/ or motion/, so that the encoder is checked by arithmetic it does not share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocapdb/motion.h"

namespace mocapdb::testing {

enum class LossyShape { kDeepChain, kLongOffsets, kFastSpins, kConstantJoints, kBranchy };
std::string ShapeName(LossyShape shape);

// A deterministic motion of `shape`, `frames` frames, root translated.
Motion LossyShapeMotion(LossyShape shape, uint32_t frames, uint64_t seed);

// Per frame and joint (frame-major), the largest displacement of the joint's
// three virtual vertices at `shell` along its axes between `source` and
// `decoded` (spec/format.md 5.3.1).
std::vector<double> VirtualVertexErrors(const Motion& source, const Motion& decoded, double shell);

}  // namespace mocapdb::testing
