// mocapdb match: motion matching from the command line: the frames of the
// database that best continue KEY@FRAME (spec/features.md section 6).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_cost.h"
#include "mocapdb/pose_index.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/reader_open.h"
#include "presentation/select_args.h"
#include "presentation/terminal_text.h"
#include "search/pose_rerank.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb match DB|CATALOG --after KEY@FRAME [--query EXPR] [--k K]\n"
    "                        [--exclude-near N] [--end-margin N] [--bias X]\n"
    "                        [--budget T] [--rerank dtw] [--window N] [--json]\n"
    "                        [--explain]\n"
    "\n"
    "Searches every frame of DB for the K whose pose features (spec/features.md)\n"
    "are nearest to those of frame FRAME of KEY: the weighted squared distance of\n"
    "the normalised features, exact, ties by key then frame.\n"
    "\n"
    "  --after KEY@FRAME  the current frame (it must be complete: its future\n"
    "                     samples lie inside the motion)\n"
    "  --query EXPR       only frames inside the hits of this phase query; each\n"
    "                     match reports its hit (segment)\n"
    "  --k K              how many matches (default 5)\n"
    "  --exclude-near N   leave out frames FRAME-N..FRAME+N of KEY (default 10)\n"
    "  --end-margin N     leave out the last N complete frames of every motion\n"
    "                     (default 0)\n"
    "  --bias X           lower the cost of frame FRAME+1 of KEY (continuing) by X\n"
    "  --budget T         stop after T (500us, 2ms, 1.5s) with the best so far\n"
    "                     (flagged); --budget-us T is the old spelling\n"
    "  --rerank dtw       order the K matches by the DTW distance of the WINDOW\n"
    "                     frames before FRAME to the WINDOW frames from each match\n"
    "  --window N         frames DTW compares (default 10)\n"
    "  --json             print {matches: [{key, frame, cost, segment, dtw,\n"
    "                     cost_parts: {features: [{feature, cost}], groups:\n"
    "                     [{group, cost}], continuation_bias, total}}], time_us,\n"
    "                     candidate_frames,\n"
    "                     evaluated_frames, budget_exhausted, left_out}\n"
    "  --explain          below each match, its cost per feature (and per group\n"
    "                     the schema names) and the bias,\n"
    "                     with their shares; they sum to the cost (spec/features.md\n"
    "                     section 6.2)\n"
    "\n"
    "Exit status: 0 when a match was found, 1 when none or on an error, 2 on a\n"
    "usage error.\n";

Result<uint32_t> UnsignedOption(const Args& args, const std::string& name, uint32_t fallback) {
  auto text = args.Value(name);
  if (!text) return fallback;
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t value, ParseUnsigned(*text, "--" + name));
  if (value > UINT32_MAX) return Status::InvalidArgument("--" + name + " " + *text + ": too large");
  return static_cast<uint32_t>(value);
}

// The parts of a match's cost, one line each (--explain), shares of the total.
void PrintCostTable(const CostBreakdown& parts) {
  const double total = parts.total;
  auto line = [&](const std::string& name, double cost) {
    std::printf("  %-36s %12.6g %6.1f%%\n", name.c_str(), cost,
                total != 0 ? 100.0 * cost / total : 0.0);
  };
  for (const FeatureCost& feature : parts.features) line(feature.feature, feature.cost);
  for (const GroupCost& group : parts.groups) line("group " + group.group, group.cost);
  if (parts.continuation_bias != 0) line("continuation_bias", parts.continuation_bias);
  std::printf("  %-36s %12.6g\n", "total", total);
}

