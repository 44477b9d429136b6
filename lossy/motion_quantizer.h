// The lossy encoder's search (spec/format.md 5.3.3): every varying column of a
// motion quantized per frame block and 16-frame segment, at the lowest bit
// rates it finds for which no virtual vertex of any joint moves farther than
// the bound in any frame (5.3.1), and the error it measured. The bytes are
// written by fragment_codec.h. Internal to lossy/ and engine/.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "lossy/column_coding.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::lossy {

struct LossyParameters {
  double bound = 0.0;  // skeleton units, > 0
  double shell = 0.0;  // skeleton units, > 0
};

struct QuantizedMotion {
  uint32_t block_frames = 1;
  uint32_t block_count = 0;
  std::vector<uint32_t> varying;       // the column of each varying ordinal
  std::vector<ColumnBlockCode> cells;  // [block * varying.size() + ordinal]
  double max_error = 0.0;              // over every joint and frame, skeleton units
  double p99_error = 0.0;              // nearest rank, to within bound / 4096

  const ColumnBlockCode& cell(uint32_t block, uint32_t ordinal) const {
    return cells[size_t{block} * varying.size() + ordinal];
  }
};

// `constant[c]` says which columns (rotations 0..m-1, then translation slots)
// are stored exactly in the header; blocks of `block_frames` frames as the
// layout cuts them. InvalidArgument (naming `key`) for a non-finite value.
Result<QuantizedMotion> QuantizeMotion(const Motion& motion, const std::vector<bool>& constant,
                                       uint32_t block_frames, const LossyParameters& parameters,
                                       std::string_view key);

}  // namespace mocapdb::lossy
