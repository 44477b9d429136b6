// The executor of a read plan for compressed motions (Database::Get): the
// fragments holding the asked frames and joints, each checked (when
// verifying) and decompressed once into per-thread scratch, then the asked
// frames of its chunks copied out. Internal to engine/.
#pragma once

#include <cstddef>
#include <cstdint>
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

// Loads fragment `index` (of joint `joint`) into *raw: its size checked
// against the layout, its stored bytes against the data region and (when
// `verify`) its checksum, then decompressed.
Status LoadFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                    const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw);

}  // namespace mocapdb::internal
