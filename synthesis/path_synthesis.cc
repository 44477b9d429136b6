// The loop of spec/path-synthesis.md section 2. Each turn fetches the N + 1
// frames [cur, cur + N] of the clip playing (N played, the last one the
// velocity's second sample at a switch), builds the query from the frame
// `cur`, searches, maybe switches, and emits N frames.
#include "mocapdb/path_synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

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

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string FrameCount(double frames) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", frames);
  return text;
}

// What a run derives from its inputs before its first frame
// (spec/path-synthesis.md section 2): the search interval N, the speed, the
// frame limit and which query dimensions the path supplies.
struct PathRun {
  const PoseIndex* index = nullptr;
  MotionStore* store = nullptr;
  const GroundPath* path = nullptr;
  const PathSynthesisOptions* options = nullptr;
  std::string start_key;
  MotionRef start;
  std::shared_ptr<const Skeleton> skeleton;
  double dt = 0.0;
  uint32_t interval = 0;  // N
  double speed = 0.0;
  uint32_t max_frames = 0;
  FeatureBinding binding;
  PathDimensions dimensions;
};

PathDimensions PathDimensionsOf(const FeatureSchema& schema) {
  PathDimensions dimensions;
  for (const FeatureSpec& feature : schema.features()) {
    const bool from_path = (feature.quantity == FeatureQuantity::kTrajectory ||
                            feature.quantity == FeatureQuantity::kDirection) &&
                           feature.offset_seconds > 0;
    dimensions.from_path.insert(dimensions.from_path.end(), ValueCount(feature.quantity),
                                from_path);
  }
  return dimensions;
}

// The output frames a run makes: max_frames, or by default 2 L / speed + 1 s.
Result<uint32_t> MaxFramesOf(const PathRun& run) {
  if (run.options->max_frames > 0) return run.options->max_frames;
  // In double: for a long path or a slow speed the count passes 2^32.
  const double frames =
      std::ceil(2.0 * run.path->length() / run.speed / run.dt) + std::round(1.0 / run.dt);
  if (!(frames <= kDefaultMaxPathFrames)) {
    return Status::InvalidArgument(
        "path synthesis: following this path takes " + FrameCount(frames) +
        " frames by default (2 L / speed + 1 s), more than the " +
        std::to_string(kDefaultMaxPathFrames) +
        " made without a frame limit; give max_frames (--max-frames) for more");
  }
  return static_cast<uint32_t>(frames);
}

Result<PathRun> PrepareRun(const PoseIndex& index, MotionStore* store, const PoseLocation& start,
                           const GroundPath& path, const PathSynthesisOptions& options) {
  MOCAPDB_RETURN_IF_ERROR(options.Validate());
  PathRun run;
  run.index = &index;
  run.store = store;
  run.path = &path;
  run.options = &options;
  run.start_key = start.key;
  MOCAPDB_ASSIGN_OR_RETURN(run.start, store->Find(start.key));
  run.dt = run.start.frame_time();
  if (!(run.dt > 0)) {
    return Status::InvalidArgument(start.key + ": the start motion's frame time is not positive");
  }
  run.interval = std::max<uint32_t>(
      1, static_cast<uint32_t>(std::lround(options.search_interval_seconds / run.dt)));
  if (uint64_t{start.frame} + run.interval + 1 > run.start.frame_count()) {
    return Status::InvalidArgument(start.key + "@" + std::to_string(start.frame) +
                                   ": the start frame leaves fewer than " +
                                   std::to_string(run.interval + 1) + " frames to play");
  }
  if (auto stored = index.StoredFeatures(start.key, start.frame); !stored.ok()) {
    return stored.status();
  }
  MOCAPDB_ASSIGN_OR_RETURN(Motion whole, store->Fetch(run.start, {0, run.start.frame_count()}));
  run.speed = options.speed.value_or(MeanGroundSpeed(whole));
  if (!(run.speed > 1e-6)) {
    return Status::InvalidArgument(start.key +
                                   ": the start motion does not move on the ground; give a speed");
  }
  MOCAPDB_ASSIGN_OR_RETURN(run.binding, index.schema().Bind(*whole.skeleton, start.key));
  MOCAPDB_ASSIGN_OR_RETURN(run.max_frames, MaxFramesOf(run));
  run.skeleton = whole.skeleton;
  run.dimensions = PathDimensionsOf(index.schema());
  return run;
}

// The loop of spec/path-synthesis.md section 2 over one prepared run: the
// clip playing (its window of N + 1 frames from `cur_`), where it is placed,
// the inertialization, and the output made so far.
class PathFollower {
 public:
  explicit PathFollower(const PathRun& run)
      : run_(run), inertializer_(run.skeleton->joint_count(), run.options->blend_halflife_seconds) {
    Motion& out = result_.motion;
    out.skeleton = run.skeleton;
    out.frame_time = run.dt;
    positions_.resize(out.joint_count());
    rotations_.resize(out.joint_count());
  }

