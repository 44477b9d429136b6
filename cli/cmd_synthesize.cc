// mocapdb synthesize: the motion synthesis loop of the paper's Figure 1
// (--queries), or motion matching along a ground path (--path, --path-from;
// spec/path-synthesis.md). Both write the transitions sidecar beside the BVH.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/candidate_source.h"
#include "mocapdb/ground_path.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/path_synthesis.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/synthesis.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/query_session.h"
#include "presentation/select_args.h"
#include "presentation/terminal_text.h"
#include "presentation/transitions_sidecar.h"
#include "presentation/writer_args.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb synthesize DB --start KEY --queries Q1 Q2 ... --out OUT\n"
    "                             [--threshold X] [--window N] [--pick first|best]\n"
    "                             [--band R] [--crossfade F] [--json] [--force]\n"
    "       mocapdb synthesize DB --start KEY[@FRAME] --path \"x,z x,z ...\" --out OUT\n"
    "       mocapdb synthesize DB --start KEY[@FRAME] --path-from KEY2 --out OUT\n"
    "                             [--query EXPR] [--speed V] [--search-every S]\n"
    "                             [--blend-halflife S] [--bias X] [--max-frames N]\n"
    "                             [--json] [--force]\n"
    "\n"
    "Starts from the whole motion KEY and, for each phase query in turn, selects a\n"
    "segment that continues what has been made so far (as `mocapdb select` does,\n"
    "against its last N frames) and appends it: the segment is turned to the current\n"
    "heading, its root path continues from the current root position, and every\n"
    "joint's rotation is crossfaded (slerp) over its first F frames. Writes one motion\n"
    "on the start motion's skeleton and frame time to OUT (a regular file,\n"
    "written through a temporary and an atomic rename; an existing one is\n"
    "replaced only with --force; never a device, FIFO, directory or DB itself),\n"
    "in the format of OUT's extension (.bvh .gltf .glb .npz .csv) or --format F,\n"
    "with export's writer options (--unit, --scale, --positions, --csv, --mesh).\n"
    "\n"
    "  --queries Q1 Q2 ...  one phase query per chunk (quote each)\n"
    "  --threshold X        first mode accepts the first candidate under X; when none\n"
    "                       is, the nearest candidate is taken (reported)\n"
    "  --window N           frames compared on each side (default 10)\n"
    "  --pick P             first (the default with --threshold) or best (the default\n"
    "                       without: the nearest candidate of each query); --mode is\n"
    "                       the old spelling\n"
    "  --band R             Sakoe-Chiba band radius in frames (default: none)\n"
    "  --crossfade F        frames blended at each join (default 8)\n"
    "  --json               print the steps as JSON: [{query, key, start_frame,\n"
    "                       end_frame, distance, iterations, fell_back, output}]\n"
    "  --force              replace an existing OUT\n"
    "\n"
    "Motion matching along a path (spec/path-synthesis.md): from frame FRAME of\n"
    "KEY (default its first complete frame), placed on the path's first point and\n"
    "facing along it, every S seconds the pose index (spec/features.md) is searched\n"
    "for the frame whose features best continue the character towards the path\n"
    "(pose from the frame playing, future trajectory and facing from the path);\n"
    "switches are inertialized. The path error is printed.\n"
    "\n"
    "  --path \"x,z ...\"   the ground path, in the motions' own units (the CMU\n"
    "                     iClone rigs: centimetres)\n"
    "  --path-from KEY2   the root's ground path of stored motion KEY2; its mean\n"
    "                     speed is the default speed\n"
    "  --query EXPR       only frames inside the hits of this phase query\n"
    "  --speed V          target speed in units per second (default: the start\n"
    "                     motion's, or KEY2's with --path-from)\n"
    "  --search-every S   seconds between searches (default 0.1)\n"
    "  --blend-halflife S the inertialization's half-life (default 0.1)\n"
    "  --bias X           lower the cost of continuing the clip playing by X\n"
    "  --max-frames N     stop after N frames (default: twice the path's time, and\n"
    "                     a path longer than 500000 frames is refused without it)\n"
    "  --json             print {frame_count, searches, switches, search_us,\n"
    "                     reached_end, path_error: {mean, max, end}, segments}\n"
    "\n"
    "Both modes also write OUT.transitions.json (spec/path-synthesis.md\n"
    "section 3): the segments of the output and where they came from.\n"
    "\n"
    "Exit status: 0 on success, 1 on an error (bad database, unknown key, a query\n"
    "with no candidate of the start motion's skeleton), 2 on a usage error.\n";

