// The pose index stored in its Database (spec/features.md section 7): the
// writer's half. PoseIndex::Open maps a stored index when it is current and
// builds one from every motion's features otherwise; StagePoseIndex stores the
// index of the committed state, re-reading only the motions that changed
// since the index it replaces.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/status.h"

namespace mocapdb {

// What StagePoseIndex did.
struct PoseIndexRebuild {
  // Motions whose features were read and checked in full (their content
  // fingerprint recomputed from their poses): new, changed since the stored
  // index, left out by it, or every motion when there was no usable one. By key.
  std::vector<std::string> reread;
  // Motions taken over from the stored index: unchanged (equal stamp), so their
  // feature sections were read without reading their poses.
  uint64_t reused = 0;
  // Why no stored index could be reused (none, another schema, damaged: the
  // error), or empty.
  std::string note;
  // The motions the staged index leaves out, and why (spec/features.md 4.3), by key.
  std::vector<FeaturelessMotion> left_out;
};

// Every motion of `db` that cannot be searched, and why, by key: what
// PoseIndex::Open's left_out() says (from the stored index when it is current,
// reading no motion), or MotionsWithoutFeatures without a schema.
Result<std::vector<FeaturelessMotion>> LeftOutMotions(const Database& db);

// `check --repair`'s part: when the stored pose index is damaged (its section
// checksum, or what Open checks), stages a new one and commits it. True when
// it did; false when the index is sound or there is none.
// REQUIRES: `db` open for writing.
Result<bool> RepairPoseIndex(Database* db);

// For each motion of `db` that the stored pose index holds unchanged (its stamp
// equal to the motion's now) and indexed, the content fingerprint of the
// features it indexed: ReadMotionFeaturesOfFingerprint checks such a motion's
// features without reading its poses. Empty without a usable stored index
// (none, another schema than the stored one, damaged).
Result<std::map<std::string, uint64_t, std::less<>>> StoredIndexFingerprints(const Database& db);

// Stages the section `features.pose-index` for `db`'s committed state (the
// caller commits it): every motion with current features indexed, every other
// listed with its reason (as PoseIndex::Open would). A database without a
// feature schema gets its section deleted. A damaged stored index is not an
// error here: it is replaced (the note says so); damaged features are.
// The index records the generation it was built from, and a reader takes it
// as current without checking each motion when the state it reads is the next
// one (spec/features.md 7.4): so commit it right away, with nothing else staged
// after it. A staged motion change is refused (InvalidArgument).
// REQUIRES: `db` open for writing.
Result<PoseIndexRebuild> StagePoseIndex(Database* db);

}  // namespace mocapdb
