// ColumnSpace: where one stored motion's columns lie in the map, copied from
// its checked entry when the motion is found, so that taking a view reads only
// the column's 16-byte descriptor (no entry, no allocation). Internal: filled
// by Database::Find and carried in MotionRef; do not build or change one.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mocapdb::internal {

struct ColumnSpace {
  const std::byte* extent = nullptr;     // the column descriptors start here
  const std::byte* data = nullptr;       // the data region
  const std::byte* constants = nullptr;  // the constants region
  uint64_t data_length = 0;
  uint64_t constants_length = 0;
  uint32_t joint_count = 0;
  uint32_t block_frames = 0;
  uint32_t block_count = 0;
  uint32_t varying_count = 0;
  bool compressed = false;
};

}  // namespace mocapdb::internal
