// The executor of a read plan for compressed motions (Database::Get): the
// fragments holding the asked frames and joints, each checked (when
// verifying) and decompressed once into per-thread scratch, then the asked
// frames of its chunks copied out. Internal to engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/motion_access.h"
#include "engine/read_plan.h"

namespace mocapdb::internal {

// Runs scratch.plan (made by PlanRead). REQUIRES: !scratch.plan.empty().
Status ReadCompressed(const MotionAccess& motion, ReadScratch& scratch);

// The varying rotation and translation columns of a motion: the shapes of its
// fragments follow from them.
struct VaryingCounts {
  uint32_t quats = 0;
  uint32_t vecs = 0;
};
VaryingCounts CountVarying(const MotionAccess& motion);

// The shape of the fragment of joint `joint` (any joint when fragments are
// not one joint's) of a checked motion.
FragmentShape ShapeOfStoredFragment(const MotionAccess& motion, uint32_t joint,
                                    const VaryingCounts& counts);

// Reads fragment `index`'s descriptor into *desc and its stored bytes into
// *stored, both checked: its size against `shape`, its bytes against the data
// region (not its checksum).
Status LocateFragment(const MotionAccess& motion, uint32_t index, const FragmentShape& shape,
                      file_format::FragmentDesc* desc, std::span<const std::byte>* stored);

// Loads fragment `index` (of joint `joint`) into *raw: its size checked
// against the layout, its stored bytes against the data region and (when
// `verify`) its checksum, then decompressed (or, lossy, decoded whole).
Status LoadFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                    const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw);

}  // namespace mocapdb::internal
