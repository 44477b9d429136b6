// The cost of PhaseQuery (spec/phase-query.md, "Cost"): the worst cases of
// hostile testing, asserted on work counters, the memory budget and result
// equality, never on timings. The flat chains run in a thread with a 256 KiB
// stack: their parsing and evaluation must not recurse with their length.
#include <gtest/gtest.h>
#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "mocapdb/phase_query.h"
#include "query/elan_reader.h"
#include "query/phase_index_builder.h"
#include "query/query_parser.h"
#include "tests/query/phase_test_support.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::MakeIndex;
using testing::TestIndex;
using testing::TestPhase;

constexpr size_t kSmallStack = 256 * 1024;

// Runs `body` in a thread whose stack is kSmallStack bytes.
void OnSmallStack(const std::function<void()>& body) {
  pthread_attr_t attributes;
  ASSERT_EQ(pthread_attr_init(&attributes), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attributes, kSmallStack), 0);
  pthread_t thread;
  auto run = [](void* argument) -> void* {
    (*static_cast<const std::function<void()>*>(argument))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attributes, run, const_cast<std::function<void()>*>(&body)),
            0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
}

// `term` repeated with `separator` as often as fits in the 64 KiB query limit.
std::string FlatChain(const std::string& term, const std::string& separator, size_t* terms) {
  std::string text = term;
  *terms = 1;
  while (text.size() + separator.size() + term.size() <= kMaxQueryBytes) {
    text += separator + term;
    ++*terms;
  }
  return text;
}

struct Outcome {
  Status status;
  std::vector<QueryHit> hits;
  QueryStats stats;
};

Outcome RunLazily(const PhaseIndex& index, const std::string& text, const QueryBudget& budget,
                  size_t limit = SIZE_MAX) {
  Outcome outcome;
  auto query = PhaseQuery::Parse(text, index);
  if (!query.ok()) {
    outcome.status = query.status();
    return outcome;
  }
  auto cursor = QueryCursor::Open(index, *query, budget);
  if (!cursor.ok()) {
    outcome.status = cursor.status();
    return outcome;
  }
  QueryHit hit;
  while (outcome.hits.size() < limit && cursor->Next(&hit)) outcome.hits.push_back(hit);
  outcome.status = cursor->status();
  outcome.stats = cursor->stats();
  return outcome;
}

// One phase in one motion: a chain of it has one hit holding every term.
TEST(QueryCost, FlatChainsOfTheQueryLimitRunOnASmallStackInLinearWork) {
  TestIndex fixture = MakeIndex({{"m", "C", "X", 5, 5}, {"m", "C", "Y", 0, 10}});
  struct Case {
    std::string separator;
    std::string term;
    size_t phases_per_term;  // of the single hit
  };
  for (const Case& c :
       {Case{"|", "X", 0}, Case{"&", "X", 1}, Case{" then[<=0] ", "X", 1}, Case{"&", "Y", 1}}) {
    size_t terms = 0;
    const std::string text = FlatChain(c.term, c.separator, &terms);
    ASSERT_GT(terms, 5000u) << c.separator;
    Outcome outcome;
    OnSmallStack([&] { outcome = RunLazily(fixture.index, text, QueryBudget{}); });
    ASSERT_TRUE(outcome.status.ok()) << c.separator << ": " << outcome.status.ToString();
    ASSERT_EQ(outcome.hits.size(), 1u) << c.separator;
    const size_t phases = c.phases_per_term == 0 ? 1 : terms;
    EXPECT_EQ(outcome.hits[0].phases.size(), phases) << c.separator;
    // Linear: a few units per term (the old evaluator copied i phases at the
    // i-th '&', 5e8 copies here, and ran out of memory).
    EXPECT_LE(outcome.stats.work, 8 * terms) << c.separator;
    EXPECT_LE(outcome.stats.peak_memory_bytes, 128 * terms + 4096) << c.separator;
  }
}

