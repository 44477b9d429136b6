// mocapdb evaluate: the measures of spec/evaluation.md for a synthesized BVH.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/number.h"
#include "cli/command.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/ground_path.h"
#include "mocapdb/motion_evaluation.h"
#include "mocapdb/motion_store.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/terminal_text.h"
#include "presentation/transitions_sidecar.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb evaluate OUT.bvh [--db DB] [--path \"x,z ...\" | --path-from KEY]\n"
    "                        [--transitions F1,F2,... | --sidecar FILE]\n"
    "                        [--contact-height H] [--contact-speed V] [--json]\n"
    "\n"
    "Measures a synthesized motion (spec/evaluation.md): foot sliding (the\n"
    "ground-plane speed of a foot while in contact: at most H leg lengths above the\n"
    "motion's lowest foot height and slower than V leg lengths per second), the pose\n"
    "and joint-velocity jump at every transition beside the median of the other\n"
    "frames, the share of frames from each source motion, and the root's path error.\n"
    "\n"
    "  --db DB            take the feet from DB's feature schema (its joint lines);\n"
    "                     needed by --path-from\n"
    "  --path \"x,z ...\"   the path to measure against, in the file's units\n"
    "  --path-from KEY    the root's ground path of KEY in DB\n"
    "  --sidecar FILE     the transitions sidecar (default OUT.bvh.transitions.json,\n"
    "                     when present; it gives the transitions, the sources and,\n"
    "                     from `synthesize --path`, the path)\n"
    "  --transitions F,.. transition frames, instead of the sidecar's\n"
    "  --contact-height H default 0.05\n"
    "  --contact-speed V  default 1.0\n"
    "  --json             print the measures as JSON (spec/evaluation.md section 5)\n"
    "\n"
    "Exit status: 0 on success, 1 on an error (unreadable BVH or sidecar, a skeleton\n"
    "without feet), 2 on a usage error.\n";

// Without --sidecar the default sidecar is read only when something is there
// (a BVH from elsewhere has none); a broken one is then an error, not skipped.
bool SidecarPresent(const std::string& path) {
  std::error_code error;
  return std::filesystem::symlink_status(path, error).type() !=
             std::filesystem::file_type::not_found &&
         !error;
}

struct SourceShare {
  std::string key;
  uint64_t frames = 0;
  double share = 0.0;
};

std::vector<SourceShare> SourceShares(const TransitionsSidecar& sidecar) {
  std::map<std::string, uint64_t> frames;
  for (const SidecarSegment& segment : sidecar.segments)
    frames[segment.key] += segment.output.size();
  std::vector<SourceShare> shares;
  for (const auto& [key, count] : frames) {
    shares.push_back({key, count, sidecar.frame_count ? double(count) / sidecar.frame_count : 0.0});
  }
  std::stable_sort(shares.begin(), shares.end(),
                   [](const SourceShare& a, const SourceShare& b) { return a.frames > b.frames; });
  return shares;
}

Result<std::vector<uint32_t>> ParseFrames(const std::string& text) {
  std::vector<uint32_t> frames;
  const char* at = text.data();
  const char* end = at + text.size();
  while (at != end) {
    uint64_t value = 0;
    const char* stop = ParseUnsignedInteger(at, end, &value);
    if (stop == nullptr || value > UINT32_MAX || (stop != end && *stop != ',')) {
      return Status::InvalidArgument("--transitions: expected frame numbers separated by commas");
    }
    frames.push_back(static_cast<uint32_t>(value));
    at = stop == end ? end : stop + 1;
  }
  return frames;
}

Result<double> Fraction(const Args& args, const std::string& name, double fallback) {
  auto text = args.Value(name);
  if (!text) return fallback;
  MOCAPDB_ASSIGN_OR_RETURN(double value, ParseDouble(*text, "--" + name));
  if (!(value > 0)) return Status::InvalidArgument("--" + name + " must be positive");
  return value;
}

struct Evaluation {
  const Motion* motion = nullptr;
  FootSlidingReport feet;
  std::optional<TransitionReport> transitions;
  std::optional<std::vector<SourceShare>> sources;
  std::optional<PathError> path_error;
};

