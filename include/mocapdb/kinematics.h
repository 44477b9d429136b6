// World joint positions and rotations by forward kinematics, for a frame range
// and any joint subset of an in-memory Motion or of a stored motion.
//
// The rule (spec/interchange.md section 1): per joint j with parent p,
//   world_rotation[j] = world_rotation[p] * local_rotation(f, j)
//   world_position[j] = world_position[p] + Rotate(world_rotation[p], local_translation(f, j))
// where a root's parent is the identity at the origin and local_translation is
// the OFFSET with each axis that has a position channel replaced by the channel
// value (spec/bvh.md section 5). Positions are in the skeleton's units;
// rotations follow quaternion.h (w, x, y, z; not canonicalized). Arithmetic is
// float32. One implementation (motion/kinematics.cc) serves these functions,
// the pose features, foot sliding, path synthesis and every exporter.
//
// A subset costs the subset and its ancestors. Output is frame-major:
// positions[(f - frames.begin) * joints + i] is joint request.joints[i] (or
// joint i when joints is empty) in frame f. Thread-safe; nothing is shared.
#pragma once

#include <cstdint>
#include <span>

#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

class Database;   // database.h
class MotionRef;  // database.h

struct WorldPoseRequest {
  FrameRange frames;                 // REQUIRES: frames.end <= frame count
  std::span<const uint32_t> joints;  // joint indices in the order wanted; empty = all
};

// Caller-owned output; either span may be empty to skip it. Each non-empty one
// has exactly frames.size() * (joints.size(), or joint count when empty) entries.
struct WorldPoseBuffer {
  std::span<Vec3> positions;
  std::span<Quat> rotations;
};

// World poses of an in-memory motion. InvalidArgument for a frame range past the
// motion, a joint index out of range or a buffer of the wrong size.
Status ComputeWorldPoses(const Motion& motion, const WorldPoseRequest& request,
                         const WorldPoseBuffer& out);

// World poses of a stored motion, read through Database::Get (checksums
// verified: damage is Corruption) in batches, so memory follows the batch and
// the chain, never the motion. Implemented in interchange/ (it needs the engine).
Status ComputeWorldPoses(const Database& db, const MotionRef& motion,
                         const WorldPoseRequest& request, const WorldPoseBuffer& out);

}  // namespace mocapdb