std::string StepsJson(const SynthesisResult& result, const std::vector<std::string>& queries) {
  JsonWriter json;
  json.BeginObject();
  json.UintField("frame_count", result.motion.frame_count);
  json.Key("steps");
  json.BeginArray();
  for (size_t i = 0; i < result.steps.size(); ++i) {
    const SynthesisStep& step = result.steps[i];
    json.BeginObject();
    json.StringField("query", queries[i]);
    WriteChoicePlace(json, step.choice);
    json.UintField("iterations", step.iterations);
    json.BoolField("fell_back", step.fell_back);
    json.Key("output");
    WriteFrameSpan(json, step.output);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.Take();
}

Result<double> PositiveOption(const Args& args, const std::string& name, double fallback) {
  auto text = args.Value(name);
  if (!text) return fallback;
  MOCAPDB_ASSIGN_OR_RETURN(double value, ParseDouble(*text, "--" + name));
  if (!(value > 0) || !std::isfinite(value)) {
    return Status::InvalidArgument("--" + name + " must be a positive number");
  }
  return value;
}

std::string PathJson(const PathSynthesisResult& result) {
  JsonWriter json;
  json.BeginObject();
  json.UintField("frame_count", result.motion.frame_count);
  json.UintField("searches", result.searches);
  json.UintField("switches", result.switches);
  json.DoubleField("search_us", result.search_us);
  json.BoolField("reached_end", result.reached_end);
  json.Key("path_error");
  WritePathError(json, result.path_error);
  json.Key("segments");
  json.BeginArray();
  for (const PathSegment& segment : result.segments) {
    json.BeginObject();
    json.StringField("key", segment.key);
    json.Key("source");
    WriteFrameSpan(json, segment.source);
    json.Key("output");
    WriteFrameSpan(json, segment.output);
    json.Key("cost");
    segment.cost ? json.Float(*segment.cost) : json.Null();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.Take();
}

// The first frame of `key` whose features are complete.
Result<uint32_t> FirstCompleteFrame(const PoseIndex& index, const MotionRef& motion) {
  for (uint32_t f = 0; f < motion.frame_count(); ++f) {
    if (index.StoredFeatures(motion.key(), f).ok()) return f;
  }
  return Status::InvalidArgument(std::string(motion.key()) +
                                 ": no frame has complete features (the motion is too short)");
}

// The synthesized motion to `out`, the writer chosen by --format or out's
// extension (checked before the work began), with the writer options.
Status WriteSynthesized(const Motion& motion, const Args& args, const std::string& out,
                        const OutputFileOptions& output) {
  MOCAPDB_ASSIGN_OR_RETURN(MotionFileFormat format, OutputFormatOf(args, out));
  MOCAPDB_ASSIGN_OR_RETURN(MotionFileOptions writer, WriterOptionsOf(args, format));
  writer.source = std::filesystem::path(out).stem().string();
  return WriteMotionFile(motion, format, out, writer, output);
}

int RunPathMode(const Args& args, const OutputFileOptions& output) {
  if (args.Has("queries")) {
    return UsageError("synthesize", "give --queries or a path, not both");
  }
  if (args.Has("path") == args.Has("path-from")) {
    return UsageError("synthesize", "give one of --path and --path-from");
  }
  PathSynthesisOptions options;
  auto interval = PositiveOption(args, "search-every", options.search_interval_seconds);
  auto halflife = PositiveOption(args, "blend-halflife", options.blend_halflife_seconds);
  for (const auto* r : {&interval, &halflife}) {
    if (!r->ok()) return UsageError("synthesize", std::string(r->status().message()));
  }
  options.search_interval_seconds = *interval;
  options.blend_halflife_seconds = *halflife;
  if (args.Has("speed")) {
    auto speed = PositiveOption(args, "speed", 0.0);
    if (!speed.ok()) return UsageError("synthesize", std::string(speed.status().message()));
    options.speed = *speed;
  }
  if (auto bias = args.Value("bias")) {
    auto value = ParseDouble(*bias, "--bias");
    Status checked = value.ok() ? CheckContinuationBias(*value, "--bias") : value.status();
    if (!checked.ok()) return UsageError("synthesize", std::string(checked.message()));
    options.continuation_bias = static_cast<float>(*value);
  }
  if (auto frames = args.Value("max-frames")) {
    auto value = ParseUnsigned(*frames, "--max-frames");
    if (!value.ok() || *value == 0 || *value > UINT32_MAX) {
      return UsageError("synthesize", "--max-frames must be 1 to 4294967295");
    }
    options.max_frames = static_cast<uint32_t>(*value);
  }
  if (Status valid = options.Validate(); !valid.ok()) {
    return UsageError("synthesize", std::string(valid.message()));
  }
  auto start = ParseMotionPoint(*args.Value("start"));
  if (!start.ok()) return UsageError("synthesize", "--start expects KEY or KEY@FRAME");

  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("synthesize", db.status());
  auto index = PoseIndex::Open(**db);
  if (!index.ok()) return Fail("synthesize", index.status());
  DatabaseMotionStore store(**db);

  Result<GroundPath> path = Status::InvalidArgument("no path");
  if (auto text = args.Value("path")) {
    path = GroundPath::Parse(*text, "--path");
  } else {
    const std::string key = *args.Value("path-from");
    auto ref = store.Find(key);
    if (!ref.ok()) return Fail("synthesize", ref.status());
    auto motion = store.Fetch(*ref, {0, ref->frame_count()});
    if (!motion.ok()) return Fail("synthesize", motion.status());
    path = GroundPath::FromRoot(*motion, "--path-from " + key);
    if (path.ok() && !options.speed && motion->frame_count > 1 && motion->frame_time > 0) {
      options.speed = path->length() / ((motion->frame_count - 1) * motion->frame_time);
    }
  }
  if (!path.ok()) return Fail("synthesize", path.status());

  if (auto text = args.Value("query")) {
    auto phases = PhaseIndex::Open(**db);
    if (!phases.ok()) return Fail("synthesize", phases.status());
    auto query = PhaseQuery::Parse(*text, *phases);
    if (!query.ok()) return Fail("synthesize", query.status());
    auto hits = Evaluate(*phases, *query);
    if (!hits.ok()) return Fail("synthesize", hits.status());
    options.segments.emplace();
    for (const QueryHit& hit : *hits) {
      if (!hit.start_frame || !hit.end_frame) continue;
      options.segments->push_back({std::string(hit.key), {*hit.start_frame, *hit.end_frame}});
    }
  }
  auto start_ref = store.Find(start->key);
  if (!start_ref.ok()) return Fail("synthesize", start_ref.status());
  PoseLocation location{start->key, 0};
  if (start->frame) {
    location.frame = *start->frame;
  } else {
    auto first = FirstCompleteFrame(**index, *start_ref);
    if (!first.ok()) return Fail("synthesize", first.status());
    location.frame = *first;
  }

  auto result = SynthesizePath(**index, &store, location, *path, options);
  if (!result.ok()) return Fail("synthesize", result.status());
  const std::string out = *args.Value("out");
  TransitionsSidecar sidecar{
      "path", result->motion.frame_time, result->motion.frame_count, {}, path->points()};
  for (const PathSegment& segment : result->segments) {
    sidecar.segments.push_back({segment.output, segment.key, segment.source,
                                segment.cost ? std::optional<double>(*segment.cost) : std::nullopt,
                                args.Value("query")});
  }
  if (Status status = WriteSynthesized(result->motion, args, out, output); !status.ok()) {
    return Fail("synthesize", status);
  }
  if (Status status = WriteSidecar(sidecar, SidecarPathFor(out), output); !status.ok()) {
    return Fail("synthesize", status);
  }
  if (args.Has("json")) {
    std::printf("%s\n", PathJson(*result).c_str());
    return 0;
  }
  for (const PathSegment& segment : result->segments) {
    std::printf("[%u, %u) <- %s [%u, %u)", segment.output.begin, segment.output.end,
                Printable(segment.key).c_str(), segment.source.begin, segment.source.end);
    if (segment.cost) std::printf(" cost %.6g", *segment.cost);
    std::printf("\n");
  }
  std::printf("%llu searches (%.1f us each), %llu switches%s\n",
              static_cast<unsigned long long>(result->searches),
              result->searches ? result->search_us / result->searches : 0.0,
              static_cast<unsigned long long>(result->switches),
              result->reached_end ? "" : " (stopped at --max-frames before the path's end)");
  std::printf("path error (root to path, file units): mean %.4g, max %.4g, end %.4g over %.4g\n",
              result->path_error.mean, result->path_error.max, result->path_error.end,
              path->length());
  std::printf("wrote %s: %u frames, and %s\n", out.c_str(), result->motion.frame_count,
              SidecarPathFor(out).c_str());
  return 0;
}

int RunSynthesize(const std::vector<std::string>& argv) {
  std::set<std::string> flags = {"json", "force"};
  std::set<std::string> names = {"start",        "queries",        "out",   "threshold",
                                 "window",       "pick",           "band",  "crossfade",
                                 "path",         "path-from",      "query", "speed",
                                 "search-every", "blend-halflife", "bias",  "max-frames"};
  flags.insert(kWriterFlags.begin(), kWriterFlags.end());
  names.insert(kWriterOptions.begin(), kWriterOptions.end());
  Args args(flags, names);
  args.Rename("mode", "pick");
  args.AllowMulti("queries");
  if (auto exit = ParseArgsOrExit("synthesize", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("synthesize", "expected DB");
  if (!args.Has("start") || !args.Has("out")) {
    return UsageError("synthesize", "--start and --out are required");
  }
  const OutputFileOptions output{.overwrite = args.Has("force"),
                                 .protected_files = {args.positional()[0]}};
  // Checked before the work too, so that a refused path costs nothing; a path
  // that can never be written is refused as such before its name is asked for
  // a format.
  const std::string out = *args.Value("out");
  for (const std::string& target : {out, SidecarPathFor(out)}) {
    if (auto checked = CheckOutputPath(target, output); !checked.ok()) {
      return Fail("synthesize", checked.status());
    }
  }
  auto format = OutputFormatOf(args, out);
  if (!format.ok()) return UsageError("synthesize", std::string(format.status().message()));
  if (auto writer = WriterOptionsOf(args, *format); !writer.ok()) {
    return UsageError("synthesize", std::string(writer.status().message()));
  }
  for (const std::string& target : OutputPathsOf(*format, out)) {
    if (auto checked = CheckOutputPath(target, output); !checked.ok()) {
      return Fail("synthesize", checked.status());
    }
  }
  if (args.Has("path") || args.Has("path-from")) return RunPathMode(args, output);
  std::vector<std::string> queries = args.Values("queries");
  if (queries.empty()) {
    return UsageError("synthesize", "--queries, --path or --path-from is required");
  }
  SynthesisOptions options;
  if (Status status = ParseSelectOptions(args, &options.select); !status.ok()) {
    return UsageError("synthesize", std::string(status.message()));
  }
  // Without a threshold `first` would take every query's first hit; the
  // nearest is what a caller without a threshold wants.
  if (!args.Has("pick") && !args.Has("threshold")) options.select.mode = SelectMode::kBest;
  if (options.select.mode == SelectMode::kKBest) {
    return UsageError("synthesize", "--pick must be first or best");
  }
  if (auto text = args.Value("crossfade")) {
    auto frames = ParseUnsigned(*text, "--crossfade");
    if (!frames.ok() || *frames > 10000) {
      return UsageError("synthesize", "--crossfade must be 0 to 10000 frames");
    }
    options.crossfade_frames = static_cast<uint32_t>(*frames);
  }

  auto session = QuerySession::Open(args.positional()[0]);
  if (!session.ok()) return Fail("synthesize", session.status());
  auto parsed = session->ParseAll(queries);
  if (!parsed.ok()) return Fail("synthesize", parsed.status());
  auto sources = [&](size_t step) -> Result<std::unique_ptr<CandidateSource>> {
    MOCAPDB_ASSIGN_OR_RETURN(QueryCursor cursor,
                             QueryCursor::Open(session->index(), (*parsed)[step]));
    return std::unique_ptr<CandidateSource>(new QueryCandidateSource(std::move(cursor)));
  };
  DatabaseMotionStore store(session->db());
  auto result = Synthesize(&store, *args.Value("start"), parsed->size(), sources, options);
  if (!result.ok()) return Fail("synthesize", result.status());
  if (Status status = WriteSynthesized(result->motion, args, *args.Value("out"), output);
      !status.ok()) {
    return Fail("synthesize", status);
  }
  TransitionsSidecar sidecar{
      "queries", result->motion.frame_time, result->motion.frame_count, {}, {}};
  const uint32_t start_frames =
      result->steps.empty() ? result->motion.frame_count : result->steps.front().output.begin;
  sidecar.segments.push_back(
      {{0, start_frames}, *args.Value("start"), {0, start_frames}, std::nullopt, std::nullopt});
  for (size_t i = 0; i < result->steps.size(); ++i) {
    const SynthesisStep& step = result->steps[i];
    sidecar.segments.push_back({step.output,
                                step.choice.key,
                                {step.choice.start_frame, step.choice.end_frame},
                                step.choice.distance,
                                queries[i]});
  }
  const std::string sidecar_path = SidecarPathFor(*args.Value("out"));
  if (Status status = WriteSidecar(sidecar, sidecar_path, output); !status.ok()) {
    return Fail("synthesize", status);
  }

  if (args.Has("json")) {
    std::printf("%s\n", StepsJson(*result, queries).c_str());
    return 0;
  }
  for (size_t i = 0; i < result->steps.size(); ++i) {
    const SynthesisStep& step = result->steps[i];
    std::printf("%zu. %s -> %s frames %u:%u distance %.6g, %llu candidates%s\n", i + 1,
                Printable(queries[i]).c_str(), Printable(step.choice.key).c_str(),
                step.choice.start_frame, step.choice.end_frame, step.choice.distance,
                static_cast<unsigned long long>(step.iterations),
                step.fell_back ? " (none under the threshold: nearest taken)" : "");
  }
  std::printf("wrote %s: %u frames, and %s\n", args.Value("out")->c_str(),
              result->motion.frame_count, sidecar_path.c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(synthesize, "synthesize",
                "chain one selected segment per query into a new motion (BVH)", RunSynthesize);

}  // namespace mocapdb::cli
