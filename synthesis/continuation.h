// Joining one motion chunk onto the end of another, the motion synthesis
// loop's splice (spec/selection.md, "Synthesis"):
//
// - Heading: the chunk is turned about the vertical axis (+Y, BVH's up) so
//   that its first root heading equals the output's last one; its root
//   rotations and its horizontal root trajectory turn with it.
// - Root position: the chunk's horizontal trajectory is moved to continue from
//   the output's last root position plus the output's last step, so the
//   character walks on instead of jumping back to the clip's origin. Height
//   differences are blended out over the crossfade instead (the ground stays
//   where each clip put it).
// - Rotations: over the first `crossfade_frames` frames of the chunk, every
//   joint carries a fading share of the offset between the output's last pose
//   and the chunk's first, slerped from the whole offset towards none:
//     out(f, j) = slerp(identity, delta_j, 1 - (f+1)/(F+1)) * chunk(f, j),
//     delta_j = output_last(j) * conj(chunk_first(j))
//   so the first appended frame is already near the output's last pose and the
//   chunk's own motion takes over by frame F.
// The heading of a rotation is the angle about +Y of its rotated +Z (the
// facing direction of a CMU-like skeleton).
#pragma once

#include <cstdint>

#include "mocapdb/motion.h"
#include "mocapdb/quaternion.h"
#include "motion/rotation.h"

namespace mocapdb {

// Appends `chunk` to `*output` as described above.
// REQUIRES: both have structurally equal skeletons; output->frame_count >= 1.
void AppendContinuation(const Motion& chunk, uint32_t crossfade_frames, Motion* output);

// The heading of a rotation in radians, atan2(x, z) of its rotated +Z; 0 when
// that vector is vertical.
double Heading(const Quat& q);

// The rotation by `radians` about +Y.
Quat RotationAboutY(double radians);

}  // namespace mocapdb