std::string EvaluationJson(const Evaluation& e) {
  JsonWriter json;
  json.BeginObject();
  json.UintField("frame_count", e.motion->frame_count);
  json.DoubleField("frame_time", e.motion->frame_time);
  json.DoubleField("leg_length", e.feet.leg_length);
  json.DoubleField("ground", e.feet.ground);
  json.Key("feet");
  json.BeginArray();
  for (const FootSliding& foot : e.feet.feet) {
    json.BeginObject();
    json.StringField("role", foot.role);
    json.StringField("joint", foot.joint);
    json.UintField("contact_frames", foot.contact_frames);
    json.DoubleField("mean_speed", foot.mean_speed);
    json.DoubleField("max_speed", foot.max_speed);
    json.DoubleField("distance", foot.distance);
    json.EndObject();
  }
  json.EndArray();
  json.Key("transitions");
  if (!e.transitions) {
    json.Null();
  } else {
    json.BeginObject();
    json.Key("frames");
    json.BeginArray();
    for (const TransitionJump& jump : e.transitions->transitions) {
      json.BeginObject();
      json.UintField("frame", jump.frame);
      json.DoubleField("pose_jump", jump.pose_jump);
      json.DoubleField("velocity_jump", jump.velocity_jump);
      json.EndObject();
    }
    json.EndArray();
    json.Key("unmeasured");
    json.BeginArray();
    for (uint32_t frame : e.transitions->unmeasured) json.Uint(frame);
    json.EndArray();
    json.DoubleField("median_pose_change", e.transitions->median_pose_change);
    json.DoubleField("median_velocity_change", e.transitions->median_velocity_change);
    json.EndObject();
  }
  json.Key("sources");
  if (!e.sources) {
    json.Null();
  } else {
    json.BeginArray();
    for (const SourceShare& s : *e.sources) {
      json.BeginObject();
      json.StringField("key", s.key);
      json.UintField("frames", s.frames);
      json.DoubleField("share", s.share);
      json.EndObject();
    }
    json.EndArray();
  }
  json.Key("path_error");
  if (!e.path_error) {
    json.Null();
  } else {
    WritePathError(json, *e.path_error);
  }
  json.EndObject();
  return json.Take();
}

void PrintEvaluation(const Evaluation& e) {
  std::printf("%u frames at %.6g s; leg length %.4g, ground at %.4g (file units)\n",
              e.motion->frame_count, e.motion->frame_time, e.feet.leg_length, e.feet.ground);
  for (const FootSliding& foot : e.feet.feet) {
    std::printf(
        "foot sliding %s (%s): %u contact frames, mean %.4g max %.4g units/s, %.4g units "
        "slid\n",
        foot.role.c_str(), Printable(foot.joint).c_str(), foot.contact_frames, foot.mean_speed,
        foot.max_speed, foot.distance);
  }
  if (e.transitions) {
    // A pose jump is a sum over joints: it means something only beside the same
    // sum between two ordinary frames, so the two are printed together.
    for (const TransitionJump& jump : e.transitions->transitions) {
      std::printf(
          "transition at %u: pose jump %.4g rad (summed over %zu joints; ordinary frames: "
          "median %.4g), velocity jump %.4g rad/s (median %.4g)\n",
          jump.frame, jump.pose_jump, e.motion->joint_count(), e.transitions->median_pose_change,
          jump.velocity_jump, e.transitions->median_velocity_change);
    }
    for (uint32_t frame : e.transitions->unmeasured) {
      std::printf("transition at %u: not measurable (%s)\n", frame,
                  frame >= e.motion->frame_count ? "past the last frame" : "too near an end");
    }
    std::printf(
        "other frames: median pose change %.4g rad (summed over joints), median velocity change "
        "%.4g rad/s\n",
        e.transitions->median_pose_change, e.transitions->median_velocity_change);
  } else {
    std::printf("transitions: unknown (no sidecar; give --sidecar or --transitions)\n");
  }
  if (e.sources) {
    for (const SourceShare& s : *e.sources) {
      std::printf("source %s: %llu frames, %.1f%%\n", Printable(s.key).c_str(),
                  static_cast<unsigned long long>(s.frames), 100.0 * s.share);
    }
  }
  if (e.path_error) {
    std::printf("path error (root to path): mean %.4g, max %.4g, end %.4g\n", e.path_error->mean,
                e.path_error->max, e.path_error->end);
  }
}

