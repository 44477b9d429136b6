// /api/motions, /api/skeleton, /api/phases and /api/frames (spec/http.md).
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "mocapdb/kinematics.h"
#include "presentation/json_shapes.h"
#include "server/route_handlers.h"

namespace mocapdb::server::internal {
namespace {

Result<MotionRef> FindKeyParam(const Catalog& catalog, const RequestTarget& target) {
  const std::optional<std::string> key = target.Param("key");
  if (!key) return Status::InvalidArgument("the parameter 'key' is required");
  return catalog.db().Find(*key);
}

Result<uint32_t> FrameParam(const RequestTarget& target, std::string_view name, uint32_t missing) {
  const std::optional<std::string> text = target.Param(name);
  if (!text) return missing;
  uint32_t value = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc() || end != text->data() + text->size()) {
    return Status::InvalidArgument("the parameter '" + std::string(name) +
                                   "' must be a frame number, not '" + *text + "'");
  }
  return value;
}

// positions=1 (or 0, the default) of /api/frames.
Result<bool> PositionsParam(const RequestTarget& target) {
  const std::optional<std::string> text = target.Param("positions");
  if (!text || *text == "0") return false;
  if (*text == "1") return true;
  return Status::InvalidArgument("the parameter 'positions' must be 0 or 1, not '" + *text + "'");
}

// The frames body with each frame's world joint positions (x, y, z per joint)
// after its root position and rotations.
void AppendPositions(uint32_t joints, std::span<const Vec3> positions, Response* response) {
  const size_t frame_bytes = (3 + size_t{4} * joints) * sizeof(float);
  const size_t frames = response->body.size() / frame_bytes;
  std::string body;
  body.reserve(response->body.size() + positions.size_bytes());
  for (size_t f = 0; f < frames; ++f) {
    body.append(response->body, f * frame_bytes, frame_bytes);
    body.append(reinterpret_cast<const char*>(positions.data() + f * joints),
                joints * sizeof(Vec3));
  }
  response->body = std::move(body);
  response->headers.emplace_back("X-Mocapdb-Positions", "1");
}

}  // namespace

Response MotionList(const Catalog& catalog) {
  std::map<std::string_view, MotionRef> sorted;
  // Damage is never absence: the sound motions are listed and the damaged ones
  // counted (as `mocapdb list --json` does).
  const Status listed = catalog.db().ForEachMotion(
      [&](const MotionRef& motion) { sorted.emplace(motion.key(), motion); });
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("generation");
  json.Uint(catalog.generation());
  json.Key("motions");
  json.BeginArray();
  for (const auto& [key, motion] : sorted) {
    // A damaged lossy record leaves the numbers out; the layout still says lossy.
    auto lossy = catalog.db().LossyError(motion);
    cli::WriteMotionSummary(json, motion, lossy.ok() ? *lossy : std::nullopt);
  }
  json.EndArray();
  json.Key("damaged");
  json.Uint(listed.ok() ? 0 : std::max<uint64_t>(1, catalog.db().Stats().damaged_motion_count));
  cli::WriteRejectedNewerState(json, catalog.db());
  json.EndObject();
  return JsonResponse(json.Take());
}

