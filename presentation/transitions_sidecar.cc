#include "presentation/transitions_sidecar.h"

#include "presentation/json.h"

namespace mocapdb::cli {
namespace {

void WriteRange(JsonWriter* json, FrameRange range) {
  json->BeginArray();
  json->Uint(range.begin);
  json->Uint(range.end);
  json->EndArray();
}

}  // namespace

std::vector<uint32_t> TransitionsSidecar::Transitions() const {
  std::vector<uint32_t> frames;
  for (size_t i = 1; i < segments.size(); ++i) frames.push_back(segments[i].output.begin);
  return frames;
}

std::string SidecarPathFor(const std::string& bvh_path) { return bvh_path + ".transitions.json"; }

std::string SidecarJson(const TransitionsSidecar& sidecar) {
  JsonWriter json;
  json.BeginObject();
  json.Key("version");
  json.Uint(1);
  json.Key("mode");
  json.String(sidecar.mode);
  json.Key("frame_time");
  json.Double(sidecar.frame_time);
  json.Key("frame_count");
  json.Uint(sidecar.frame_count);
  json.Key("segments");
  json.BeginArray();
  for (const SidecarSegment& segment : sidecar.segments) {
    json.BeginObject();
    json.Key("output");
    WriteRange(&json, segment.output);
    json.Key("key");
    json.String(segment.key);
    json.Key("source");
    WriteRange(&json, segment.source);
    json.Key("cost");
    segment.cost ? json.Double(*segment.cost) : json.Null();
    json.Key("query");
    segment.query ? json.String(*segment.query) : json.Null();
    json.EndObject();
  }
  json.EndArray();
  json.Key("transitions");
  json.BeginArray();
  for (uint32_t frame : sidecar.Transitions()) json.Uint(frame);
  json.EndArray();
  if (sidecar.mode == "path") {
    json.Key("path");
    json.BeginArray();
    for (const GroundPoint& p : sidecar.path) {
      json.BeginArray();
      json.Double(p.x);
      json.Double(p.z);
      json.EndArray();
    }
    json.EndArray();
  }
  json.EndObject();
  return json.Take() + "\n";
}

Status WriteSidecar(const TransitionsSidecar& sidecar, const std::string& path,
                    const OutputFileOptions& options) {
  return WriteOutputFile(path, SidecarJson(sidecar), options);
}

}  // namespace mocapdb::cli
