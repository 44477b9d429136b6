// Why a motion cannot be searched (spec/features.md section 4.3): the reason
// `features`, `info`, `list` and the pose index give for a motion they leave out.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mocapdb/feature_store.h"

namespace mocapdb {
namespace {

// The frames a motion needs for one complete frame: the offsets' span, and two
// for a velocity (section 3).
uint32_t FramesNeeded(const FeatureSchema& schema, double frame_time, int64_t* earliest,
                      int64_t* latest) {
  *earliest = 0;
  *latest = 0;
  bool velocity = false;
  for (size_t i = 0; i < schema.features().size(); ++i) {
    const FeatureSpec& feature = schema.features()[i];
    const int64_t k = static_cast<int64_t>(std::round(feature.offset_seconds / frame_time));
    if (i == 0 || k < *earliest) *earliest = k;
    if (i == 0 || k > *latest) *latest = k;
    velocity = velocity || feature.quantity == FeatureQuantity::kVelocity;
  }
  const int64_t span = *latest - *earliest + 1;
  return static_cast<uint32_t>(std::max<int64_t>(span, velocity ? 2 : 1));
}

std::string TooShort(const FeatureSchema& schema, const MotionRef& motion) {
  int64_t earliest = 0, latest = 0;
  const uint32_t needed = FramesNeeded(schema, motion.frame_time(), &earliest, &latest);
  char text[256];
  std::snprintf(text, sizeof text,
                "too short for the schema's offsets: %u frames, a complete frame needs at least "
                "%u (offsets %lld to %lld frames at frame time %g s)",
                motion.frame_count(), needed, static_cast<long long>(earliest),
                static_cast<long long>(latest), motion.frame_time());
  return text;
}

}  // namespace

Result<std::optional<std::string>> WhyNotSearchable(const Database& db, const MotionRef& motion,
                                                    const FeatureSchema& schema,
                                                    const Result<FeatureSectionView>& read) {
  if (read.ok()) {
    if (read->complete_count > 0) return std::optional<std::string>();
    return std::optional<std::string>(TooShort(schema, motion));
  }
  if (!read.status().IsNotFound()) return read.status();
  if (!(motion.frame_time() > 0)) {
    char text[128];
    std::snprintf(text, sizeof text, "frame time %g s is not positive", motion.frame_time());
    return std::optional<std::string>(text);
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::shared_ptr<const Skeleton> skeleton, db.GetSkeleton(motion));
  Result<FeatureBinding> binding = schema.Bind(*skeleton, motion.key());
  if (!binding.ok()) return std::optional<std::string>(std::string(binding.status().message()));
  return std::optional<std::string>(std::string(read.status().message()));
}

Result<std::optional<std::string>> WhyNotSearchable(const Database& db, const MotionRef& motion) {
  Result<FeatureSchema> schema = LoadFeatureSchema(db);
  if (!schema.ok()) {
    if (!schema.status().IsNotFound()) return schema.status();
    return std::optional<std::string>("no features (run mocapdb features " + db.path() + ")");
  }
  return WhyNotSearchable(db, motion, *schema, ReadMotionFeatures(db, motion, *schema));
}

Result<std::vector<FeaturelessMotion>> MotionsWithoutFeatures(const Database& db) {
  std::vector<FeaturelessMotion> left_out;
  Status failure;
  Status listed = db.ForEachMotion([&](const MotionRef& ref) {
    if (!failure.ok()) return;
    Result<std::optional<std::string>> why = WhyNotSearchable(db, ref);
    if (!why.ok()) {
      failure = why.status();
    } else if (*why) {
      left_out.push_back({std::string(ref.key()), std::move(**why)});
    }
  });
  MOCAPDB_RETURN_IF_ERROR(failure);
  MOCAPDB_RETURN_IF_ERROR(listed);
  std::sort(left_out.begin(), left_out.end(),
            [](const FeaturelessMotion& a, const FeaturelessMotion& b) { return a.key < b.key; });
  return left_out;
}

}  // namespace mocapdb
