// mocapdb select: the paper's Algorithm 1 from the command line.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/candidate_source.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/selector.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/plural.h"
#include "presentation/query_session.h"
#include "presentation/reader_open.h"
#include "presentation/select_args.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb select DB|CATALOG --after KEY[@FRAME] --query 'EXPR' [--threshold X]\n"
    "                         [--window N] [--pick first|best] [--k K] [--band R]\n"
    "                         [--budget T] [--json]\n"
    "\n"
    "Chooses, among the segments the phase query EXPR returns (in query order), one\n"
    "that continues the current motion well: the DTW distance between the last N\n"
    "frames of the current motion and the first N frames of the candidate (from\n"
    "its start frame), the frame distance being the sum over joints of the geodesic\n"
    "angle between rotations (radians). The chosen segment's frames are then read\n"
    "from the raw database.\n"
    "\n"
    "  --after KEY[@FRAME]  the current motion: the N frames before FRAME (0-based,\n"
    "                       exclusive), or its last N frames without @FRAME\n"
    "  --query EXPR         a phase query (spec/phase-query.md), e.g.\n"
    "                       'Dribble=ForwardD & Hand=Rhand'\n"
    "  --threshold X        first: accept the first candidate with distance < X\n"
    "                       (default: no threshold)\n"
    "  --window N           frames compared on each side (default 10)\n"
    "  --pick P             first (the paper's algorithm: the first candidate under\n"
    "                       the threshold) or best (the minimum over all candidates).\n"
    "                       Default: first with --threshold, best without (as\n"
    "                       synthesize, the HTTP API and Python); the text output\n"
    "                       says which. --mode is the old spelling\n"
    "  --k K                the K nearest (best is K = 1); --pick k=K is the old\n"
    "                       spelling\n"
    "  --band R             Sakoe-Chiba band radius in frames (default: none)\n"
    "  --budget T           stop after T (500us, 2ms, 1.5s) with the best found so\n"
    "                       far; --budget-us T is the old spelling\n"
    "  --json               print {key, start_frame, end_frame, distance, iterations,\n"
    "                       time_us: {query, dtw, get}, ...} (with --k also choices)\n"
    "\n"
    "Exit status: 0 when a candidate was chosen, 1 when none qualified or on an\n"
    "error (bad database, unknown key, bad query), 2 on a usage error.\n";

using Clock = std::chrono::steady_clock;

std::string ReportJson(const SelectionReport& report, const SelectOptions& options) {
  JsonWriter json;
  WriteSelectionReport(json, report, options);
  return json.Take();
}

// ": 79 of another skeleton, 2 without raw data", or "" when nothing was skipped.
std::string SkipReasons(const SelectionReport& report) {
  std::string reasons;
  auto add = [&](uint64_t count, const char* why) {
    if (count == 0) return;
    reasons += (reasons.empty() ? ": " : ", ") + std::to_string(count) + " " + why;
  };
  add(report.skipped_other_skeleton, "of another skeleton");
  add(report.skipped_no_motion, "without raw data (annotated, never imported)");
  add(report.skipped_no_frames, "starting past their motion's end");
  return reasons;
}

// Which rule chose, and whether it was asked for: the default differs with
// --threshold, and "first" and "best" can be far apart on the same query.
std::string PickLine(const SelectOptions& options, const char* asked) {
  std::string line = "pick ";
  line += options.mode == SelectMode::kFirst  ? "first"
          : options.mode == SelectMode::kBest ? "best"
                                              : "k=" + std::to_string(options.k);
  if (asked) return line + " (" + asked + ")";
  return line + (options.mode == SelectMode::kFirst
                     ? " (the default with --threshold: the paper's first candidate under it)"
                     : " (the default without --threshold: the nearest candidate; --pick first "
                       "takes the query's first hit)");
}