Response SkeletonResponse(std::string_view key, uint32_t frame_count, double frame_time,
                          const Skeleton& skeleton) {
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("key");
  json.String(key);
  json.Key("frame_count");
  json.Uint(frame_count);
  json.Key("frame_time");
  json.Double(frame_time);
  json.Key("joints");
  cli::WriteJoints(json, skeleton);
  json.Key("end_sites");
  json.BeginArray();
  for (const EndSite& site : skeleton.end_sites()) {
    json.BeginObject();
    json.Key("parent");
    json.Int(site.parent);
    json.Key("offset");
    cli::WriteVec3(json, site.offset);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return JsonResponse(json.Take());
}

Response MotionSkeleton(const Catalog& catalog, const RequestTarget& target) {
  auto motion = FindKeyParam(catalog, target);
  if (!motion.ok()) return ErrorResponse(motion.status());
  auto skeleton = catalog.db().GetSkeleton(*motion);
  if (!skeleton.ok()) return ErrorResponse(skeleton.status());
  return SkeletonResponse(motion->key(), motion->frame_count(), motion->frame_time(), **skeleton);
}

Response MotionPhases(const Catalog& catalog, const RequestTarget& target) {
  const std::optional<std::string> key = target.Param("key");
  if (!key) return ErrorResponse(Status::InvalidArgument("the parameter 'key' is required"));
  const PhaseIndex& index = catalog.index();
  const std::optional<uint32_t> motion = index.FindMotion(*key);
  // A key with neither phases nor raw data is unknown, as on every other route.
  if (!motion) {
    if (auto stored = catalog.db().Find(*key); !stored.ok()) return ErrorResponse(stored.status());
  }
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("key");
  json.String(*key);
  json.Key("channels");
  json.BeginArray();
  for (uint32_t channel = 0; motion && channel < index.channel_count(); ++channel) {
    struct Segment {
      PhaseInterval interval;
      std::string_view value;
    };
    std::vector<Segment> segments;
    const PhaseIndex::LabelRange labels = index.ChannelLabels(channel);
    for (uint32_t label = labels.first; label < labels.first + labels.count; ++label) {
      const uint32_t group = index.LowerBoundGroup(label, *motion);
      if (group == index.GroupCount(label) || index.GroupMotion(label, group) != *motion) continue;
      const PhaseIndex::IntervalRange range = index.GroupIntervals(label, group);
      for (uint64_t i = range.first; i < range.first + range.count; ++i) {
        segments.push_back({index.Interval(i), index.LabelValue(label)});
      }
    }
    if (segments.empty()) continue;
    std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
      return a.interval.start_us != b.interval.start_us ? a.interval.start_us < b.interval.start_us
                                                        : a.interval.end_us < b.interval.end_us;
    });
    json.BeginObject();
    json.Key("name");
    json.String(index.ChannelName(channel));
    json.Key("segments");
    json.BeginArray();
    for (const Segment& segment : segments) {
      json.BeginObject();
      json.Key("value");
      json.String(segment.value);
      json.Key("start_ms");
      json.Double(static_cast<double>(segment.interval.start_us) / 1000.0);
      json.Key("end_ms");
      json.Double(static_cast<double>(segment.interval.end_us) / 1000.0);
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return JsonResponse(json.Take());
}

Result<FrameRange> RequestedFrames(const ServerLimits& limits, const RequestTarget& target,
                                   uint32_t frame_count, std::string_view name) {
  MOCAPDB_ASSIGN_OR_RETURN(uint32_t start, FrameParam(target, "start", 0));
  MOCAPDB_ASSIGN_OR_RETURN(
      uint32_t end,
      FrameParam(target, "end",
                 std::min<uint64_t>(frame_count, uint64_t{start} + limits.max_frames_per_request)));
  if (start > end || end > frame_count) {
    return Status::InvalidArgument("frames [" + std::to_string(start) + ", " + std::to_string(end) +
                                   ") are not inside [0, " + std::to_string(frame_count) +
                                   ") of '" + std::string(name) + "'");
  }
  if (end - start > limits.max_frames_per_request) {
    return Status::InvalidArgument("at most " + std::to_string(limits.max_frames_per_request) +
                                   " frames per request");
  }
  return FrameRange{start, end};
}

Response FramesResponse(FrameRange range, uint32_t joints, std::span<const Quat> rotations,
                        std::span<const Vec3> root) {
  // Frame-major float32: per frame the root position (x, y, z), then each
  // joint's rotation (w, x, y, z). Host order is little-endian on every target.
  static_assert(std::endian::native == std::endian::little);
  const uint32_t frames = range.end - range.begin;
  const size_t floats_per_frame = 3 + size_t{4} * joints;
  Response response;
  response.content_type = "application/octet-stream";
  response.body.resize(size_t{frames} * floats_per_frame * sizeof(float));
  char* out = response.body.data();
  for (uint32_t f = 0; f < frames; ++f) {
    std::memcpy(out, &root[f], sizeof(Vec3));
    out += sizeof(Vec3);
    for (uint32_t j = 0; j < joints; ++j) {
      const Quat& q = rotations[size_t{f} * joints + j];
      const float wxyz[4] = {q.w, q.x, q.y, q.z};
      std::memcpy(out, wxyz, sizeof wxyz);
      out += sizeof wxyz;
    }
  }
  response.headers.emplace_back("X-Mocapdb-Frames",
                                std::to_string(range.begin) + ":" + std::to_string(range.end));
  response.headers.emplace_back("X-Mocapdb-Joints", std::to_string(joints));
  return response;
}

Response MotionFrames(const Catalog& catalog, const ServerLimits& limits,
                      const RequestTarget& target) {
  auto motion = FindKeyParam(catalog, target);
  if (!motion.ok()) return ErrorResponse(motion.status());
  auto range = RequestedFrames(limits, target, motion->frame_count(), motion->key());
  if (!range.ok()) return ErrorResponse(range.status());
  auto with_positions = PositionsParam(target);
  if (!with_positions.ok()) return ErrorResponse(with_positions.status());
  const uint32_t joints = motion->joint_count();
  std::vector<Quat> rotations(size_t{range->size()} * joints);
  std::vector<Vec3> root(range->size());
  GetRequest request;
  request.frames = *range;
  if (Status status = catalog.db().Get(*motion, request, {rotations, root, {}}); !status.ok()) {
    return ErrorResponse(status);
  }
  Response response = FramesResponse(*range, joints, rotations, root);
  if (*with_positions) {
    std::vector<Vec3> positions(rotations.size());
    if (Status status = ComputeWorldPoses(catalog.db(), *motion, {*range, {}}, {positions, {}});
        !status.ok()) {
      return ErrorResponse(status);
    }
    AppendPositions(joints, positions, &response);
  }
  return response;
}

}  // namespace mocapdb::server::internal
