// Helpers for the engine and reliability tests: random motions with the features the format
// must handle (constant columns, translated non-root joints, odd sizes), the
// list of layouts every property is checked in, and bitwise comparisons.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"

namespace mocapdb::testing {

struct RandomMotionOptions {
  uint32_t min_joints = 1;
  uint32_t max_joints = 12;
  uint32_t min_frames = 0;
  uint32_t max_frames = 300;
  double constant_chance = 0.3;  // per column
};

// A deterministic random motion: joint 0 with 6 channels (or 3 rotation
// channels), some other joints with position channels, random unit rotations.
Motion RandomMotion(uint64_t seed, const RandomMotionOptions& options = {});

// A small fixed skeleton: 3 joints, the root translated.
std::shared_ptr<const Skeleton> ThreeJointSkeleton();

// Every layout the properties are checked in: full, frame:1, frame:10,
// frame:200, joint, joint-frame:1, joint-frame:10, and zstd variants.
std::vector<Layout> AllLayouts();
Layout MakeLayout(const std::string& mode, const std::string& compression = "none");

// Bitwise equality (NaN and -0.0 included).
bool SameBits(const Quat& a, const Quat& b);
bool SameBits(const Vec3& a, const Vec3& b);

// Checks that `actual` holds frames [range.begin, range.end) of `expected`,
// bit for bit, with an equal skeleton and frame time.
void ExpectSameFrames(const Motion& expected, FrameRange range, const Motion& actual);

// prefix + decimal i (built by appending: GCC 12 warns falsely on "lit" + string).
std::string NumberedKey(std::string_view prefix, uint64_t i);

// The mappings of this process of the file at `path`, including files that a
// compaction renamed another over ("PATH (deleted)"), from /proc/self/maps.
struct FileMappings {
  size_t count = 0;
  uint64_t bytes = 0;
  std::vector<uint64_t> inodes;
};
FileMappings MappingsOfFile(const std::filesystem::path& path);

// Opens (creating) a database for writing; fails the test if it cannot.
std::unique_ptr<Database> OpenWriter(const std::filesystem::path& path);
std::unique_ptr<Database> OpenReader(const std::filesystem::path& path);

}  // namespace mocapdb::testing