int RunMatch(const std::vector<std::string>& argv) {
  Args args({"json", "explain"}, {"after", "query", "k", "exclude-near", "end-margin", "bias",
                                  "budget", "rerank", "window"});
  args.Rename("budget-us", "budget", "us");
  if (auto exit = ParseArgsOrExit("match", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("match", "expected DB");
  if (!args.Has("after")) return UsageError("match", "--after KEY@FRAME is required");
  auto point = ParseMotionPoint(*args.Value("after"));
  if (!point.ok() || !point->frame) {
    return UsageError("match", "--after expects KEY@FRAME");
  }
  if (args.Has("rerank") && *args.Value("rerank") != "dtw") {
    return UsageError("match", "--rerank takes 'dtw'");
  }
  PoseSearchOptions options;
  auto k = UnsignedOption(args, "k", 5);
  auto near = UnsignedOption(args, "exclude-near", 10);
  auto margin = UnsignedOption(args, "end-margin", 0);
  auto window = UnsignedOption(args, "window", 10);
  for (const auto* r : {&k, &near, &margin, &window}) {
    if (!r->ok()) return UsageError("match", std::string(r->status().message()));
  }
  if (*k == 0 || *window == 0) return UsageError("match", "--k and --window must be >= 1");
  options.k = *k;
  options.end_margin = *margin;
  if (auto bias = args.Value("bias")) {
    auto value = ParseDouble(*bias, "--bias");
    Status checked = value.ok() ? CheckContinuationBias(*value, "--bias") : value.status();
    if (!checked.ok()) return UsageError("match", std::string(checked.message()));
    options.continuation_bias = static_cast<float>(*value);
  }
  if (auto budget = args.Value("budget")) {
    auto value = ParseDuration(*budget, "--budget");
    if (!value.ok()) return UsageError("match", std::string(value.status().message()));
    // Saturated: above 2^63 - 1 the signed count would turn negative.
    options.budget = std::chrono::microseconds(WholeMicroseconds(*value));
  }

  auto db = OpenLibraryForReading("match", args.positional()[0]);
  if (!db.ok()) return Fail("match", db.status());
  auto index = (*db)->OpenPoseIndex();
  if (!index.ok()) return Fail("match", index.status());
  if (!(*index)->open_note().empty()) {
    std::fprintf(stderr, "mocapdb match: note: %s\n",
                 PrintableLines((*index)->open_note()).c_str());
  }
  const uint32_t frame = *point->frame;
  if (auto query = args.Value("query")) {
    auto phases = (*db)->OpenPhaseIndex();
    if (!phases.ok()) return Fail("match", phases.status());
    auto parsed = PhaseQuery::Parse(*query, *phases);
    if (!parsed.ok()) return Fail("match", parsed.status());
    options.filter = *parsed;
  }
  // In 64 bits, saturated: FRAME + N + 1 past 2^32 - 1 wrapped to the frames before FRAME.
  const uint32_t last =
      static_cast<uint32_t>(std::min<uint64_t>(uint64_t{frame} + *near + 1, UINT32_MAX));
  options.excluded.push_back(
      {point->key, {frame > *near ? frame - static_cast<uint32_t>(*near) : 0, last}});
  options.current = PoseLocation{point->key, frame};
  auto features = (*index)->StoredFeatures(point->key, frame);
  if (!features.ok()) return Fail("match", features.status());

  const auto start = std::chrono::steady_clock::now();
  auto result = (*index)->Search(*features, options);
  const double search_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) return Fail("match", result.status());

  std::vector<RerankedMatch> ranked;
  double rerank_us = 0;
  if (args.Has("rerank")) {
    CatalogMotionStore store(**db);
    auto current = store.Find(point->key);
    if (!current.ok()) return Fail("match", current.status());
    const auto t = std::chrono::steady_clock::now();
    auto reranked = RerankByDtw(&store, *current, frame, *window, result->matches);
    rerank_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t).count();
    if (!reranked.ok()) return Fail("match", reranked.status());
    ranked = std::move(*reranked);
  } else {
    for (const PoseMatch& m : result->matches) ranked.push_back({m, 0.0});
  }

  if (args.Has("json")) {
    JsonWriter json;
    json.BeginObject();
    json.Key("matches");
    json.BeginArray();
    for (const RerankedMatch& r : ranked) {
      json.BeginObject();
      WriteMatchFields(json, r.match);
      Status parts = WriteCostParts(json, **index, *features, r.match, options);
      if (!parts.ok()) return Fail("match", parts);
      if (args.Has("rerank")) {
        json.Key("dtw");
        json.Double(r.dtw);
      }
      json.EndObject();
    }
    json.EndArray();
    WriteMatchTotals(json, *result, search_us, rerank_us, (*index)->left_out());
    json.EndObject();
    std::printf("%s\n", json.str().c_str());
  } else {
    for (const RerankedMatch& r : ranked) {
      std::printf("%s@%u cost %.6g", Printable(r.match.key).c_str(), r.match.frame, r.match.cost);
      if (r.match.segment >= 0) {
        std::printf(" segment %lld frames %u:%u", static_cast<long long>(r.match.segment),
                    r.match.segment_frames.begin, r.match.segment_frames.end);
      }
      if (args.Has("rerank")) std::printf(" dtw %.6g", r.dtw);
      std::printf("\n");
      if (args.Has("explain")) {
        auto parts = ExplainCost(**index, *features, r.match, options);
        if (!parts.ok()) return Fail("match", parts.status());
        PrintCostTable(*parts);
      }
    }
    std::printf("%llu of %llu candidate frames evaluated in %.1f us%s\n",
                static_cast<unsigned long long>(result->evaluated_frames),
                static_cast<unsigned long long>(result->candidate_frames), search_us,
                result->budget_exhausted ? " (budget exhausted: best so far)" : "");
    for (const LeftOutMotion& motion : (*index)->left_out()) {
      std::fprintf(stderr, "mocapdb match: left out %s: %s\n", Printable(motion.key).c_str(),
                   PrintableLines(motion.reason).c_str());
    }
  }
  if (ranked.empty()) {
    std::fprintf(stderr, "mocapdb match: no frame found: %s\n",
                 result->budget_exhausted ? "--budget ran out before any frame was evaluated"
                 : result->candidate_frames == 0
                     ? "no candidate frame is left after the query, --exclude-near and --end-margin"
                     : "no candidate frame could be scored");
    return ReadExit(**db, 1);
  }
  return ReadExit(**db, 0);
}

}  // namespace

MOCAPDB_COMMAND(match, "match", "motion matching: the frames that best continue KEY@FRAME",
                RunMatch);

}  // namespace mocapdb::cli
