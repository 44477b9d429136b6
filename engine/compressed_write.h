// The writer of compressed motions (spec/format.md 5): every fragment of the
// motion plan filled from the motion (padding frames repeat the last frame,
// which the delta coding turns into zeros), compressed, and described in the
// fragment table. Internal to engine/.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "engine/motion_geometry.h"
#include "format/file_format.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// Appends every fragment's zstd frame to *stored and sets *fragments to their
// descriptors (offsets relative to *stored). InvalidArgument naming `key` when
// a fragment would exceed the 1 GiB limit.
Status WriteCompressedFragments(std::string_view key, const Motion& motion, const Layout& layout,
                                const MotionPlan& plan, const std::vector<bool>& constant,
                                std::vector<file_format::FragmentDesc>* fragments,
                                std::vector<std::byte>* stored);

}  // namespace mocapdb::internal