  // Fetches the start's window and places it at the path's start, facing along it.
  Status Start(const PoseLocation& start) {
    key_ = start.key;
    clip_ = run_.start;
    cur_ = start.frame;
    MOCAPDB_ASSIGN_OR_RETURN(window_, run_.store->Fetch(clip_, {cur_, cur_ + run_.interval + 1}));
    const GroundFrame first = ReferenceFrameOf(window_, 0, run_.binding, &positions_, &rotations_);
    placement_ = {HeadingOfDirection(run_.path->TangentAt(0)) - HeadingOfDirection(first.forward),
                  first.origin, run_.path->points().front()};
    result_.segments.push_back({key_, {cur_, cur_}, {0, 0}, std::nullopt});
    return Status::Ok();
  }

  // The turns until the path's end or the frame limit.
  Result<PathSynthesisResult> Run() {
    const double step_length = run_.speed * run_.interval * run_.dt;
    Motion& out = result_.motion;
    while (out.frame_count < run_.max_frames) {
      GroundFrame here = ReferenceFrameOf(window_, 0, run_.binding, &positions_, &rotations_);
      here = {placement_.Apply(here.origin), placement_.Turn(here.forward)};
      progress_ = run_.path->Project(here.origin, progress_, progress_ + 3 * step_length);
      if (run_.path->length() - progress_ <= step_length) {
        result_.reached_end = true;
        break;
      }
      MOCAPDB_ASSIGN_OR_RETURN(std::vector<float> query,
                               BuildQuery(*run_.index, key_, cur_, here, *run_.path, progress_,
                                          run_.speed, run_.dimensions));
      MOCAPDB_ASSIGN_OR_RETURN(const SkeletonMatch found, SearchSameSkeleton(query));
      const bool can_go_on = window_.frame_count == run_.interval + 1 &&
                             run_.index->StoredFeatures(key_, cur_ + run_.interval).ok();
      const bool near_here = found.match.key == key_ && found.match.frame + run_.interval > cur_ &&
                             found.match.frame < cur_ + run_.interval;
      if (!(can_go_on && near_here)) MOCAPDB_RETURN_IF_ERROR(SwitchTo(found));
      const uint32_t frames = std::min(run_.interval, run_.max_frames - out.frame_count);
      EmitFrames(frames);
      result_.segments.back().source.end += frames;
      result_.segments.back().output.end += frames;
      cur_ += frames;
      if (out.frame_count >= run_.max_frames) break;
      MOCAPDB_ASSIGN_OR_RETURN(
          window_, run_.store->Fetch(
                       clip_, {cur_, std::min(cur_ + run_.interval + 1, clip_.frame_count())}));
    }
    if (out.frame_count == 0) {
      return Status::InvalidArgument("path synthesis: the start is already at the path's end");
    }
    result_.path_error = MeasurePathError(out, *run_.path);
    return std::move(result_);
  }

 private:
  // The best match, and its motion, of the start's skeleton and frame time.
  struct SkeletonMatch {
    PoseMatch match;
    MotionRef ref;
  };

