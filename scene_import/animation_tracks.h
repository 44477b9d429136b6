// One animation's node channels as sorted tracks in double precision, the frame grid they are
// sampled at, and a node's local transform at a time: spec/scene-import.md section 5.
// Internal to scene_import/.
#pragma once

#include <assimp/anim.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::scene_internal {

template <typename Value>
struct Key {
  double time = 0;
  Value value;
};

// The channel of one node; an empty track leaves that part of the rest transform.
struct NodeTrack {
  std::vector<Key<Eigen::Vector3d>> positions;
  std::vector<Key<Eigen::Quaterniond>> rotations;
  std::vector<Key<Eigen::Vector3d>> scales;

  bool HoldsOneValue() const;
};

// Frames at first + i * interval ticks, i < count.
struct FrameGrid {
  double first = 0;
  double interval = 0;  // ticks; 0 when every key is at one time
  uint64_t count = 0;
  uint64_t off_grid = 0;   // distinct key times more than 1e-3 interval off the grid
  uint64_t key_times = 0;  // distinct key times
  double Time(uint64_t frame) const { return first + static_cast<double>(frame) * interval; }
};

// A node's own transform, and its parts for a track to replace.
struct RestTransform {
  Eigen::Affine3d matrix;
  Eigen::Vector3d translation;
  Eigen::Quaterniond rotation;
  Eigen::Vector3d scale;
};
RestTransform MakeRest(const aiMatrix4x4& matrix);

// Reads a channel's keys, sorted by time. InvalidArgument naming the node for a key that is
// not finite (or a rotation of length 0).
Result<NodeTrack> ReadTrack(const aiNodeAnim& channel, const std::string& source_name);

// The grid of spec/scene-import.md section 5 over every key time of `tracks`.
// REQUIRES: at least one track has a key.
FrameGrid GridOf(const std::vector<const NodeTrack*>& tracks);

// The node's local transform at `time`: its rest transform with each part the track has replaced by
// the track's value (positions and scales linearly, rotations by slerp, held before the first and
// after the last key).
Eigen::Affine3d LocalTransformAt(const RestTransform& rest, const NodeTrack& track, double time);

}  // namespace mocapdb::scene_internal
