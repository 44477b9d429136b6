// ReadSidecar: the transitions sidecar (spec/path-synthesis.md section 3) read
// by nlohmann-json's SAX parser into a TransitionsSidecar directly. No tree of
// values is built: a member the reader does not know is skipped as it streams
// by, so memory follows what the sidecar describes (its segments and path
// points, each bounded), not the count of values in the file.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "base/input_file.h"
#include "presentation/transitions_sidecar.h"

namespace mocapdb::cli {
namespace {

// A sidecar holds a few segments per second of motion: 64 MiB is far above any.
constexpr uint64_t kMaxSidecarBytes = uint64_t{64} << 20;
constexpr size_t kMaxNesting = 64;

// Where the parser is: the container being filled and which member or element
// of it comes next.
enum class Place {
  kTop,       // the root object
  kSegments,  // the "segments" array
  kSegment,   // one segment object
  kRange,     // a segment's "output" or "source" pair
  kPath,      // the "path" array
  kPoint,     // one [x, z] point
  kFrames,    // the "transitions" array
};

struct Level {
  Place place;
  size_t count = 0;  // elements seen (arrays)
};

// The SAX handler. Each callback returns false to stop the parse; `error`
// then says why (or parse_error filled it).
class SidecarSax {
 public:
  using Json = nlohmann::json;

  explicit SidecarSax(const std::string& path) : path_(path) {}

  std::optional<Status> error;
  TransitionsSidecar sidecar;
  std::vector<uint32_t> transitions;
  bool seen_transitions = false;

  bool null() { return Scalar(Plain(Value::kNull)); }
  bool boolean(bool) { return Scalar(Plain(Value::kOther)); }
  bool number_integer(Json::number_integer_t n) { return Scalar(Number(double(n), std::nullopt)); }
  bool number_unsigned(Json::number_unsigned_t n) { return Scalar(Number(double(n), n)); }
  bool number_float(Json::number_float_t n, const Json::string_t&) {
    return Scalar(Number(n, std::nullopt));
  }
  bool string(Json::string_t& text) {
    Value value = Plain(Value::kString);
    value.text = &text;
    return Scalar(value);
  }
  bool binary(Json::binary_t&) { return Scalar(Plain(Value::kOther)); }

  bool start_object(size_t) { return Open(/*object=*/true); }
  bool start_array(size_t) { return Open(/*object=*/false); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }
  bool key(Json::string_t& name) {
    if (skip_ == 0) member_ = name;
    return true;
  }
  bool parse_error(size_t, const std::string&, const nlohmann::detail::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 5: ...": the file's
    // name in place of the library's tag.
    std::string what = e.what();
    const size_t tag = what.find("] ");
    error = Status::InvalidArgument(path_ + ": " +
                                    (tag == std::string::npos ? what : what.substr(tag + 2)));
    return false;
  }

  // The checks that need the whole document. REQUIRES: the parse succeeded.
  Status Finish() const;

 private:
  struct Value {
    enum Kind { kNull, kNumber, kString, kOther };
    Kind kind = kOther;
    double number = 0.0;
    std::optional<uint64_t> whole;  // a non-negative integer as written
    const std::string* text = nullptr;
  };
  static Value Plain(Value::Kind kind) {
    Value value;
    value.kind = kind;
    return value;
  }
  static Value Number(double number, std::optional<uint64_t> whole) {
    Value value = Plain(Value::kNumber);
    value.number = number;
    value.whole = whole;
    return value;
  }

  bool Fail(const std::string& where, const std::string& what) {
    error = Status::InvalidArgument(path_ + ": " + where + ": " + what);
    return false;
  }
  // 1-based, as path points are: the segment being read (the last one started).
  std::string SegmentName() const { return "segment " + std::to_string(sidecar.segments.size()); }
  std::string PointName() const { return "path point " + std::to_string(sidecar.path.size()); }

  bool Nest(Place place) {
    if (stack_.size() == kMaxNesting) return Fail("top", "nested deeper than 64 levels");
    stack_.push_back({place});
    return true;
  }
  bool Open(bool object);
  bool Close();
  bool Scalar(const Value& value);
  bool TopMember(const Value& value);
  bool SegmentMember(const Value& value);
  bool Frame(const Value& value, const std::string& where, uint32_t* out);

