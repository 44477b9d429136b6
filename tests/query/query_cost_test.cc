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

#include "annotation/elan_reader.h"
#include "mocapdb/phase_query.h"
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
// tiers. Twelve `then` used to take 2.3 GB; now the memory budget holds, a
// short chain agrees with a count by dynamic programming, and longer ones
// give their first hits.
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

  // Chains of k holds, each starting 0..1000 ms after the previous ends,
  // counted by dynamic programming for k = 1..13.
  std::vector<uint64_t> chains(14, 0);
  std::vector<uint64_t> ending(holds.size(), 1);  // chains of length 1 ending at each
  chains[1] = holds.size();
  for (int length = 2; length <= 13; ++length) {
    std::vector<uint64_t> next(holds.size(), 0);
    for (size_t b = 0; b < holds.size(); ++b) {
      for (size_t a = 0; a < holds.size(); ++a) {
        const int64_t gap = holds[b]->start_us - holds[a]->end_us;
        if (gap >= 0 && gap <= 1'000'000) next[b] += ending[a];
      }
    }
    ending = std::move(next);
    for (const uint64_t count : ending) chains[length] += count;
  }

  const Outcome three = RunLazily(*index, "hold then hold then hold", QueryBudget{});
  ASSERT_TRUE(three.status.ok()) << three.status.ToString();
  EXPECT_EQ(three.hits.size(), chains[3]);
  EXPECT_GT(chains[3], 0u);

  // Up to twelve `then` with a limit of 10 and a budget of 64 MiB: the
  // first hits (as many as there are, up to 10), each a chain of holds.
  QueryBudget budget;
  budget.max_memory_bytes = 64 << 20;
  std::string text = "hold";
  for (size_t length = 2; length <= 13; ++length) {
    text += " then hold";
    const Outcome limited = RunLazily(*index, text, budget, 10);
    ASSERT_TRUE(limited.status.ok()) << length << ": " << limited.status.ToString();
    EXPECT_LE(limited.stats.peak_memory_bytes, budget.max_memory_bytes + 4096);
    ASSERT_EQ(limited.hits.size(), std::min<uint64_t>(10, chains[length])) << length;
    for (const QueryHit& hit : limited.hits) {
      ASSERT_EQ(hit.phases.size(), length);
      for (size_t p = 1; p < length; ++p) {
        const double gap = hit.phases[p].start_ms - hit.phases[p - 1].end_ms;
        EXPECT_GE(gap, 0);
        EXPECT_LE(gap, 1000);
      }
      EXPECT_EQ(hit.start_ms, hit.phases.front().start_ms);
    }
  }
  EXPECT_GT(chains[7], 0u);  // the lengths asked for include non-empty results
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
  // The hits returned before the clock was read stay; far from all 40,000.
  EXPECT_LT(outcome.hits.size(), 4096u);
  auto query = PhaseQuery::Parse("A & A", fixture.index);
  ASSERT_TRUE(query.ok());
  auto eager = Evaluate(fixture.index, *query, SIZE_MAX, budget);
  ASSERT_FALSE(eager.ok());
  EXPECT_TRUE(eager.status().IsResourceExhausted()) << eager.status().ToString();
}

// A motion's hits are a stream: the first ten of `A & A & A & A` over 200
// phases that all overlap (1.6e9 hits in that one motion) cost a few hundred
// units of work and fit a 1 MiB budget, lazily and with an eager limit.
TEST(QueryCost, ALimitBoundsTheWorkWithinOneMotion) {
  std::vector<TestPhase> phases;
  for (int i = 0; i < 200; ++i) phases.push_back({"m", "C", "A", i, 100'000 + i});
  TestIndex fixture = MakeIndex(phases);
  QueryBudget budget;
  budget.max_memory_bytes = 1 << 20;
  const Outcome lazy = RunLazily(fixture.index, "A & A & A & A", budget, 10);
  ASSERT_TRUE(lazy.status.ok()) << lazy.status.ToString();
  ASSERT_EQ(lazy.hits.size(), 10u);
  EXPECT_LE(lazy.stats.work, 1000u);
  // By hand: phase i is [i, 100000 + i] ms, so a hit of phases (a, b, c, d)
  // is [max, 100000 + min]. Start 0 only (0,0,0,0); start 1 with end 100000:
  // the tuples over {0, 1} with a 0 and a 1, by phase then in query order.
  const std::vector<std::vector<int>> want = {
      {0, 0, 0, 0}, {0, 0, 0, 1}, {0, 0, 1, 0}, {0, 0, 1, 1}, {0, 1, 0, 0},
      {0, 1, 0, 1}, {0, 1, 1, 0}, {0, 1, 1, 1}, {1, 0, 0, 0}, {1, 0, 0, 1}};
  for (size_t h = 0; h < want.size(); ++h) {
    const QueryHit& hit = lazy.hits[h];
    EXPECT_EQ(hit.start_ms, h == 0 ? 0 : 1) << h;
    EXPECT_EQ(hit.end_ms, 100'000) << h;
    ASSERT_EQ(hit.phases.size(), 4u);
    for (size_t p = 0; p < 4; ++p) EXPECT_EQ(hit.phases[p].start_ms, want[h][p]) << h << "," << p;
  }
  auto query = PhaseQuery::Parse("A & A & A & A", fixture.index);
  ASSERT_TRUE(query.ok());
  auto eager = Evaluate(fixture.index, *query, 10, budget);
  ASSERT_TRUE(eager.ok()) << eager.status().ToString();
  ASSERT_EQ(eager->size(), 10u);
  for (size_t h = 0; h < 10; ++h) {
    EXPECT_EQ((*eager)[h].start_ms, lazy.hits[h].start_ms);
    for (size_t p = 0; p < 4; ++p) {
      EXPECT_EQ((*eager)[h].phases[p].start_ms, lazy.hits[h].phases[p].start_ms);
    }
  }
}

}  // namespace
}  // namespace mocapdb
