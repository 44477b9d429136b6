// The loop of spec/path-synthesis.md section 2. Each turn fetches the N + 1
// frames [cur, cur + N] of the clip playing (N played, the last one the
// velocity's second sample at a switch), builds the query from the frame
// `cur`, searches, maybe switches, and emits N frames.
#include "mocapdb/path_synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "motion/kinematics.h"
#include "synthesis/continuation.h"
#include "synthesis/inertialization.h"

namespace mocapdb {
namespace {

// Where a clip's ground coordinates land in the output: about +Y by `yaw`
// around `source_origin`, then moved to `output_origin`.
struct Placement {
  double yaw = 0.0;
  GroundPoint source_origin;
  GroundPoint output_origin;

  GroundPoint Turn(GroundPoint v) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {v.x * c + v.z * s, -v.x * s + v.z * c};
  }
  GroundPoint Apply(GroundPoint p) const {
    GroundPoint t = Turn({p.x - source_origin.x, p.z - source_origin.z});
    return {output_origin.x + t.x, output_origin.z + t.z};
  }
};

// The reference frame of spec/features.md section 3: origin and facing.
struct GroundFrame {
  GroundPoint origin;
  GroundPoint forward;
};

double HeadingOfDirection(GroundPoint d) { return std::atan2(d.x, d.z); }

// The reference frame of frame `frame` of `motion`, in its own coordinates.
GroundFrame ReferenceFrameOf(const Motion& motion, uint32_t frame, const FeatureBinding& binding,
                             std::vector<Vec3>* positions, std::vector<Quat>* rotations) {
  GlobalPose(motion, frame, *positions, *rotations);
  const Vec3 hips = (*positions)[binding.joint(kHipsRole)];
  const Vec3 left = (*positions)[binding.joint(kLeftUplegRole)];
  const Vec3 right = (*positions)[binding.joint(kRightUplegRole)];
  const double ax = double{left.x} - right.x, az = double{left.z} - right.z;
  GroundPoint forward{-az, ax};
  const double length = std::hypot(forward.x, forward.z);
  forward =
      length < 1e-6 ? GroundPoint{0.0, 1.0} : GroundPoint{forward.x / length, forward.z / length};
  return {{hips.x, hips.z}, forward};
}

double MeanGroundSpeed(const Motion& motion) {
  if (motion.frame_count < 2 || motion.frame_time <= 0) return 0.0;
  double distance = 0.0;
  for (uint32_t f = 1; f < motion.frame_count; ++f) {
    const Vec3 a = motion.RootPosition(f - 1), b = motion.RootPosition(f);
    distance += std::hypot(double{b.x} - a.x, double{b.z} - a.z);
  }
  return distance / ((motion.frame_count - 1) * motion.frame_time);
}

// The rotations of frame f of a clip with the placement's turn on the root.
std::vector<Quat> TurnedPose(const Motion& clip, uint32_t f, double yaw) {
  std::vector<Quat> pose(clip.rotations.begin() + size_t{f} * clip.joint_count(),
                         clip.rotations.begin() + size_t{f + 1} * clip.joint_count());
  pose[0] = Multiply(RotationAboutY(yaw), pose[0]);
  return pose;
}

// Which dimensions the path supplies: trajectory and direction features with
// a positive offset.
struct PathDimensions {
  std::vector<bool> from_path;  // per dimension
};

// The query for frame `cur` of `key`: its stored features, with the path
// features replaced by the path's targets in the output's reference frame.
Result<std::vector<float>> BuildQuery(const PoseIndex& index, std::string_view key, uint32_t cur,
                                      const GroundFrame& frame, const GroundPath& path,
                                      double progress, double speed,
                                      const PathDimensions& dimensions) {
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<float> query, index.StoredFeatures(key, cur));
  std::vector<float> raw(index.dimensions(), 0.0f);
  const GroundPoint left{frame.forward.z, -frame.forward.x};
  uint32_t d = 0;
  for (const FeatureSpec& feature : index.schema().features()) {
    const uint32_t count = ValueCount(feature.quantity);
    if (dimensions.from_path[d]) {
      const double s = progress + speed * feature.offset_seconds;
      GroundPoint v = path.TangentAt(s);
      if (feature.quantity == FeatureQuantity::kTrajectory) {
        const GroundPoint p = path.PointAt(s);
        v = {p.x - frame.origin.x, p.z - frame.origin.z};
      }
      raw[d] = static_cast<float>(v.x * left.x + v.z * left.z);
      raw[d + 1] = static_cast<float>(v.x * frame.forward.x + v.z * frame.forward.z);
    }
    d += count;
  }
  const std::vector<float> normalised = index.Normalise(raw);
  for (uint32_t i = 0; i < index.dimensions(); ++i) {
    if (dimensions.from_path[i]) query[i] = normalised[i];
  }
  return query;
}

}  // namespace