  std::string path_;
  std::vector<Level> stack_;
  std::string member_;  // the key of the member whose value comes next
  size_t skip_ = 0;     // > 0: inside an unknown member's value, that many levels deep
  bool have_version_ = false, have_mode_ = false, have_frame_time_ = false;
  bool have_frame_count_ = false, have_segments_ = false, have_path_ = false;
  uint32_t next_frame_ = 0;  // where the next segment must start
  bool have_output_ = false, have_source_ = false, have_key_ = false;
};

bool SidecarSax::Open(bool object) {
  if (skip_ > 0) {
    if (++skip_ > kMaxNesting) return Fail("top", "nested deeper than 64 levels");
    return true;
  }
  if (stack_.empty()) {
    if (!object) return Fail("top", "expected an object");
    return Nest(Place::kTop);
  }
  Level& here = stack_.back();
  switch (here.place) {
    case Place::kTop:
      if (member_ == "segments" || member_ == "path" || member_ == "transitions") {
        if (object) return Fail(member_, "expected an array");
        if (member_ == "segments") {
          if (have_segments_) return Fail("segments", "given twice");
          have_segments_ = true;
          return Nest(Place::kSegments);
        }
        if (member_ == "path") {
          if (have_path_) return Fail("path", "given twice");
          have_path_ = true;
          return Nest(Place::kPath);
        }
        if (seen_transitions) return Fail("transitions", "given twice");
        seen_transitions = true;
        return Nest(Place::kFrames);
      }
      if (member_ == "version" || member_ == "mode" || member_ == "frame_time" ||
          member_ == "frame_count") {
        return Fail(member_, "expected a scalar, not a container");
      }
      skip_ = 1;  // a member this version does not know: skipped, not built
      return true;
    case Place::kSegments:
      if (!object) {
        return Fail("segment " + std::to_string(sidecar.segments.size() + 1), "expected an object");
      }
      if (sidecar.segments.size() == kMaxSidecarSegments) {
        return Fail("segments", "more than " + std::to_string(kMaxSidecarSegments));
      }
      sidecar.segments.emplace_back();
      have_output_ = have_source_ = have_key_ = false;
      return Nest(Place::kSegment);
    case Place::kSegment:
      if (member_ == "output" || member_ == "source") {
        if (object) return Fail(SegmentName() + ": " + member_, "expected [begin, end]");
        bool& have = member_ == "output" ? have_output_ : have_source_;
        if (have) return Fail(SegmentName() + ": " + member_, "given twice");
        have = true;
        return Nest(Place::kRange);
      }
      if (member_ == "key" || member_ == "cost" || member_ == "query") {
        return Fail(SegmentName() + ": " + member_, "expected a scalar, not a container");
      }
      skip_ = 1;
      return true;
    case Place::kPath:
      if (object) {
        return Fail("path point " + std::to_string(sidecar.path.size() + 1), "expected [x, z]");
      }
      if (sidecar.path.size() == kMaxSidecarPathPoints) {
        return Fail("path", "more than " + std::to_string(kMaxSidecarPathPoints) + " points");
      }
      sidecar.path.push_back({std::nan(""), std::nan("")});
      return Nest(Place::kPoint);
    case Place::kRange:
      return Fail(SegmentName() + ": " + member_, "expected [begin, end]");
    case Place::kPoint:
      return Fail(PointName(), "expected [x, z]");
    case Place::kFrames:
      return Fail("transitions", "expected frame numbers");
  }
  return false;
}

bool SidecarSax::Close() {
  if (skip_ > 0) {
    --skip_;
    return true;
  }
  const Level here = stack_.back();
  stack_.pop_back();
  switch (here.place) {
    case Place::kRange:
    case Place::kPoint:
      if (here.count != 2) {
        return Fail(here.place == Place::kPoint ? PointName() : SegmentName(),
                    here.place == Place::kPoint ? "expected [x, z]" : "expected [begin, end]");
      }
      if (here.place == Place::kRange) {
        FrameRange& range =
            member_ == "output" ? sidecar.segments.back().output : sidecar.segments.back().source;
        if (range.end < range.begin)
          return Fail(SegmentName() + ": " + member_, "ends before it begins");
      }
      return true;
    case Place::kSegment: {
      SidecarSegment& segment = sidecar.segments.back();
      if (!have_output_ || !have_source_ || !have_key_) {
        return Fail(SegmentName(), "expected members output, key and source");
      }
      if (segment.output.begin != next_frame_) {
        return Fail(SegmentName(), "does not start where the one before ends (frame " +
                                       std::to_string(next_frame_) + ")");
      }
      if (segment.output.size() != segment.source.size()) {
        return Fail(SegmentName(), "output and source differ in length");
      }
      next_frame_ = segment.output.end;
      return true;
    }
    default:
      return true;
  }
}

bool SidecarSax::Frame(const Value& value, const std::string& where, uint32_t* out) {
  if (value.kind != Value::kNumber || !value.whole || *value.whole > UINT32_MAX) {
    return Fail(where, "expected a frame number (an integer from 0 to 4294967295)");
  }
  *out = static_cast<uint32_t>(*value.whole);
  return true;
}

bool SidecarSax::Scalar(const Value& value) {
  if (skip_ > 0) return true;
  if (stack_.empty()) return Fail("top", "expected an object");
  Level& here = stack_.back();
  switch (here.place) {
    case Place::kTop:
      return TopMember(value);
    case Place::kSegment:
      return SegmentMember(value);
    case Place::kRange: {
      if (here.count >= 2) return Fail(SegmentName() + ": " + member_, "expected [begin, end]");
      FrameRange& range =
          member_ == "output" ? sidecar.segments.back().output : sidecar.segments.back().source;
      return Frame(value, SegmentName() + ": " + member_,
                   here.count++ == 0 ? &range.begin : &range.end);
    }
    case Place::kPoint: {
      if (here.count >= 2) return Fail(PointName(), "expected [x, z]");
      if (value.kind != Value::kNumber || !(std::abs(value.number) <= kMaxGroundCoordinate)) {
        return Fail(PointName(), "expected [x, z], numbers from -1e9 to 1e9");
      }
      GroundPoint& p = sidecar.path.back();
      (here.count++ == 0 ? p.x : p.z) = value.number;
      return true;
    }
    case Place::kFrames: {
      if (transitions.size() == kMaxSidecarSegments) {
        return Fail("transitions", "more than " + std::to_string(kMaxSidecarSegments));
      }
      uint32_t frame = 0;
      if (!Frame(value, "transitions", &frame)) return false;
      transitions.push_back(frame);
      return true;
    }
    case Place::kSegments:
      return Fail("segment " + std::to_string(sidecar.segments.size() + 1), "expected an object");
    case Place::kPath:
      return Fail("path point " + std::to_string(sidecar.path.size() + 1), "expected [x, z]");
  }
  return false;
}

bool SidecarSax::TopMember(const Value& value) {
  bool* have = nullptr;
  if (member_ == "version") {
    have = &have_version_;
    if (value.kind != Value::kNumber || value.whole != 1u) {
      return Fail("version", "only version 1 is known");
    }
  } else if (member_ == "mode") {
    have = &have_mode_;
    if (value.kind != Value::kString || (*value.text != "queries" && *value.text != "path")) {
      return Fail("mode", "expected \"queries\" or \"path\"");
    }
    sidecar.mode = *value.text;
  } else if (member_ == "frame_time") {
    have = &have_frame_time_;
    if (value.kind != Value::kNumber || !(value.number > 0) || !std::isfinite(value.number)) {
      return Fail("frame_time", "expected a positive number of seconds");
    }
    sidecar.frame_time = value.number;
  } else if (member_ == "frame_count") {
    have = &have_frame_count_;
    if (!Frame(value, "frame_count", &sidecar.frame_count)) return false;
  } else if (member_ == "segments" || member_ == "path" || member_ == "transitions") {
    return Fail(member_, "expected an array");
  } else {
    return true;  // a member this version does not know
  }
  if (*have) return Fail(member_, "given twice");
  *have = true;
  return true;
}

bool SidecarSax::SegmentMember(const Value& value) {
  SidecarSegment& segment = sidecar.segments.back();
  const std::string where = SegmentName() + ": " + member_;
  if (member_ == "key") {
    if (value.kind != Value::kString) return Fail(where, "expected a string");
    if (have_key_) return Fail(where, "given twice");
    have_key_ = true;
    segment.key = *value.text;
  } else if (member_ == "cost") {
    if (value.kind == Value::kNull) return true;
    if (value.kind != Value::kNumber || !std::isfinite(value.number)) {
      return Fail(where, "expected a finite number or null");
    }
    segment.cost = value.number;
  } else if (member_ == "query") {
    if (value.kind == Value::kNull) return true;
    if (value.kind != Value::kString) return Fail(where, "expected a string or null");
    segment.query = *value.text;
  } else if (member_ == "output" || member_ == "source") {
    return Fail(where, "expected [begin, end]");
  }
  return true;
}

Status SidecarSax::Finish() const {
  auto missing = [&](const char* name) {
    return Status::InvalidArgument(path_ + ": top: expected member '" + name + "'");
  };
  if (!have_version_) return missing("version");
  if (!have_mode_) return missing("mode");
  if (!have_frame_time_) return missing("frame_time");
  if (!have_frame_count_) return missing("frame_count");
  if (!have_segments_) return missing("segments");
  if (next_frame_ != sidecar.frame_count) {
    return Status::InvalidArgument(path_ + ": segments: cover " + std::to_string(next_frame_) +
                                   " frames, not frame_count " +
                                   std::to_string(sidecar.frame_count));
  }
  if (seen_transitions && transitions != sidecar.Transitions()) {
    return Status::InvalidArgument(path_ +
                                   ": transitions: are not the starts of the segments after the "
                                   "first");
  }
  return Status::Ok();
}

}  // namespace

Result<TransitionsSidecar> ReadSidecar(const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::string text, ReadInputFile(path, kMaxSidecarBytes));
  SidecarSax sax(path);
  const bool parsed = nlohmann::json::sax_parse(text, &sax);
  if (!parsed) {
    return sax.error.value_or(Status::InvalidArgument(path + ": not a JSON document"));
  }
  MOCAPDB_RETURN_IF_ERROR(sax.Finish());
  return std::move(sax.sidecar);
}

}  // namespace mocapdb::cli
