// Internal to the BVH reader: the frame lines after "Frame Time:", parsed and
// converted to quaternions and translations in the same pass.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bvh/bvh_lexer_internal.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::bvh_internal {

// Reads every frame line from the lexer's position to the end of the input
// into motion->rotations, motion->translations and motion->frame_count.
// `declared` is the Frames: count at `declared_at`; a disagreement with the
// data is a warning, the data wins. Storage is reserved from what the
// remaining bytes can hold, never from `declared` alone.
// REQUIRES: motion->skeleton is set; the lexer is at the start of a line.
Status ReadFrames(Lexer& lexer, uint64_t declared, const Token& declared_at, Motion* motion,
                  std::vector<std::string>* warnings);

}  // namespace mocapdb::bvh_internal
