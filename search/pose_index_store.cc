// PoseIndex::Open (the stored index when current, else one built from every
// motion's features) and StagePoseIndex (spec/features.md section 7).
#include "mocapdb/pose_index_store.h"

#include <algorithm>

#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index.h"
#include "search/pose_index_from_features_internal.h"
#include "search/pose_index_impl_internal.h"
#include "search/pose_index_section_internal.h"

namespace mocapdb {
namespace {

using internal::DecodedPoseIndex;
using internal::kPoseIndexSection;
using internal::PoseIndexStore;
using internal::StoredMotionStamp;

std::string Where(const Database& db) {
  return db.path() + ": section " + std::string(kPoseIndexSection);
}

const StoredMotionStamp* FindStamp(const DecodedPoseIndex& decoded, std::string_view key) {
  auto it = std::lower_bound(
      decoded.stamps.begin(), decoded.stamps.end(), key,
      [](const StoredMotionStamp& stamp, std::string_view wanted) { return stamp.key < wanted; });
  return it != decoded.stamps.end() && it->key == key ? &*it : nullptr;
}

// Why the decoded index no longer describes `snapshot`'s motions, or "".
// Reads each motion's entry and chunk checksums, no frame.
Result<std::string> StaleReason(const Database& db, const DatabaseSnapshot& snapshot,
                                const DecodedPoseIndex& decoded) {
  std::string why;
  uint64_t motions = 0;
  Status failure;
  Status listed = db.ForEachMotion(
      [&](const MotionRef& ref) {
        ++motions;
        if (!why.empty() || !failure.ok()) return;
        const StoredMotionStamp* stamp = FindStamp(decoded, ref.key());
        if (stamp == nullptr) {
          why = "motion '" + std::string(ref.key()) + "' was added since";
          return;
        }
        Result<uint64_t> now = db.StoredContentChecksum(ref);
        if (!now.ok()) {
          failure = now.status();
        } else if (*now != stamp->stamp) {
          why = "motion '" + std::string(ref.key()) + "' was replaced or relaid out since";
        }
      },
      snapshot);
  MOCAPDB_RETURN_IF_ERROR(failure);
  MOCAPDB_RETURN_IF_ERROR(listed);
  if (why.empty() && motions != decoded.stamps.size()) why = "motions were deleted since";
  return why;
}

// The motion table of the stored index, for reuse by a writer: empty (and
// *note saying why) when there is none, it is damaged or of another schema.
Result<DecodedPoseIndex> ReusableStamps(const Database& db, const DatabaseSnapshot& snapshot,
                                        const FeatureSchema& schema, std::string* note) {
  Result<std::span<const std::byte>> bytes = db.SectionUnverified(kPoseIndexSection, snapshot);
  if (bytes.status().IsNotFound()) {
    *note = "no stored pose index";
    return DecodedPoseIndex{};
  }
  MOCAPDB_RETURN_IF_ERROR(bytes.status());
  DecodedPoseIndex decoded;
  Result<std::unique_ptr<PoseIndex>> stored =
      PoseIndexStore::Decode(*bytes, schema, Where(db), &decoded);
  if (!stored.ok()) {
    *note = stored.status().message();
    return DecodedPoseIndex{};
  }
  if (decoded.schema_hash != schema.Hash()) {
    *note = "the stored pose index was computed with another schema";
    return DecodedPoseIndex{};
  }
  return decoded;
}

void AttachPhases(const Database& db, PoseIndex* index) { PoseIndexStore::ImplOf(*index).db = &db; }

}  // namespace

Result<std::unique_ptr<PoseIndex>> PoseIndex::Open(const Database& db) {
  Result<FeatureSchema> schema = LoadFeatureSchema(db);
  if (schema.status().IsNotFound()) {
    return Status::NotFound(db.path() + ": no features (run mocapdb features " + db.path() + ")");
  }
  MOCAPDB_RETURN_IF_ERROR(schema.status());
  DatabaseSnapshot snapshot = db.GetSnapshot();
  Result<std::span<const std::byte>> bytes = db.SectionUnverified(kPoseIndexSection, snapshot);
  std::string note;
  if (bytes.ok()) {
    DecodedPoseIndex decoded;
    MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<PoseIndex> stored,
                             PoseIndexStore::Decode(*bytes, *schema, Where(db), &decoded));
    // Committed by the very next commit after the state it was built from
    // (section 7.3): nothing can have changed. Otherwise each motion's stamp says.
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t generation, db.Generation(snapshot));
    MOCAPDB_ASSIGN_OR_RETURN(
        std::string stale,
        decoded.schema_hash != schema->Hash() ? Result<std::string>("the schema was changed since")
        : generation == decoded.built_generation + 1 ? Result<std::string>("")
                                                     : StaleReason(db, snapshot, decoded));
    if (stale.empty()) {
      PoseIndexStore::ImplOf(*stored).held.emplace(std::move(snapshot));
      AttachPhases(db, stored.get());
      return stored;
    }
    note = "the stored pose index is stale (" + stale + ")";
  } else if (bytes.status().IsNotFound()) {
    note = "no stored pose index";
  } else {
    return bytes.status();
  }
  MOCAPDB_ASSIGN_OR_RETURN(
      internal::IndexFromFeatures built,
      internal::BuildIndexFromFeatures(db, snapshot, *schema,
                                       [](std::string_view, uint64_t) { return std::nullopt; }));
  PoseIndexStore::ImplOf(*built.index).open_note =
      note + ": built from every motion's features at open (run mocapdb features " + db.path() +
      " to store it)";
  AttachPhases(db, built.index.get());
  return std::move(built.index);
}

