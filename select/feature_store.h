// Feature storage in a Database (spec/features.md section 4): the schema
// section and one section per motion, staged with Database::PutSection so that
// they are committed by the same crash-safe Commit as the motion itself.
//
// The staging functions need a writable Database; the readers borrow a
// Database and return views valid while it is open.
#pragma once

#include <string_view>

#include "mocapdb/database.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"
#include "select/feature_section.h"

namespace mocapdb {

// The schema stored in `db`; NotFound when it has none, InvalidArgument (naming
// the section) when its text does not parse.
Result<FeatureSchema> LoadFeatureSchema(const Database& db);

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

}  // namespace mocapdb