// `pick_asked` is the option that asked for the rule, or nullptr for the default.
void PrintText(const SelectionReport& report, const SelectOptions& options,
               const char* pick_asked) {
  for (const Choice& choice : report.choices) {
    std::printf("%s frames %u:%u distance %.6g%s (candidate %llu)\n", Printable(choice.key).c_str(),
                choice.start_frame, choice.end_frame, choice.distance,
                choice.under_threshold ? "" : " (not under the threshold)",
                static_cast<unsigned long long>(choice.iteration));
  }
  std::printf("%s compared (%llu abandoned early, %llu skipped%s)%s\n",
              Counted(report.iterations, "candidate").c_str(),
              static_cast<unsigned long long>(report.abandoned),
              static_cast<unsigned long long>(report.skipped), SkipReasons(report).c_str(),
              report.budget_exhausted ? ", time budget exhausted" : "");
  std::printf("time: query %.1f us, dtw %.1f us, get %.1f us\n", report.times.query_us,
              report.times.dtw_us, report.times.get_us);
  std::printf("%s\n", PickLine(options, pick_asked).c_str());
}

int RunSelect(const std::vector<std::string>& argv) {
  Args args({"json"}, {"after", "query", "threshold", "window", "pick", "k", "band", "budget"});
  DeclareSelectRenames(&args);
  if (auto exit = ParseArgsOrExit("select", kUsage, argv, &args)) return *exit;
  if (args.Value("pick").value_or("").starts_with("k=")) {
    std::fprintf(stderr,
                 "mocapdb select: warning: --pick k=K is now --k K (the old spelling will be "
                 "removed)\n");
  }
  if (args.positional().size() != 1) return UsageError("select", "expected DB");
  if (!args.Has("after") || !args.Has("query")) {
    return UsageError("select", "--after and --query are required");
  }
  SelectOptions options;
  if (Status status = ParseSelectOptions(args, &options); !status.ok()) {
    return UsageError("select", std::string(status.message()));
  }
  auto after = ParseMotionPoint(*args.Value("after"));
  if (!after.ok()) return UsageError("select", std::string(after.status().message()));

  auto db = OpenLibraryForReading("select", args.positional()[0]);
  if (!db.ok()) return Fail("select", db.status());
  if (auto found = FindMotion(**db, after->key); !found.ok()) return Fail("select", found.status());

  Clock::time_point query_start = Clock::now();
  auto session = QuerySession::Open(std::move(db).value());
  if (!session.ok()) return Fail("select", session.status());
  auto query = session->Parse(*args.Value("query"));
  if (!query.ok()) return Fail("select", query.status());
  auto cursor = QueryCursor::Open(session->index(), *query);
  if (!cursor.ok()) return Fail("select", cursor.status());
  QueryCandidateSource source(std::move(cursor).value());
  double setup_us = std::chrono::duration<double, std::micro>(Clock::now() - query_start).count();

  CatalogMotionStore store(session->catalog());
  auto selector = Selector::Create(&store, options);
  if (!selector.ok()) return UsageError("select", std::string(selector.status().message()));
  // The store's ref: its skeleton id is comparable with every shard's candidates.
  auto current = store.Find(after->key);
  if (!current.ok()) return Fail("select", current.status());
  Status set =
      selector->SetCurrent(*current, after->frame, FrameMetric::AllJoints(current->joint_count()));
  if (!set.ok()) return Fail("select", set);
  auto report = selector->Select(&source);
  if (!report.ok()) return Fail("select", report.status());
  report->times.query_us += setup_us;
  // The source passes over hits without raw data (annotated keys never
  // imported); to the user they are candidates skipped, for that reason.
  report->skipped_no_motion += source.hits_without_frames();
  report->skipped += source.hits_without_frames();

  if (args.Has("json")) {
    std::printf("%s\n", ReportJson(*report, options).c_str());
  } else {
    PrintText(*report, options, args.Has("k") ? "--k" : args.Has("pick") ? "--pick" : nullptr);
  }
  if (report->choices.empty()) {
    return Fail("select", Status::NotFound("no candidate qualified (" +
                                           std::to_string(report->iterations) + " compared)"));
  }
  return ReadExit(session->catalog(), 0);
}

}  // namespace

MOCAPDB_COMMAND(select, "select",
                "choose the query segment that continues a motion best (DTW, Algorithm 1)",
                RunSelect);

}  // namespace mocapdb::cli
