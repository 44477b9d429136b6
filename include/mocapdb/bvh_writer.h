// Writes a Motion (or a frame range of it) as BVH text in its skeleton's
// original channel layout: each joint's channels in their file order, rotations
// converted back to Euler degrees in that order, End Sites restored.
// Import -> export -> import reproduces every rotation within 1e-5 rad and every
// position within 1e-4 units, with the same Frame Time and frame count.
#pragma once

#include <string>

#include "mocapdb/motion.h"
#include "mocapdb/output_file.h"
#include "mocapdb/status.h"

namespace mocapdb {

// Appends the BVH text of frames [range.begin, range.end) to *out.
// REQUIRES: range.end <= motion.frame_count.
Status WriteBvh(const Motion& motion, FrameRange range, std::string* out);

// Writes all frames (or `range`) to `path` as an output file
// (format/output_file.h: a regular file only, through a temporary and an
// atomic rename; an existing file only with options.overwrite).
Status WriteBvhFile(const Motion& motion, const std::string& path,
                    const OutputFileOptions& options = {});
Status WriteBvhFile(const Motion& motion, FrameRange range, const std::string& path,
                    const OutputFileOptions& options = {});

}  // namespace mocapdb
