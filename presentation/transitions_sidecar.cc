#include "presentation/transitions_sidecar.h"

#include <cmath>

#include "base/input_file.h"
#include "presentation/json.h"
#include "presentation/json_reader.h"

namespace mocapdb::cli {
namespace {

// A sidecar holds a few segments per second of motion: 64 MiB is far above any.
constexpr uint64_t kMaxSidecarBytes = uint64_t{64} << 20;

void WriteRange(JsonWriter* json, FrameRange range) {
  json->BeginArray();
  json->Uint(range.begin);
  json->Uint(range.end);
  json->EndArray();
}

class SidecarReader {
 public:
  explicit SidecarReader(const std::string& path) : path_(path) {}

  Status Error(const std::string& where, const std::string& what) const {
    return Status::InvalidArgument(path_ + ": " + where + ": " + what);
  }
  Result<const JsonValue*> Member(const JsonValue& object, std::string_view key,
                                  JsonValue::Kind kind, const std::string& where) const {
    const JsonValue* value = object.kind == JsonValue::Kind::kObject ? object.Find(key) : nullptr;
    if (value == nullptr || value->kind != kind) {
      return Error(where, "expected member '" + std::string(key) + "' of the right type");
    }
    return value;
  }
  Result<uint32_t> Frame(const JsonValue& value, const std::string& where) const {
    if (value.kind != JsonValue::Kind::kNumber || value.number < 0 || value.number > UINT32_MAX ||
        std::floor(value.number) != value.number) {
      return Error(where, "expected a frame number");
    }
    return static_cast<uint32_t>(value.number);
  }
  Result<FrameRange> Range(const JsonValue& object, std::string_view key,
                           const std::string& where) const {
    MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* value,
                             Member(object, key, JsonValue::Kind::kArray, where));
    if (value->array.size() != 2) return Error(where, std::string(key) + " must be [begin, end]");
    MOCAPDB_ASSIGN_OR_RETURN(uint32_t begin, Frame(value->array[0], where));
    MOCAPDB_ASSIGN_OR_RETURN(uint32_t end, Frame(value->array[1], where));
    if (end < begin) return Error(where, std::string(key) + " ends before it begins");
    return FrameRange{begin, end};
  }

 private:
  std::string path_;
};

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

Result<TransitionsSidecar> ReadSidecar(const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::string text, ReadInputFile(path, kMaxSidecarBytes));
  MOCAPDB_ASSIGN_OR_RETURN(JsonValue root, ParseJson(text, path));
  const SidecarReader reader(path);
  using Kind = JsonValue::Kind;
  TransitionsSidecar sidecar;
  MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* version,
                           reader.Member(root, "version", Kind::kNumber, "top"));
  if (version->number != 1) return reader.Error("version", "only version 1 is known");
  MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* mode,
                           reader.Member(root, "mode", Kind::kString, "top"));
  sidecar.mode = mode->string;
  MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* frame_time,
                           reader.Member(root, "frame_time", Kind::kNumber, "top"));
  sidecar.frame_time = frame_time->number;
  MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* frame_count,
                           reader.Member(root, "frame_count", Kind::kNumber, "top"));
  MOCAPDB_ASSIGN_OR_RETURN(sidecar.frame_count, reader.Frame(*frame_count, "frame_count"));
  MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* segments,
                           reader.Member(root, "segments", Kind::kArray, "top"));
  uint32_t next = 0;
  for (size_t i = 0; i < segments->array.size(); ++i) {
    const JsonValue& item = segments->array[i];
    const std::string where = "segment " + std::to_string(i);
    SidecarSegment segment;
    MOCAPDB_ASSIGN_OR_RETURN(segment.output, reader.Range(item, "output", where));
    MOCAPDB_ASSIGN_OR_RETURN(segment.source, reader.Range(item, "source", where));
    MOCAPDB_ASSIGN_OR_RETURN(const JsonValue* key,
                             reader.Member(item, "key", Kind::kString, where));
    segment.key = key->string;
    if (const JsonValue* cost = item.Find("cost"); cost && cost->kind == Kind::kNumber) {
      segment.cost = cost->number;
    }
    if (const JsonValue* query = item.Find("query"); query && query->kind == Kind::kString) {
      segment.query = query->string;
    }
    if (segment.output.begin != next) {
      return reader.Error(
          where, "does not start where the one before ends (frame " + std::to_string(next) + ")");
    }
    if (segment.output.size() != segment.source.size()) {
      return reader.Error(where, "output and source differ in length");
    }
    next = segment.output.end;
    sidecar.segments.push_back(std::move(segment));
  }
  if (next != sidecar.frame_count) {
    return reader.Error("segments", "cover " + std::to_string(next) + " frames, not frame_count " +
                                        std::to_string(sidecar.frame_count));
  }
  if (const JsonValue* points = root.Find("path"); points != nullptr) {
    for (size_t i = 0; i < points->array.size(); ++i) {
      const JsonValue& p = points->array[i];
      if (p.kind != Kind::kArray || p.array.size() != 2 || p.array[0].kind != Kind::kNumber ||
          p.array[1].kind != Kind::kNumber) {
        return reader.Error("path point " + std::to_string(i + 1), "expected [x, z]");
      }
      sidecar.path.push_back({p.array[0].number, p.array[1].number});
    }
  }
  return sidecar;
}

}  // namespace mocapdb::cli
