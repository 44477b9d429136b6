#include "mocapdb/feature_store.h"

#include <string>

#include "features/feature_section.h"
#include "features/motion_fingerprint.h"

namespace mocapdb {

Result<FeatureSchema> LoadFeatureSchema(const Database& db) {
  MOCAPDB_ASSIGN_OR_RETURN(std::span<const std::byte> bytes, db.Section(kFeatureSchemaSection));
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  MOCAPDB_ASSIGN_OR_RETURN(
      FeatureSchema schema,
      FeatureSchema::Parse(text, db.path() + ": section " + std::string(kFeatureSchemaSection)));
  return ResolveKeyScopes(db, schema);
}

FeatureSchema ResolveKeyScopes(const Database& db, const FeatureSchema& schema) {
  return schema.WithKeyRigs([&](std::string_view key) -> std::optional<uint64_t> {
    // A key the database lacks, or a skeleton it cannot read (an error where the
    // motion itself is read), leaves the scope selecting that key only.
    Result<MotionRef> motion = db.Find(key);
    if (!motion.ok()) return std::nullopt;
    Result<std::shared_ptr<const Skeleton>> skeleton = db.GetSkeleton(*motion);
    if (!skeleton.ok()) return std::nullopt;
    return RigHash(**skeleton);
  });
}

Result<FeatureSchema> FeatureSchemaOrDefault(const Database& db) {
  Result<FeatureSchema> stored = LoadFeatureSchema(db);
  if (!stored.ok() && stored.status().IsNotFound()) return FeatureSchema::Default();
  return stored;
}

Status StageFeatureSchema(Database* db, const FeatureSchema& schema) {
  std::string text = schema.ToText();
  return db->PutSection(kFeatureSchemaSection,
                        {reinterpret_cast<const std::byte*>(text.data()), text.size()});
}

Status StageMotionFeatures(Database* db, std::string_view key, const Motion& motion,
                           const FeatureSchema& schema) {
  MOCAPDB_ASSIGN_OR_RETURN(MotionFeatures features, ExtractFeatures(schema, motion, key));
  std::vector<std::byte> bytes =
      EncodeFeatureSection(key, schema.Hash(), MotionContentFingerprint(motion), features);
  return db->PutSection(FeatureSectionName(key), bytes);
}

Status DeleteMotionFeatures(Database* db, std::string_view key) {
  Status status = db->DeleteSection(FeatureSectionName(key));
  return status.IsNotFound() ? Status::Ok() : status;
}

namespace {

// The section checked as ReadMotionFeatures does, the content fingerprint
// asked of `fingerprint_of` (which may read the poses).
template <class FingerprintOf>
Result<FeatureSectionView> ReadCheckedFeatures(const Database& db, const MotionRef& motion,
                                               const FeatureSchema& schema,
                                               FingerprintOf fingerprint_of) {
  const std::string name = FeatureSectionName(motion.key());
  Result<std::span<const std::byte>> bytes = db.Section(name);
  if (!bytes.ok()) {
    if (bytes.status().IsNotFound()) {
      return Status::NotFound(db.path() + ": motion '" + std::string(motion.key()) +
                              "' has no features (run mocapdb features " + db.path() + ")");
    }
    return bytes.status().WithContext("features of motion '" + std::string(motion.key()) +
                                      "' (section " + name + ")");
  }
  const std::string where = db.path() + ": section " + name;
  MOCAPDB_ASSIGN_OR_RETURN(FeatureSectionView view,
                           DecodeFeatureSection(*bytes, motion.key(), where));
  auto stale = [&](const std::string& why) {
    return Status::NotFound(where + ": the features of motion '" + std::string(motion.key()) +
                            "' are stale (" + why + "; run mocapdb features " + db.path() + ")");
  };
  FeatureSectionExpectation expect{motion.key(), schema.dimensions(), motion.frame_count(),
                                   motion.frame_time(), schema.Hash()};
  if (std::string why = StaleHeaderReason(view, expect); !why.empty()) return stale(why);
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t fingerprint, fingerprint_of());
  if (fingerprint != view.content_fingerprint) {
    return stale("offset 48: computed for other poses than the motion's (it was replaced since)");
  }
  return view;
}

}  // namespace

Result<FeatureSectionView> ReadMotionFeatures(const Database& db, const MotionRef& motion,
                                              const FeatureSchema& schema) {
  return ReadCheckedFeatures(db, motion, schema,
                             [&] { return StoredMotionFingerprint(db, motion); });
}

Result<FeatureSectionView> ReadMotionFeaturesOfFingerprint(const Database& db,
                                                           const MotionRef& motion,
                                                           const FeatureSchema& schema,
                                                           uint64_t fingerprint) {
  return ReadCheckedFeatures(db, motion, schema, [&]() -> Result<uint64_t> { return fingerprint; });
}

}  // namespace mocapdb
