// mocapdb synthesize: the motion synthesis loop of the paper's Figure 1.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mocapdb/bvh_writer.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/candidate_source.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/synthesis.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/json.h"
#include "tools/query_session.h"
#include "tools/select_args.h"
#include "tools/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb synthesize DB --start KEY --queries Q1 Q2 ... --out OUT.bvh\n"
    "                             [--threshold X] [--window N] [--pick first|best]\n"
    "                             [--band R] [--crossfade F] [--json] [--force]\n"
    "\n"
    "Starts from the whole motion KEY and, for each phase query in turn, selects a\n"
    "segment that continues what has been made so far (as `mocapdb select` does,\n"
    "against its last N frames) and appends it: the segment is turned to the current\n"
    "heading, its root path continues from the current root position, and every\n"
    "joint's rotation is crossfaded (slerp) over its first F frames. Writes one BVH\n"
    "on the start motion's skeleton and frame time to OUT.bvh (a regular file,\n"
    "written through a temporary and an atomic rename; an existing one is\n"
    "replaced only with --force; never a device, FIFO, directory or DB itself).\n"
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
    "  --force              replace an existing OUT.bvh\n"
    "\n"
    "Exit status: 0 on success, 1 on an error (bad database, unknown key, a query\n"
    "with no candidate of the start motion's skeleton), 2 on a usage error.\n";

std::string StepsJson(const SynthesisResult& result, const std::vector<std::string>& queries) {
  JsonWriter json;
  json.BeginObject();
  json.Key("frame_count");
  json.Uint(result.motion.frame_count);
  json.Key("steps");
  json.BeginArray();
  for (size_t i = 0; i < result.steps.size(); ++i) {
    const SynthesisStep& step = result.steps[i];
    json.BeginObject();
    json.Key("query");
    json.String(queries[i]);
    json.Key("key");
    json.String(step.choice.key);
    json.Key("start_frame");
    json.Uint(step.choice.start_frame);
    json.Key("end_frame");
    json.Uint(step.choice.end_frame);
    json.Key("distance");
    json.Double(step.choice.distance);
    json.Key("iterations");
    json.Uint(step.iterations);
    json.Key("fell_back");
    json.Bool(step.fell_back);
    json.Key("output");
    json.BeginArray();
    json.Uint(step.output.begin);
    json.Uint(step.output.end);
    json.EndArray();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.Take();
}

int RunSynthesize(const std::vector<std::string>& argv) {
  Args args({"json", "force"},
            {"start", "queries", "out", "threshold", "window", "pick", "band", "crossfade"});
  args.Rename("mode", "pick");
  args.AllowMulti("queries");
  if (auto exit = ParseArgsOrExit("synthesize", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("synthesize", "expected DB", kUsage);
  std::vector<std::string> queries = args.Values("queries");
  if (!args.Has("start") || queries.empty() || !args.Has("out")) {
    return UsageError("synthesize", "--start, --queries and --out are required", kUsage);
  }
  const OutputFileOptions output{.overwrite = args.Has("force"),
                                 .protected_files = {args.positional()[0]}};
  // Checked before the work too, so that a refused path costs nothing.
  if (auto target = CheckOutputPath(*args.Value("out"), output); !target.ok()) {
    return Fail("synthesize", target.status());
  }
  SynthesisOptions options;
  if (Status status = ParseSelectOptions(args, &options.select); !status.ok()) {
    return UsageError("synthesize", std::string(status.message()), kUsage);
  }
  // Without a threshold `first` would take every query's first hit; the
  // nearest is what a caller without a threshold wants.
  if (!args.Has("pick") && !args.Has("threshold")) options.select.mode = SelectMode::kBest;
  if (options.select.mode == SelectMode::kKBest) {
    return UsageError("synthesize", "--pick must be first or best", kUsage);
  }
  if (auto text = args.Value("crossfade")) {
    auto frames = ParseUnsigned(*text, "--crossfade");
    if (!frames.ok() || *frames > 10000) {
      return UsageError("synthesize", "--crossfade must be 0 to 10000 frames", kUsage);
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
  if (Status status = WriteBvhFile(result->motion, *args.Value("out"), output); !status.ok()) {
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
  std::printf("wrote %s: %u frames\n", args.Value("out")->c_str(), result->motion.frame_count);
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(synthesize, "synthesize",
                "chain one selected segment per query into a new motion (BVH)", RunSynthesize);

}  // namespace mocapdb::cli
