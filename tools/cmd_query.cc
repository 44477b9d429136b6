// mocapdb query: runs a PhaseQuery over a database's phase index.
#include <cstdio>
#include <string>
#include <vector>

#include "mocapdb/phase_query.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/json.h"
#include "tools/query_session.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb query DB 'EXPR' [--lazy] [--limit N] [--json]\n"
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
    "  --limit N  stop after N hits\n"
    "  --json     one JSON object per line: key, start_ms, end_ms, start_frame,\n"
    "             end_frame (null without raw data), phases [{channel, value,\n"
    "             start_ms, end_ms}]\n"
    "\n"
    "Exit status: 0 on success (also with no hits), 1 if the database cannot be read\n"
    "or EXPR is wrong (the message points at the column and suggests the nearest\n"
    "name), 2 on a usage error.\n";

void PrintJson(const QueryHit& hit) {
  JsonWriter json;
  json.BeginObject();
  json.Key("key");
  json.String(hit.key);
  json.Key("start_ms");
  json.Double(hit.start_ms);
  json.Key("end_ms");
  json.Double(hit.end_ms);
  json.Key("start_frame");
  if (hit.start_frame)
    json.Uint(*hit.start_frame);
  else
    json.Null();
  json.Key("end_frame");
  if (hit.end_frame)
    json.Uint(*hit.end_frame);
  else
    json.Null();
  json.Key("phases");
  json.BeginArray();
  for (const MatchedPhase& phase : hit.phases) {
    json.BeginObject();
    json.Key("channel");
    json.String(phase.channel);
    json.Key("value");
    json.String(phase.value);
    json.Key("start_ms");
    json.Double(phase.start_ms);
    json.Key("end_ms");
    json.Double(phase.end_ms);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  std::printf("%s\n", json.str().c_str());
}

void PrintText(const QueryHit& hit) {
  std::printf("%.*s  %.3f-%.3f ms", static_cast<int>(hit.key.size()), hit.key.data(), hit.start_ms,
              hit.end_ms);
  if (hit.start_frame) {
    std::printf("  frames %u-%u", *hit.start_frame, *hit.end_frame);
  } else {
    std::printf("  frames -");
  }
  for (const MatchedPhase& phase : hit.phases) {
    std::printf("  %.*s=%.*s", static_cast<int>(phase.channel.size()), phase.channel.data(),
                static_cast<int>(phase.value.size()), phase.value.data());
  }
  std::printf("\n");
}

int RunQuery(const std::vector<std::string>& argv) {
  Args args({"lazy", "json"}, {"limit"});
  if (auto exit = ParseArgsOrExit("query", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("query", "expected DB and EXPR", kUsage);
  size_t limit = SIZE_MAX;
  if (const auto text = args.Value("limit")) {
    auto parsed = ParseUnsigned(*text, "--limit");
    if (!parsed.ok()) return UsageError("query", std::string(parsed.status().message()), kUsage);
    limit = *parsed;
  }
  auto session = QuerySession::Open(args.positional()[0]);
  if (!session.ok()) return Fail("query", session.status());
  auto query = session->Parse(args.positional()[1]);
  if (!query.ok()) return Fail("query", query.status());
  const PhaseIndex& index = session->index();

  const bool json = args.Has("json");
  size_t count = 0;
  auto print = [&](const QueryHit& hit) {
    json ? PrintJson(hit) : PrintText(hit);
    ++count;
  };
  if (args.Has("lazy")) {
    auto cursor = QueryCursor::Open(index, *query);
    if (!cursor.ok()) return Fail("query", cursor.status());
    QueryHit hit;
    while (count < limit && cursor->Next(&hit)) print(hit);
  } else {
    auto hits = Evaluate(index, *query, limit);
    if (!hits.ok()) return Fail("query", hits.status());
    for (const QueryHit& hit : *hits) print(hit);
  }
  if (!json) std::printf("%zu hits\n", count);
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(query, "query", "find annotated segments with a PhaseQuery", RunQuery);

}  // namespace mocapdb::cli
