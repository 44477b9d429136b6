// Compression 1 of spec/format.md section 5.2: per fragment, each chunk's
// u32 lanes XOR-coded against the previous frame and byte-shuffled into
// planes, then one zstd frame.
// Internal to engine/.
//
// Thread safety: both functions may run on many threads at once; each thread
// keeps its own zstd context and scratch (thread_local), so a steady stream of
// decompressions allocates nothing.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "engine/motion_geometry.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// Compresses one raw fragment (shape.raw_size() bytes laid out as in spec
// 3.7) and appends the zstd frame to *out.
Status CompressFragment(std::span<const std::byte> raw, const FragmentShape& shape, int level,
                        std::vector<std::byte>* out);

// Inverts CompressFragment into `raw` (shape.raw_size() bytes; only the
// elements are written: alignment padding and last-block padding frames are
// left as they were). The zstd
// frame must decompress to exactly shape.stream_size() bytes. `where` names
// the fragment in error messages.
Status DecompressFragment(std::span<const std::byte> stored, const FragmentShape& shape,
                          std::span<std::byte> raw, const std::string& where);

}  // namespace mocapdb::internal
