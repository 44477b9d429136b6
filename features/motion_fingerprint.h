// The content fingerprint of a motion (spec/features.md section 4.2): a hash of
// its poses and skeleton, stored in its feature section so that features
// computed for another motion under the same key (a replacing Put of the same
// length and rate) are seen as stale. It depends on the data only, never on
// the storage: Relayout, compression and Compact keep it.
#pragma once

#include <cstdint>

#include "mocapdb/database.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

// The fingerprint of a motion in memory (what a writer stages).
uint64_t MotionContentFingerprint(const Motion& motion);

// The fingerprint of a stored motion, recomputed from its poses (one pass,
// checksums verified: damage is Corruption, never a fingerprint).
Result<uint64_t> StoredMotionFingerprint(const Database& db, const MotionRef& motion);

}  // namespace mocapdb