Result<PathSynthesisResult> SynthesizePath(const PoseIndex& index, MotionStore* store,
                                           const PoseLocation& start, const GroundPath& path,
                                           const PathSynthesisOptions& options) {
  if (!(options.search_interval_seconds > 0) || !(options.blend_halflife_seconds > 0)) {
    return Status::InvalidArgument(
        "path synthesis: the search interval and the blend half-life"
        " must be positive");
  }
  if (options.speed && !(*options.speed > 0 && std::isfinite(*options.speed))) {
    return Status::InvalidArgument("path synthesis: the speed must be a positive number");
  }
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef start_ref, store->Find(start.key));
  const double dt = start_ref.frame_time();
  if (!(dt > 0)) {
    return Status::InvalidArgument(start.key + ": the start motion's frame time is not positive");
  }
  const uint32_t interval = std::max<uint32_t>(
      1, static_cast<uint32_t>(std::lround(options.search_interval_seconds / dt)));
  if (uint64_t{start.frame} + interval + 1 > start_ref.frame_count()) {
    return Status::InvalidArgument(start.key + "@" + std::to_string(start.frame) +
                                   ": the start frame leaves fewer than " +
                                   std::to_string(interval + 1) + " frames to play");
  }
  if (auto stored = index.StoredFeatures(start.key, start.frame); !stored.ok()) {
    return stored.status();
  }
  MOCAPDB_ASSIGN_OR_RETURN(Motion whole, store->Fetch(start_ref, {0, start_ref.frame_count()}));
  const double speed = options.speed.value_or(MeanGroundSpeed(whole));
  if (!(speed > 1e-6)) {
    return Status::InvalidArgument(start.key +
                                   ": the start motion does not move on the ground; give a speed");
  }
  MOCAPDB_ASSIGN_OR_RETURN(FeatureBinding binding, index.schema().Bind(*whole.skeleton, start.key));
  const uint32_t max_frames =
      options.max_frames > 0 ? options.max_frames
                             : static_cast<uint32_t>(std::ceil(2.0 * path.length() / speed / dt) +
                                                     std::lround(1.0 / dt));

  PathDimensions dimensions;
  for (const FeatureSpec& feature : index.schema().features()) {
    const bool from_path = (feature.quantity == FeatureQuantity::kTrajectory ||
                            feature.quantity == FeatureQuantity::kDirection) &&
                           feature.offset_seconds > 0;
    dimensions.from_path.insert(dimensions.from_path.end(), ValueCount(feature.quantity),
                                from_path);
  }

  PathSynthesisResult result;
  Motion& out = result.motion;
  out.skeleton = whole.skeleton;
  out.frame_time = dt;
  const size_t joints = out.joint_count();
  const size_t translated = out.translated_count();
  const int32_t root_slot = out.skeleton->joint(0).translation_slot;
  std::vector<Vec3> positions(joints);
  std::vector<Quat> rotations(joints);
  internal::Inertializer inertializer(joints, options.blend_halflife_seconds);

  std::string key = start.key;
  MotionRef clip = start_ref;
  uint32_t cur = start.frame;
  MOCAPDB_ASSIGN_OR_RETURN(Motion window, store->Fetch(clip, {cur, cur + interval + 1}));
  const GroundFrame first = ReferenceFrameOf(window, 0, binding, &positions, &rotations);
  Placement placement{HeadingOfDirection(path.TangentAt(0)) - HeadingOfDirection(first.forward),
                      first.origin, path.points().front()};
  result.segments.push_back({key, {cur, cur}, {0, 0}, std::nullopt});
  std::vector<ExcludedFrames> other_skeletons;
  double progress = 0.0;
  const double step_length = speed * interval * dt;

  while (out.frame_count < max_frames) {
    GroundFrame here = ReferenceFrameOf(window, 0, binding, &positions, &rotations);
    here = {placement.Apply(here.origin), placement.Turn(here.forward)};
    progress = path.Project(here.origin, progress, progress + 3 * step_length);
    if (path.length() - progress <= step_length) {
      result.reached_end = true;
      break;
    }
    MOCAPDB_ASSIGN_OR_RETURN(std::vector<float> query,
                             BuildQuery(index, key, cur, here, path, progress, speed, dimensions));
    PoseSearchOptions search;
    search.k = 1;
    search.segments = options.segments;
    search.end_margin = interval;
    search.excluded = other_skeletons;
    if (cur > 0) search.current = PoseLocation{key, cur - 1};
    search.continuation_bias = options.continuation_bias;
    PoseMatch match;
    MotionRef match_ref;
    while (true) {
      const auto began = std::chrono::steady_clock::now();
      MOCAPDB_ASSIGN_OR_RETURN(PoseSearchResult found, index.Search(query, search));
      result.search_us +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - began)
              .count();
      ++result.searches;
      if (found.matches.empty()) {
        return Status::NotFound("path synthesis: the search at output frame " +
                                std::to_string(out.frame_count) + " found no frame of the " +
                                "skeleton of " + start.key + " to continue with");
      }
      match = found.matches.front();
      MOCAPDB_ASSIGN_OR_RETURN(match_ref, store->Find(match.key));
      if (match_ref.skeleton_id() == start_ref.skeleton_id() && match_ref.frame_time() == dt) break;
      other_skeletons.push_back({std::string(match.key), {0, match_ref.frame_count()}});
      search.excluded = other_skeletons;
    }
    const bool can_go_on =
        window.frame_count == interval + 1 && index.StoredFeatures(key, cur + interval).ok();
    const bool near_here =
        match.key == key && match.frame + interval > cur && match.frame < cur + interval;
    if (!(can_go_on && near_here)) {
      MOCAPDB_ASSIGN_OR_RETURN(Motion next,
                               store->Fetch(match_ref, {match.frame, match.frame + interval + 1}));
      const Vec3 old_root = window.RootPosition(0);
      const uint32_t after = window.frame_count > 1 ? 1 : 0;  // the clip's last frame: no velocity
      const Vec3 old_after = window.RootPosition(after);
      const Vec3 new_root = next.RootPosition(0);
      const Vec3 new_after = next.RootPosition(1);
      Placement moved{placement.yaw + Heading(window.rotation(0, 0)) - Heading(next.rotation(0, 0)),
                      {new_root.x, new_root.z},
                      placement.Apply({old_root.x, old_root.z})};
      const double heights[4] = {old_root.y, old_after.y, new_root.y, new_after.y};
      inertializer.Switch(TurnedPose(window, 0, placement.yaw),
                          TurnedPose(window, after, placement.yaw), TurnedPose(next, 0, moved.yaw),
                          TurnedPose(next, 1, moved.yaw), heights, dt);
      placement = moved;
      window = std::move(next);
      key = std::string(match.key);
      clip = match_ref;
      cur = match.frame;
      // A switch before the first frame replaces the start: no transition.
      if (out.frame_count == 0) result.segments.pop_back();
      if (out.frame_count > 0) ++result.switches;
      result.segments.push_back({key, {cur, cur}, {out.frame_count, out.frame_count}, match.cost});
    }

    const uint32_t frames = std::min(interval, max_frames - out.frame_count);
    for (uint32_t f = 0; f < frames; ++f) {
      for (size_t j = 0; j < joints; ++j) {
        Quat q = window.rotation(f, static_cast<uint32_t>(j));
        if (j == 0) q = Multiply(RotationAboutY(placement.yaw), q);
        out.rotations.push_back(inertializer.Apply(j, q));
      }
      for (size_t s = 0; s < translated; ++s) {
        Vec3 p = window.translation(f, static_cast<uint32_t>(s));
        if (static_cast<int32_t>(s) == root_slot) {
          const GroundPoint g = placement.Apply({p.x, p.z});
          p = Vec3{static_cast<float>(g.x), static_cast<float>(inertializer.ApplyHeight(p.y)),
                   static_cast<float>(g.z)};
        }
        out.translations.push_back(p);
      }
      inertializer.Advance(dt);
      ++out.frame_count;
    }
    result.segments.back().source.end += frames;
    result.segments.back().output.end += frames;
    cur += frames;
    if (out.frame_count >= max_frames) break;
    MOCAPDB_ASSIGN_OR_RETURN(
        window, store->Fetch(clip, {cur, std::min(cur + interval + 1, clip.frame_count())}));
  }
  if (out.frame_count == 0) {
    return Status::InvalidArgument("path synthesis: the start is already at the path's end");
  }
  result.path_error = MeasurePathError(out, path);
  return result;
}

}  // namespace mocapdb