  // Searches until the best match is of the start's skeleton and frame time,
  // leaving out every motion found of another one for the rest of the run.
  Result<SkeletonMatch> SearchSameSkeleton(std::span<const float> query) {
    PoseSearchOptions search;
    search.k = 1;
    search.segments = run_.options->segments;
    search.end_margin = run_.interval;
    search.excluded = other_skeletons_;
    if (cur_ > 0) search.current = PoseLocation{key_, cur_ - 1};
    search.continuation_bias = run_.options->continuation_bias;
    while (true) {
      const auto began = std::chrono::steady_clock::now();
      MOCAPDB_ASSIGN_OR_RETURN(PoseSearchResult found, run_.index->Search(query, search));
      result_.search_us +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - began)
              .count();
      ++result_.searches;
      if (found.matches.empty()) {
        return Status::NotFound("path synthesis: the search at output frame " +
                                std::to_string(result_.motion.frame_count) +
                                " found no frame of the skeleton of " + run_.start_key +
                                " to continue with");
      }
      SkeletonMatch best{found.matches.front(), {}};
      MOCAPDB_ASSIGN_OR_RETURN(best.ref, run_.store->Find(best.match.key));
      if (best.ref.skeleton_id() == run_.start.skeleton_id() && best.ref.frame_time() == run_.dt) {
        return best;
      }
      other_skeletons_.push_back({std::string(best.match.key), {0, best.ref.frame_count()}});
      search.excluded = other_skeletons_;
    }
  }

  // Plays the match from its frame on: placed where the old clip is, the
  // difference of the two poses blended away by the inertialization.
  Status SwitchTo(const SkeletonMatch& found) {
    const PoseMatch& match = found.match;
    MOCAPDB_ASSIGN_OR_RETURN(
        Motion next, run_.store->Fetch(found.ref, {match.frame, match.frame + run_.interval + 1}));
    const Vec3 old_root = window_.RootPosition(0);
    const uint32_t after = window_.frame_count > 1 ? 1 : 0;  // the clip's last frame: no velocity
    const Vec3 old_after = window_.RootPosition(after);
    const Vec3 new_root = next.RootPosition(0);
    const Vec3 new_after = next.RootPosition(1);
    Placement moved{placement_.yaw + Heading(window_.rotation(0, 0)) - Heading(next.rotation(0, 0)),
                    {new_root.x, new_root.z},
                    placement_.Apply({old_root.x, old_root.z})};
    const double heights[4] = {old_root.y, old_after.y, new_root.y, new_after.y};
    inertializer_.Switch(TurnedPose(window_, 0, placement_.yaw),
                         TurnedPose(window_, after, placement_.yaw), TurnedPose(next, 0, moved.yaw),
                         TurnedPose(next, 1, moved.yaw), heights, run_.dt);
    placement_ = moved;
    window_ = std::move(next);
    key_ = std::string(match.key);
    clip_ = found.ref;
    cur_ = match.frame;
    const uint32_t made = result_.motion.frame_count;
    // A switch before the first frame replaces the start: no transition.
    if (made == 0) result_.segments.pop_back();
    if (made > 0) ++result_.switches;
    result_.segments.push_back({key_, {cur_, cur_}, {made, made}, match.cost});
    return Status::Ok();
  }

  // The window's first `frames` frames, placed and blended, onto the output.
  void EmitFrames(uint32_t frames) {
    Motion& out = result_.motion;
    const size_t joints = out.joint_count();
    const size_t translated = out.translated_count();
    const int32_t root_slot = out.skeleton->joint(0).translation_slot;
    for (uint32_t f = 0; f < frames; ++f) {
      for (size_t j = 0; j < joints; ++j) {
        Quat q = window_.rotation(f, static_cast<uint32_t>(j));
        if (j == 0) q = Multiply(RotationAboutY(placement_.yaw), q);
        out.rotations.push_back(inertializer_.Apply(j, q));
      }
      for (size_t s = 0; s < translated; ++s) {
        Vec3 p = window_.translation(f, static_cast<uint32_t>(s));
        if (static_cast<int32_t>(s) == root_slot) {
          const GroundPoint g = placement_.Apply({p.x, p.z});
          p = Vec3{static_cast<float>(g.x), static_cast<float>(inertializer_.ApplyHeight(p.y)),
                   static_cast<float>(g.z)};
        }
        out.translations.push_back(p);
      }
      inertializer_.Advance(run_.dt);
      ++out.frame_count;
    }
  }

  const PathRun& run_;
  internal::Inertializer inertializer_;
  PathSynthesisResult result_;
  std::vector<Vec3> positions_;
  std::vector<Quat> rotations_;
  std::vector<ExcludedFrames> other_skeletons_;
  std::string key_;
  MotionRef clip_;
  uint32_t cur_ = 0;
  Motion window_;  // frames [cur_, cur_ + N] of clip_
  Placement placement_;
  double progress_ = 0.0;
};

}  // namespace

Status PathSynthesisOptions::Validate() const {
  if (!(search_interval_seconds > 0 && search_interval_seconds <= 60)) {
    return Status::InvalidArgument(
        "path synthesis: the search interval must be in (0, 60] s, not " +
        Number(search_interval_seconds));
  }
  if (!(blend_halflife_seconds >= 0.001 && blend_halflife_seconds <= 60)) {
    return Status::InvalidArgument(
        "path synthesis: the blend half-life must be in [0.001, 60] s, not " +
        Number(blend_halflife_seconds));
  }
  if (speed && !(*speed > 0 && std::isfinite(*speed))) {
    return Status::InvalidArgument("path synthesis: the speed must be a positive number");
  }
  return CheckContinuationBias(continuation_bias, "path synthesis");
}

Result<PathSynthesisResult> SynthesizePath(const PoseIndex& index, MotionStore* store,
                                           const PoseLocation& start, const GroundPath& path,
                                           const PathSynthesisOptions& options) {
  MOCAPDB_ASSIGN_OR_RETURN(const PathRun run, PrepareRun(index, store, start, path, options));
  PathFollower follower(run);
  MOCAPDB_RETURN_IF_ERROR(follower.Start(start));
  return follower.Run();
}

}  // namespace mocapdb
