// numpy's .npz of a motion (spec/interchange.md section 4): a stored zip of
// .npy 1.0 arrays, no pickled object, so numpy.load(allow_pickle=False) reads it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "interchange/units.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"

namespace mocapdb::interchange {

// One .npy 1.0 file: `descr` a numpy type string ("<f4"), `data` the C-order bytes.
std::string NpyArray(std::string_view descr, const std::vector<size_t>& shape,
                     std::string_view data);

Result<std::string> EncodeNpz(const Motion& motion, const MotionFileOptions& options,
                              const AppliedUnit& unit);

}  // namespace mocapdb::interchange
