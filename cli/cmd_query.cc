// mocapdb query: runs a PhaseQuery over a database's phase index.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/phase_query.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/plural.h"
#include "presentation/query_session.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb query DB|CATALOG 'EXPR' [--lazy] [--limit N] [--json] [--max-memory MIB]\n"
    "                     [--budget T]\n"
    "\n"
    "Prints the segments of annotated motions where EXPR holds (spec/phase-query.md),\n"
    "ordered by motion key, then start time. Examples:\n"
    "  'Dribble=ForwardD'                 one channel and value\n"
    "  'ForwardD'                         a value on any channel\n"
    "  'Dribble=ForwardD & Hand=Rhand'    both at once (intersection), same motion\n"
    "  'StillD | BackwardD', '(A | B) & C', '\"Person1 (Utterance)\"=yes', 'Track[attr]=v'\n"
    "  'ForwardD then[<=500ms] StillD'    a sequence (default bound 1000 ms)\n"
    "  'ForwardD{>=200ms}', 'ForwardD & key=006_02', 'ForwardD & key in (006_02, 006_03)'\n"
    "Frames are [start_frame, end_frame) from the motion's raw data; none without it.\n"
    "Text output: one line per hit (key, times, frames, matched phases), then the\n"
    "number of hits.\n"
    "\n"
    "  --lazy     evaluate lazily (one hit at a time; the same hits in the same order)\n"
    "  --limit N  stop after N hits: no hit after the N-th is computed, in its\n"
    "             motion or after it\n"
    "  --max-memory MIB  the most memory the hits of one motion may take while they\n"
    "             are computed (default 512); a query that needs more fails\n"
    "  --budget T  the most time evaluation may take, with its unit: 500us, 2ms,\n"
    "             1.5s (default: no limit); --timeout SECONDS is the old spelling\n"
    "  --json     one JSON object per line: key, start_ms, end_ms, start_frame,\n"
    "             end_frame (null without raw data), damaged (true when the\n"
    "             motion's raw data is damaged: frames unknown), phases\n"
    "             [{channel, value, start_ms, end_ms}]\n"
    "A hit whose motion's raw data is damaged shows `frames damaged` and is counted\n"
    "in the summary; the command then exits 1.\n"
    "\n"
    "Exit status: 0 on success (also with no hits), 1 if the database cannot be read,\n"
    "EXPR is wrong (the message points at the column and suggests the nearest\n"
    "name), a hit's raw data is damaged, or evaluation passes --max-memory or\n"
    "--budget (the hits printed before stay valid), 2 on a usage error.\n";

void PrintJson(const QueryHit& hit) {
  JsonWriter json;
  WriteQueryHit(json, hit);
  std::printf("%s\n", json.str().c_str());
}

void PrintText(const QueryHit& hit) {
  std::printf("%s  %.3f-%.3f ms", Printable(hit.key).c_str(), hit.start_ms, hit.end_ms);
  if (hit.start_frame) {
    std::printf("  frames %u:%u", *hit.start_frame, *hit.end_frame);
  } else if (hit.raw_data_damaged) {
    std::printf("  frames damaged");
  } else {
    std::printf("  frames -");
  }
  for (const MatchedPhase& phase : hit.phases) {
    // As a query writes them, so a phase shown can be pasted into the next query.
    std::printf("  %s=%s", PrintableQueryName(phase.channel).c_str(),
                PrintableQueryName(phase.value).c_str());
  }
  std::printf("\n");
}

Result<QueryBudget> ParseBudget(const Args& args) {
  QueryBudget budget;
  if (const auto text = args.Value("max-memory")) {
    MOCAPDB_ASSIGN_OR_RETURN(const uint64_t mib, ParseUnsigned(*text, "--max-memory"));
    if (mib == 0 || mib > (uint64_t{1} << 40)) {
      return Status::InvalidArgument("--max-memory: expected 1 to 2^40 MiB");
    }
    budget.max_memory_bytes = static_cast<size_t>(mib << 20);
  }
  if (const auto text = args.Value("budget")) {
    MOCAPDB_ASSIGN_OR_RETURN(const Microseconds time, ParseDuration(*text, "--budget"));
    if (!(time.count() > 0) || time.count() > 1e12) {
      return Status::InvalidArgument("--budget: expected more than 0 and at most 1e6 s");
    }
    budget.max_time = std::chrono::nanoseconds(static_cast<int64_t>(time.count() * 1e3));
  }
  return budget;
}

int RunQuery(const std::vector<std::string>& argv) {
  Args args({"lazy", "json"}, {"limit", "max-memory", "budget"});
  args.Rename("timeout", "budget", "s");
  if (auto exit = ParseArgsOrExit("query", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("query", "expected DB and EXPR");
  size_t limit = SIZE_MAX;
  if (const auto text = args.Value("limit")) {
    auto parsed = ParseUnsigned(*text, "--limit");
    if (!parsed.ok()) return UsageError("query", std::string(parsed.status().message()));
    limit = *parsed;
  }
  auto budget = ParseBudget(args);
  if (!budget.ok()) return UsageError("query", std::string(budget.status().message()));
  auto db = OpenLibraryForReading("query", args.positional()[0]);
  if (!db.ok()) return Fail("query", db.status());
  auto session = QuerySession::Open(std::move(db).value());
  if (!session.ok()) return Fail("query", session.status());
  auto query = session->Parse(args.positional()[1]);
  if (!query.ok()) return Fail("query", query.status());
  const PhaseIndex& index = session->index();

  const bool json = args.Has("json");
  size_t count = 0;
  size_t damaged = 0;
  size_t without_raw_data = 0;
  auto print = [&](const QueryHit& hit) {
    json ? PrintJson(hit) : PrintText(hit);
    ++count;
    damaged += hit.raw_data_damaged ? 1 : 0;
    without_raw_data += !hit.start_frame && !hit.raw_data_damaged ? 1 : 0;
  };
  if (args.Has("lazy")) {
    auto cursor = QueryCursor::Open(index, *query, *budget);
    if (!cursor.ok()) return Fail("query", cursor.status());
    QueryHit hit;
    while (count < limit && cursor->Next(&hit)) print(hit);
    std::fflush(stdout);
    if (!cursor->status().ok()) return Fail("query", cursor->status());
  } else {
    auto hits = Evaluate(index, *query, limit, *budget);
    if (!hits.ok()) return Fail("query", hits.status());
    for (const QueryHit& hit : *hits) print(hit);
  }
  if (!json) {
    std::printf("%s", Counted(count, "hit").c_str());
    if (damaged > 0) std::printf(" (%zu damaged)", damaged);
    std::printf("\n");
  }
  if (without_raw_data > 0) {
    std::fprintf(stderr,
                 "mocapdb query: note: %s no raw data (`frames -`: annotated keys with no "
                 "motion imported)\n",
                 Counted(without_raw_data, "hit has", "hits have").c_str());
  }
  if (damaged > 0) {
    std::fprintf(stderr,
                 "mocapdb query: %zu hits are in motions whose raw data is damaged (frames "
                 "unknown); `mocapdb check %s` lists the damage\n",
                 damaged, Printable(args.positional()[0]).c_str());
    return 1;
  }
  return ReadExit(session->catalog(), 0);
}

}  // namespace

MOCAPDB_COMMAND(query, "query", "find annotated segments with a PhaseQuery", RunQuery);

}  // namespace mocapdb::cli
