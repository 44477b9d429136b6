// The writer of lossy motions (spec/format.md 5.3): the bound resolved to the
// skeleton's units, the motion quantized by lossy/motion_quantizer.h, every
// fragment of the motion plan written by lossy/fragment_codec.h and described
// in the fragment table, and the lossy record (3.4.2) filled in. Internal to
// engine/.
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

// Appends every fragment to *stored, sets *fragments to their descriptors
// (offsets relative to *stored) and *record to the bound and the measured
// error. `inherited` (a relayout from a lossy motion: its record) is added to
// the measured error. InvalidArgument naming `key` for a bound that cannot be
// resolved or a value that is not finite.
Status WriteLossyFragments(std::string_view key, const Motion& motion, const Layout& layout,
                           const MotionPlan& plan, const std::vector<bool>& constant,
                           const file_format::LossyRecord* inherited,
                           std::vector<file_format::FragmentDesc>* fragments,
                           std::vector<std::byte>* stored, file_format::LossyRecord* record);

}  // namespace mocapdb::internal