Result<PoseIndexRebuild> StagePoseIndex(Database* db) {
  PoseIndexRebuild rebuild;
  Result<FeatureSchema> schema = LoadFeatureSchema(*db);
  if (schema.status().IsNotFound()) {
    Status deleted = db->DeleteSection(kPoseIndexSection);
    if (!deleted.ok() && !deleted.IsNotFound()) return deleted;
    return rebuild;
  }
  MOCAPDB_RETURN_IF_ERROR(schema.status());
  if (db->HasStagedMotionChanges()) {
    return Status::InvalidArgument(db->path() +
                                   ": the pose index is built from the committed motions: commit "
                                   "the staged Put, Delete or Relayout first");
  }
  DatabaseSnapshot snapshot = db->GetSnapshot();
  MOCAPDB_ASSIGN_OR_RETURN(const uint64_t generation, db->Generation(snapshot));
  MOCAPDB_ASSIGN_OR_RETURN(DecodedPoseIndex decoded,
                           ReusableStamps(*db, snapshot, *schema, &rebuild.note));
  // An unchanged motion the old index held keeps its vouched fingerprint; a
  // left-out one is read again (its features may have been computed since).
  auto vouched = [&](std::string_view key, uint64_t stamp) -> std::optional<uint64_t> {
    const StoredMotionStamp* old = FindStamp(decoded, key);
    if (old == nullptr || old->stamp != stamp || old->fingerprint == 0) return std::nullopt;
    return old->fingerprint;
  };
  MOCAPDB_ASSIGN_OR_RETURN(internal::IndexFromFeatures built,
                           internal::BuildIndexFromFeatures(*db, snapshot, *schema, vouched));
  std::vector<std::byte> section =
      PoseIndexStore::Encode(*built.index, schema->Hash(), generation, built.stamps);
  MOCAPDB_RETURN_IF_ERROR(db->PutSection(kPoseIndexSection, section));
  rebuild.reread = std::move(built.reread);
  rebuild.reused = built.reused;
  rebuild.left_out = built.index->left_out();
  return rebuild;
}

Result<std::map<std::string, uint64_t, std::less<>>> StoredIndexFingerprints(const Database& db) {
  std::map<std::string, uint64_t, std::less<>> vouched;
  Result<FeatureSchema> schema = LoadFeatureSchema(db);
  if (schema.status().IsNotFound()) return vouched;
  MOCAPDB_RETURN_IF_ERROR(schema.status());
  DatabaseSnapshot snapshot = db.GetSnapshot();
  std::string unused_note;
  MOCAPDB_ASSIGN_OR_RETURN(DecodedPoseIndex decoded,
                           ReusableStamps(db, snapshot, *schema, &unused_note));
  Status failure;
  Status listed = db.ForEachMotion(
      [&](const MotionRef& ref) {
        const StoredMotionStamp* old = FindStamp(decoded, ref.key());
        if (!failure.ok() || old == nullptr || old->fingerprint == 0) return;
        Result<uint64_t> now = db.StoredContentChecksum(ref);
        if (!now.ok()) {
          failure = now.status();
        } else if (*now == old->stamp) {
          vouched.emplace(old->key, old->fingerprint);
        }
      },
      snapshot);
  MOCAPDB_RETURN_IF_ERROR(failure);
  MOCAPDB_RETURN_IF_ERROR(listed);
  return vouched;
}

Result<std::vector<FeaturelessMotion>> LeftOutMotions(const Database& db) {
  Result<std::unique_ptr<PoseIndex>> index = PoseIndex::Open(db);
  if (index.ok()) return (*index)->left_out();
  if (LoadFeatureSchema(db).status().IsNotFound()) return MotionsWithoutFeatures(db);
  return index.status();
}

Result<bool> RepairPoseIndex(Database* db) {
  Result<FeatureSchema> schema = LoadFeatureSchema(*db);
  if (schema.status().IsNotFound()) return false;
  MOCAPDB_RETURN_IF_ERROR(schema.status());
  Result<std::span<const std::byte>> bytes = db->Section(kPoseIndexSection);
  if (bytes.status().IsNotFound()) return false;
  if (bytes.ok()) {
    DecodedPoseIndex decoded;
    if (PoseIndexStore::Decode(*bytes, *schema, Where(*db), &decoded).ok()) return false;
  } else if (!bytes.status().IsCorruption()) {
    return bytes.status();
  }
  MOCAPDB_RETURN_IF_ERROR(StagePoseIndex(db).status());
  MOCAPDB_RETURN_IF_ERROR(db->Commit());
  return true;
}

}  // namespace mocapdb