TEST(QueryCost, TheNestingLimitIsOneHundredParentheses) {
  TestIndex fixture = MakeIndex({{"m", "C", "X", 0, 10}});
  const auto nested = [](int depth) {
    return std::string(static_cast<size_t>(depth), '(') + "X" +
           std::string(static_cast<size_t>(depth), ')');
  };
  auto hundred = PhaseQuery::Parse(nested(kMaxQueryDepth), fixture.index);
  EXPECT_TRUE(hundred.ok()) << hundred.status().ToString();
  auto too_deep = PhaseQuery::Parse(nested(kMaxQueryDepth + 1), fixture.index);
  ASSERT_FALSE(too_deep.ok());
  EXPECT_NE(too_deep.status().message().find("more than 100 nested parentheses"),
            std::string_view::npos)
      << too_deep.status().ToString();
}

// 200 phases that all overlap: `A & A & A & A` has 200^4 = 1.6e9 hits. The
// memory budget ends it with a clear error instead of 12 GB.
TEST(QueryCost, DenseFourWayIntersectionStopsAtTheMemoryBudget) {
  std::vector<TestPhase> phases;
  for (int i = 0; i < 200; ++i) phases.push_back({"m", "C", "A", i, 100'000 + i});
  TestIndex fixture = MakeIndex(phases);
  QueryBudget budget;
  budget.max_memory_bytes = 16 << 20;
  const Outcome lazy = RunLazily(fixture.index, "A & A & A & A", budget);
  ASSERT_TRUE(lazy.status.IsResourceExhausted()) << lazy.status.ToString();
  EXPECT_NE(lazy.status.message().find("motion 'm': query exceeds its memory budget of 16 MiB"),
            std::string_view::npos)
      << lazy.status.ToString();
  EXPECT_LE(lazy.stats.peak_memory_bytes, budget.max_memory_bytes + 4096);

  auto query = PhaseQuery::Parse("A & A & A & A", fixture.index);
  ASSERT_TRUE(query.ok());
  auto eager = Evaluate(fixture.index, *query, SIZE_MAX, budget);
  ASSERT_FALSE(eager.ok());
  EXPECT_TRUE(eager.status().IsResourceExhausted()) << eager.status().ToString();
  // Two of them fit: 40,000 hits, each pair once per order.
  const Outcome pairs = RunLazily(fixture.index, "A & A", budget);
  ASSERT_TRUE(pairs.status.ok()) << pairs.status.ToString();
  EXPECT_EQ(pairs.hits.size(), 200u * 200u);
}

// One long B interval and many short ones that end before any A starts: the
// old sweep rescanned every short one for every A (n * m pairs, no hit).
TEST(QueryCost, IntersectionRetiresIntervalsThatCanMeetNothingMore) {
  constexpr int kShort = 20'000;
  constexpr int kLeft = 20'000;
  std::vector<TestPhase> phases{{"m", "C", "B", 0, 10'000'000}};
  for (int j = 0; j < kShort; ++j) phases.push_back({"m", "C", "B", j + 1, j + 2});
  for (int i = 0; i < kLeft; ++i) phases.push_back({"m", "D", "A", 1'000'000 + i, 1'000'001 + i});
  TestIndex fixture = MakeIndex(phases);
  const Outcome outcome = RunLazily(fixture.index, "D=A & C=B", QueryBudget{});
  ASSERT_TRUE(outcome.status.ok()) << outcome.status.ToString();
  ASSERT_EQ(outcome.hits.size(), static_cast<size_t>(kLeft));
  for (const QueryHit& hit : outcome.hits) {
    ASSERT_EQ(hit.phases.size(), 2u);
    EXPECT_EQ(hit.phases[1].end_ms, 10'000'000);
    EXPECT_EQ(hit.end_ms - hit.start_ms, 1);
  }
  const uint64_t input = kShort + 1 + kLeft;
  EXPECT_LE(outcome.stats.work, 8 * (input + outcome.hits.size()));
}

// Chains of `then` on the shared ELAN sample: 1,593 "hold" phases on two
// tiers. Twelve `then` used to take 2.3 GB; now the memory budget holds, and
// a short chain agrees with a count by dynamic programming.
TEST(QueryCost, ThenChainsOnTheSharedSampleKeepToTheBudgetAndAgreeWithACount) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto document = ReadElanFile((data / "eaf/sample_3.0.eaf").string());
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  PhaseIndexBuilder builder;
  std::vector<const AnnotatedPhase*> holds;
  for (const AnnotatedPhase& phase : document->annotations.phases) {
    builder.Add("sample", phase);
    if (phase.value == "hold") holds.push_back(&phase);
  }
  const std::vector<std::byte> bytes = builder.Build();
  auto index = PhaseIndex::FromBytes(bytes, {});
  ASSERT_TRUE(index.ok()) << index.status().ToString();

  // Chains of k holds, each starting 0..1000 ms after the previous ends.
  std::vector<uint64_t> ending(holds.size(), 1);  // chains of length 1 ending at each
  for (int length = 2; length <= 3; ++length) {
    std::vector<uint64_t> next(holds.size(), 0);
    for (size_t b = 0; b < holds.size(); ++b) {
      for (size_t a = 0; a < holds.size(); ++a) {
        const int64_t gap = holds[b]->start_us - holds[a]->end_us;
        if (gap >= 0 && gap <= 1'000'000) next[b] += ending[a];
      }
    }
    ending = std::move(next);
  }
  uint64_t chains = 0;
  for (const uint64_t count : ending) chains += count;

  const Outcome three = RunLazily(*index, "hold then hold then hold", QueryBudget{});
  ASSERT_TRUE(three.status.ok()) << three.status.ToString();
  EXPECT_EQ(three.hits.size(), chains);
  EXPECT_GT(chains, 0u);

  std::string twelve = "hold";
  for (int i = 0; i < 12; ++i) twelve += " then hold";
  QueryBudget budget;
  budget.max_memory_bytes = 64 << 20;
  const Outcome limited = RunLazily(*index, twelve, budget, 10);
  EXPECT_TRUE(limited.status.ok() || limited.status.IsResourceExhausted())
      << limited.status.ToString();
  EXPECT_LE(limited.stats.peak_memory_bytes, budget.max_memory_bytes + 4096);
}

// A lazy query does the work of the motions it needs for its limit only.
TEST(QueryCost, ALazyLimitEvaluatesOnlyTheMotionsItNeeds) {
  std::vector<TestPhase> phases;
  for (int m = 0; m < 2000; ++m) {
    std::string key = "k";
    key += std::to_string(10000 + m);  // not "k" + ...: a GCC 12 -Wrestrict false alarm
    phases.push_back({key, "C", "A", 0, 100});
    phases.push_back({key, "D", "B", 50, 150});
  }
  TestIndex fixture = MakeIndex(phases);
  const Outcome outcome = RunLazily(fixture.index, "A & B", QueryBudget{}, 10);
  ASSERT_TRUE(outcome.status.ok());
  ASSERT_EQ(outcome.hits.size(), 10u);
  EXPECT_LE(outcome.stats.motions_evaluated, 11u);
  EXPECT_LE(outcome.stats.work, 200u);
}

// The clock is read every few thousand units of work: a budget of 1 ns ends
// any query that does that much, deterministically.
TEST(QueryCost, TheTimeBudgetEndsAQuery) {
  std::vector<TestPhase> phases;
  for (int i = 0; i < 200; ++i) phases.push_back({"m", "C", "A", i, 100'000 + i});
  TestIndex fixture = MakeIndex(phases);
  QueryBudget budget;
  budget.max_time = std::chrono::nanoseconds(1);
  const Outcome outcome = RunLazily(fixture.index, "A & A", budget);
  ASSERT_TRUE(outcome.status.IsResourceExhausted()) << outcome.status.ToString();
  EXPECT_NE(outcome.status.message().find("query exceeds its time budget"), std::string_view::npos)
      << outcome.status.ToString();
  EXPECT_TRUE(outcome.hits.empty());
}

}  // namespace
}  // namespace mocapdb
