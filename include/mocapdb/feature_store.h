// Pose features stored in a Database (spec/features.md section 4): the schema
// section and one section per motion, staged with Database::PutSection so that
// they are committed by the same crash-safe Commit as the motion itself.
//
// The staging functions need a writable Database; the readers borrow a
// Database and return views valid while it is open.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

// A motion's stored features, decoded: spans borrow the section bytes (for a
// section of a Database, valid while the Database is open; read-only). Values may be unaligned to
// 16 but are aligned to 4.
struct FeatureSectionView {
  uint32_t version = 0;              // 1 or 2
  uint64_t content_fingerprint = 0;  // 0 in version 1
  double frame_time = 0.0;
  uint64_t schema_hash = 0;
  uint32_t dimensions = 0;
  uint32_t frame_count = 0;
  uint32_t complete_count = 0;
  uint32_t first_complete = 0;
  std::span<const DimensionStats> stats;  // dimensions
  std::span<const float> values;          // frame_count * dimensions
  std::span<const uint8_t> flags;         // frame_count
};

// The schema stored in `db`; NotFound when it has none, InvalidArgument (naming
// the section) when its text does not parse.
Result<FeatureSchema> LoadFeatureSchema(const Database& db);

// `schema` with its `skeleton key` scopes resolved to the rigs of those
// motions of `db` (FeatureSchema::WithKeyRigs). LoadFeatureSchema does it.
FeatureSchema ResolveKeyScopes(const Database& db, const FeatureSchema& schema);

// The stored schema, or the default schema when there is none.
Result<FeatureSchema> FeatureSchemaOrDefault(const Database& db);

// Stages `schema` as the database's schema. Every motion's features must then
// be staged again (their schema hash changes) before they can be read.
Status StageFeatureSchema(Database* db, const FeatureSchema& schema);

// Extracts the features of `motion` and stages them under `key`.
Status StageMotionFeatures(Database* db, std::string_view key, const Motion& motion,
                           const FeatureSchema& schema);

// Stages the deletion of the features of `key`; Ok when it has none.
Status DeleteMotionFeatures(Database* db, std::string_view key);

// The checked, current features of a stored motion (spec/features.md 4.1 and
// 4.2: the section decoded, its header compared with the motion and `schema`,
// its content fingerprint with the stored motion's, which reads the motion's
// poses once). NotFound naming the motion and saying to run `mocapdb
// features` when it has none or they are stale; Corruption when they (or the
// motion's poses) are damaged.
Result<FeatureSectionView> ReadMotionFeatures(const Database& db, const MotionRef& motion,
                                              const FeatureSchema& schema);

// The same, but compared with `fingerprint` (the content fingerprint the
// motion is known to have, e.g. from a stored pose index whose stamp of the
// motion is unchanged: spec/features.md 7.3) instead of recomputing it from
// the poses: reads the feature section only.
Result<FeatureSectionView> ReadMotionFeaturesOfFingerprint(const Database& db,
                                                           const MotionRef& motion,
                                                           const FeatureSchema& schema,
                                                           uint64_t fingerprint);

// Why a motion cannot be searched (spec/features.md section 4.3), given what
// ReadMotionFeatures returned for it; nullopt when it can. Too short for the
// schema's offsets (no complete frame); or, without current features, what
// `mocapdb features` fails with (a role no rule binds, a frame time that is not
// positive), else the read's message (run mocapdb features). A read that is
// neither Ok nor NotFound (damage) is returned as the error.
Result<std::optional<std::string>> WhyNotSearchable(const Database& db, const MotionRef& motion,
                                                    const FeatureSchema& schema,
                                                    const Result<FeatureSectionView>& read);

// The same under `db`'s stored schema, reading the motion's features: "no
// features (run mocapdb features DB)" when the database has no schema.
Result<std::optional<std::string>> WhyNotSearchable(const Database& db, const MotionRef& motion);

// A motion without searchable features, and why.
struct FeaturelessMotion {
  std::string key;
  std::string reason;
};

// Every motion of `db` that cannot be searched under its stored schema, by key
// (bytewise). Reads every motion's features (and its poses, for the content
// fingerprint). Without a stored schema, every motion (no features).
Result<std::vector<FeaturelessMotion>> MotionsWithoutFeatures(const Database& db);

}  // namespace mocapdb
