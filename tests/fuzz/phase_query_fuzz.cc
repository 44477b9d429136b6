// Fuzzes the PhaseQuery language and its evaluation: any text is parsed
// against a small fixed index (every quirk the language has a rule for:
// quoted and qualified channel names, a channel named like a keyword, empty
// values, point phases, touching and nested intervals, motions with and
// without raw data). A query that parses is evaluated eagerly and lazily; the
// two must agree hit for hit, in the documented order, and the query's text
// form must parse back to a query with the same hits.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "query/phase_index_builder.h"

namespace {

// Evaluation stops after this many hits, and every evaluation runs under a
// memory and a time budget (spec/phase-query.md, "Cost"): a query like
// `A & A & A & A & ...` has exponentially many intermediate hits, and the
// budget must end it cleanly (ResourceExhausted) well inside the fuzzer's
// -rss_limit_mb and -timeout (scripts/fuzz), never by an out-of-memory abort
// or a hang. Anything else than a clean result or a budget error is a bug.
constexpr size_t kMaxHits = 2000;

mocapdb::QueryBudget Budget() {
  mocapdb::QueryBudget budget;
  budget.max_memory_bytes = size_t{64} << 20;
  budget.max_time = std::chrono::seconds(2);
  return budget;
}

struct FixedPhase {
  const char* key;
  const char* channel;
  const char* value;
  int64_t start_ms;
  int64_t end_ms;
};

constexpr FixedPhase kPhases[] = {
    {"006_02", "Dribble", "ForwardD", 0, 500},
    {"006_02", "Dribble", "ForwardD", 500, 900},
    {"006_02", "Dribble", "StillD", 900, 1400},
    {"006_02", "Dribble", "BackwardD", 1400, 2000},
    {"006_02", "Hand", "Rhand", 100, 400},
    {"006_02", "Hand", "Lhand", 500, 900},
    {"006_02", "Hand", "Rhand", 1000, 1000},
    {"006_02", "Action", "Walk", 0, 2000},
    {"006_03", "Dribble", "ForwardD", 200, 800},
    {"006_03", "Dribble", "ForwardD", 300, 700},
    {"006_03", "Hand", "Rhand", 200, 800},
    {"006_03", "Global error[bodyPart]", "BothArms", 250, 260},
    {"006_03", "then", "key", 0, 100},
    {"006_03", "Action", "", 100, 100},
    {"a b", "Dribble", "StillD", 0, 10},
    {"a b", "Person1 (Utterance)", "yes", 5, 15},
    {"z\xc3\xa9", "Hand", "Lhand", 0, 1},
    {"z\xc3\xa9", "Dribble", "ForwardD", 0, 1},
};

struct FixedIndex {
  std::vector<std::byte> bytes;
  mocapdb::PhaseIndex index;
};

const FixedIndex& Index() {
  static const FixedIndex* const fixed = [] {
    auto* built = new FixedIndex;
    mocapdb::PhaseIndexBuilder builder;
    for (const FixedPhase& phase : kPhases) {
      builder.Add(phase.key, phase.channel, phase.value, phase.start_ms * 1000,
                  phase.end_ms * 1000);
    }
    built->bytes = builder.Build();
    auto timing = [](std::string_view key) -> std::optional<mocapdb::MotionTiming> {
      if (key == "006_02") return mocapdb::MotionTiming{1.0 / 120, 240};
      if (key == "006_03") return mocapdb::MotionTiming{0.0, 0};
      return std::nullopt;
    };
    auto index = mocapdb::PhaseIndex::FromBytes(built->bytes, timing);
    if (!index.ok()) __builtin_trap();
    built->index = *index;
    return built;
  }();
  return *fixed;
}

bool SameHit(const mocapdb::QueryHit& a, const mocapdb::QueryHit& b) {
  if (a.key != b.key || a.start_ms != b.start_ms || a.end_ms != b.end_ms ||
      a.start_frame != b.start_frame || a.end_frame != b.end_frame ||
      a.phases.size() != b.phases.size()) {
    return false;
  }
  for (size_t i = 0; i < a.phases.size(); ++i) {
    const mocapdb::MatchedPhase& p = a.phases[i];
    const mocapdb::MatchedPhase& q = b.phases[i];
    if (p.channel != q.channel || p.value != q.value || p.start_ms != q.start_ms ||
        p.end_ms != q.end_ms) {
      return false;
    }
  }
  return true;
}

// The documented order: key, start, end (phases are not compared here).
bool InOrder(const mocapdb::QueryHit& a, const mocapdb::QueryHit& b) {
  if (a.key != b.key) return a.key < b.key;
  if (a.start_ms != b.start_ms) return a.start_ms < b.start_ms;
  return a.end_ms <= b.end_ms;
}

// The hits of a lazy evaluation, or nullopt when it ran out of budget.
std::optional<std::vector<mocapdb::QueryHit>> Lazy(const mocapdb::PhaseIndex& index,
                                                   const mocapdb::PhaseQuery& query) {
  auto cursor = mocapdb::QueryCursor::Open(index, query, Budget());
  if (!cursor.ok()) __builtin_trap();
  std::vector<mocapdb::QueryHit> hits;
  mocapdb::QueryHit hit;
  while (hits.size() < kMaxHits && cursor->Next(&hit)) hits.push_back(hit);
  if (!cursor->status().ok()) {
    if (!cursor->status().IsResourceExhausted()) __builtin_trap();
    if (cursor->stats().peak_memory_bytes > Budget().max_memory_bytes + (1 << 20)) {
      __builtin_trap();
    }
    return std::nullopt;
  }
  return hits;
}

void CheckHits(const std::vector<mocapdb::QueryHit>& hits) {
  for (size_t i = 0; i < hits.size(); ++i) {
    const mocapdb::QueryHit& hit = hits[i];
    if (hit.start_ms > hit.end_ms || hit.phases.empty()) __builtin_trap();
    if (hit.start_frame.has_value() != hit.end_frame.has_value()) __builtin_trap();
    if (hit.start_frame && *hit.start_frame > *hit.end_frame) __builtin_trap();
    if (i > 0 && !InOrder(hits[i - 1], hit)) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const mocapdb::PhaseIndex& index = Index().index;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto query = mocapdb::PhaseQuery::Parse(text, index);
  if (!query.ok()) {
    if (!query.status().IsInvalidArgument() || query.status().message().empty()) __builtin_trap();
    return 0;
  }
  auto eager = mocapdb::Evaluate(index, *query, kMaxHits, Budget());
  if (!eager.ok()) {
    if (!eager.status().IsResourceExhausted()) __builtin_trap();
    return 0;
  }
  const auto lazy = Lazy(index, *query);
  if (!lazy) return 0;  // the time budget can differ between two runs
  if (eager->size() != lazy->size()) __builtin_trap();
  for (size_t i = 0; i < lazy->size(); ++i) {
    if (!SameHit((*eager)[i], (*lazy)[i])) __builtin_trap();
  }
  CheckHits(*lazy);

  const std::string round_trip = query->ToString();
  auto reparsed = mocapdb::PhaseQuery::Parse(round_trip, index);
  if (!reparsed.ok()) __builtin_trap();
  const auto again = Lazy(index, *reparsed);
  if (!again) return 0;
  if (again->size() != lazy->size()) __builtin_trap();
  for (size_t i = 0; i < lazy->size(); ++i) {
    if (!SameHit((*again)[i], (*lazy)[i])) __builtin_trap();
  }
  return 0;
}