int RunEvaluate(const std::vector<std::string>& argv) {
  Args args({"json"}, {"db", "path", "path-from", "transitions", "sidecar", "contact-height",
                       "contact-speed"});
  if (auto exit = ParseArgsOrExit("evaluate", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("evaluate", "expected OUT.bvh");
  if (args.Has("path") && args.Has("path-from")) {
    return UsageError("evaluate", "give --path or --path-from, not both");
  }
  if (args.Has("path-from") && !args.Has("db")) {
    return UsageError("evaluate", "--path-from needs --db");
  }
  if (args.Has("transitions") && args.Has("sidecar")) {
    return UsageError("evaluate", "give --transitions or --sidecar, not both");
  }
  ContactRule rule;
  auto height = Fraction(args, "contact-height", rule.height_fraction);
  auto speed = Fraction(args, "contact-speed", rule.speed_fraction);
  for (const auto* r : {&height, &speed}) {
    if (!r->ok()) return UsageError("evaluate", std::string(r->status().message()));
  }
  rule = {*height, *speed};
  std::optional<std::vector<uint32_t>> frames;
  if (auto text = args.Value("transitions")) {
    auto parsed = ParseFrames(*text);
    if (!parsed.ok()) return UsageError("evaluate", std::string(parsed.status().message()));
    frames = std::move(*parsed);
  }

  const std::string bvh = args.positional()[0];
  auto document = ReadBvhFile(bvh);
  if (!document.ok()) return Fail("evaluate", document.status());
  const Motion& motion = document->motion;
  if (!(motion.frame_time > 0) || motion.frame_count == 0) {
    return Fail("evaluate", Status::InvalidArgument(bvh + ": no frames or no positive frame time"));
  }

  std::unique_ptr<Database> db;
  FeatureSchema schema = FeatureSchema::Default();
  if (auto path = args.Value("db")) {
    auto opened = Database::Open(*path);
    if (!opened.ok()) return Fail("evaluate", opened.status());
    db = std::move(*opened);
    auto stored = FeatureSchemaOrDefault(*db);
    if (!stored.ok()) return Fail("evaluate", stored.status());
    schema = std::move(*stored);
  }

  std::optional<TransitionsSidecar> sidecar;
  const std::string sidecar_path = args.Value("sidecar").value_or(SidecarPathFor(bvh));
  if (!frames && (args.Has("sidecar") || SidecarPresent(sidecar_path))) {
    auto read = ReadSidecar(sidecar_path);
    if (!read.ok()) return Fail("evaluate", read.status());
    if (read->frame_count != motion.frame_count) {
      return Fail("evaluate",
                  Status::InvalidArgument(sidecar_path + ": describes " +
                                          std::to_string(read->frame_count) + " frames, " + bvh +
                                          " has " + std::to_string(motion.frame_count)));
    }
    frames = read->Transitions();
    sidecar = std::move(*read);
  }

  Evaluation evaluation;
  evaluation.motion = &motion;
  auto binding = schema.Bind(*motion.skeleton, bvh);
  if (!binding.ok()) return Fail("evaluate", binding.status());
  auto feet = MeasureFootSliding(motion, *binding, rule);
  if (!feet.ok()) return Fail("evaluate", feet.status());
  evaluation.feet = std::move(*feet);
  if (frames) evaluation.transitions = MeasureTransitions(motion, *frames);
  if (sidecar) evaluation.sources = SourceShares(*sidecar);

  std::optional<GroundPath> path;
  if (auto text = args.Value("path")) {
    auto parsed = GroundPath::Parse(*text, "--path");
    if (!parsed.ok()) return Fail("evaluate", parsed.status());
    path = std::move(*parsed);
  } else if (auto key = args.Value("path-from")) {
    DatabaseMotionStore store(*db);
    auto ref = store.Find(*key);
    if (!ref.ok()) return Fail("evaluate", ref.status());
    auto source = store.Fetch(*ref, {0, ref->frame_count()});
    if (!source.ok()) return Fail("evaluate", source.status());
    auto parsed = GroundPath::FromRoot(*source, "--path-from " + *key);
    if (!parsed.ok()) return Fail("evaluate", parsed.status());
    path = std::move(*parsed);
  } else if (sidecar && !sidecar->path.empty()) {
    auto parsed = GroundPath::FromPoints(sidecar->path, sidecar_path);
    if (!parsed.ok()) return Fail("evaluate", parsed.status());
    path = std::move(*parsed);
  }
  if (path) evaluation.path_error = MeasurePathError(motion, *path);

  if (args.Has("json")) {
    std::printf("%s\n", EvaluationJson(evaluation).c_str());
  } else {
    PrintEvaluation(evaluation);
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(evaluate, "evaluate",
                "measure a synthesized BVH: foot sliding, transition jumps, sources, path error",
                RunEvaluate);

}  // namespace mocapdb::cli
