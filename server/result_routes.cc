// /api/results and the skeleton and frames of a result (spec/http.md): the
// synthesized motions given to `serve --result`, each with its transitions
// sidecar, so that the page can mark where each source motion plays and, for
// a path-mode result, draw the path asked for beside the root's and say how far
// the root strayed from it.
#include <string>
#include <vector>

#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "server/route_handlers.h"

namespace mocapdb::server::internal {
namespace {

Result<const SynthesizedResult*> FindResultParam(const Catalog& catalog,
                                                 const RequestTarget& target) {
  const std::optional<std::string> name = target.Param("result");
  if (!name) return Status::InvalidArgument("the parameter 'result' is required");
  const SynthesizedResult* result = catalog.FindResult(*name);
  if (result == nullptr) return Status::NotFound("no result '" + *name + "' is served");
  return result;
}

// "path": the sidecar's path as [[x, z]...] and "path_error": the root's
// (spec/path-synthesis.md section 1); both null in queries mode.
void WritePath(cli::JsonWriter& json, const SynthesizedResult& result) {
  json.Key("path");
  if (!result.path) {
    json.Null();
    json.Key("path_error");
    json.Null();
    return;
  }
  json.BeginArray();
  for (const GroundPoint& point : result.path->points()) {
    json.BeginArray();
    json.Double(point.x);
    json.Double(point.z);
    json.EndArray();
  }
  json.EndArray();
  json.Key("path_error");
  cli::WritePathError(json, result.path_error);
}

}  // namespace

Response ResultList(const Catalog& catalog) {
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("results");
  json.BeginArray();
  for (const SynthesizedResult& result : catalog.results()) {
    json.BeginObject();
    json.Key("name");
    json.String(result.name);
    json.Key("frame_count");
    json.Uint(result.motion.frame_count);
    json.Key("joint_count");
    json.Uint(result.motion.joint_count());
    json.Key("frame_time");
    json.Double(result.motion.frame_time);
    json.Key("mode");
    json.String(result.sidecar.mode);
    json.Key("segments");
    json.BeginArray();
    for (const cli::SidecarSegment& segment : result.sidecar.segments) {
      json.BeginObject();
      json.Key("output_start");
      json.Uint(segment.output.begin);
      json.Key("output_end");
      json.Uint(segment.output.end);
      json.Key("key");
      json.String(segment.key);
      json.Key("source_start");
      json.Uint(segment.source.begin);
      json.Key("source_end");
      json.Uint(segment.source.end);
      json.EndObject();
    }
    json.EndArray();
    json.Key("transitions");
    json.BeginArray();
    for (uint32_t frame : result.sidecar.Transitions()) json.Uint(frame);
    json.EndArray();
    WritePath(json, result);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return JsonResponse(json.Take());
}

Response ResultSkeleton(const Catalog& catalog, const RequestTarget& target) {
  auto result = FindResultParam(catalog, target);
  if (!result.ok()) return ErrorResponse(result.status());
  const Motion& motion = (*result)->motion;
  return SkeletonResponse((*result)->name, motion.frame_count, motion.frame_time, *motion.skeleton);
}

Response ResultFrames(const Catalog& catalog, const ServerLimits& limits,
                      const RequestTarget& target) {
  auto result = FindResultParam(catalog, target);
  if (!result.ok()) return ErrorResponse(result.status());
  const Motion& motion = (*result)->motion;
  auto range = RequestedFrames(limits, target, motion.frame_count, (*result)->name);
  if (!range.ok()) return ErrorResponse(range.status());
  const size_t joints = motion.joint_count();
  std::vector<Vec3> root(range->size());
  for (uint32_t f = range->begin; f < range->end; ++f)
    root[f - range->begin] = motion.RootPosition(f);
  return FramesResponse(*range, static_cast<uint32_t>(joints),
                        std::span<const Quat>(motion.rotations)
                            .subspan(size_t{range->begin} * joints, size_t{range->size()} * joints),
                        root);
}

}  // namespace mocapdb::server::internal
