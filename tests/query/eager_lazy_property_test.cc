// The law of the evaluator: over random indexes and random queries, eager
// evaluation, lazy evaluation and a brute-force reference (every pair of
// phases, no index) return the same hits in the same order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "mocapdb/phase_query.h"
#include "tests/query/phase_test_support.h"

namespace mocapdb {
namespace {

using testing::TestPhase;

// A hit as the reference computes it: key, interval, and phases as
// (channel, value, start, end) in query order.
using PhaseTuple = std::tuple<std::string, std::string, double, double>;
struct RefHit {
  std::string key;
  double start = 0;
  double end = 0;
  std::vector<PhaseTuple> phases;
  auto Tie() const { return std::tie(key, start, end, phases); }
  bool operator<(const RefHit& o) const { return Tie() < o.Tie(); }
  bool operator==(const RefHit& o) const { return Tie() == o.Tie(); }
};

// A random query tree over the vocabulary, mirrored as a reference function.
struct RandomQuery {
  PhaseQuery query = PhaseQuery::Value("x");
  std::function<std::vector<RefHit>()> reference;
};

class Generator {
 public:
  explicit Generator(uint32_t seed) : random_(seed) {}

  std::vector<TestPhase> Phases() {
    std::set<std::tuple<std::string, std::string, std::string, int64_t, int64_t>> seen;
    std::vector<TestPhase> phases;
    const int count = Uniform(1, 60);
    for (int i = 0; i < count; ++i) {
      TestPhase p{Name('k', Uniform(0, 5)), Name('C', Uniform(0, 2)), Name('v', Uniform(0, 3)),
                  Uniform(0, 1000), 0};
      p.end_ms = Uniform(0, 4) == 0 ? p.start_ms : p.start_ms + Uniform(1, 300);
      if (seen.emplace(p.key, p.channel, p.value, p.start_ms, p.end_ms).second) {
        phases.push_back(p);
      }
    }
    return phases;
  }

  RandomQuery Query(const std::vector<TestPhase>& phases, int depth) {
    const int kind = depth == 0 ? Uniform(0, 1) : Uniform(0, 7);
    RandomQuery q;
    if (kind <= 1) {
      const TestPhase& p = phases[Uniform(0, static_cast<int>(phases.size()) - 1)];
      const bool any_channel = kind == 1;
      q.query = any_channel ? PhaseQuery::Value(p.value) : PhaseQuery::Phase(p.channel, p.value);
      q.reference = [&phases, p, any_channel] {
        std::vector<RefHit> hits;
        for (const TestPhase& x : phases) {
          if (x.value != p.value || (!any_channel && x.channel != p.channel)) continue;
          const double s = static_cast<double>(x.start_ms), e = static_cast<double>(x.end_ms);
          hits.push_back({x.key, s, e, {{x.channel, x.value, s, e}}});
        }
        return hits;
      };
      return q;
    }
    RandomQuery left = Query(phases, depth - 1);
    if (kind == 5) {
      const double min_ms = Uniform(0, 150), max_ms = min_ms + Uniform(0, 300);
      q.query = left.query.WithDuration(min_ms, max_ms);
      q.reference = [left, min_ms, max_ms] {
        std::vector<RefHit> hits;
        for (const RefHit& h : left.reference()) {
          if (h.end - h.start >= min_ms && h.end - h.start <= max_ms) hits.push_back(h);
        }
        return hits;
      };
      return q;
    }
    if (kind == 6) {
      std::vector<std::string> keys = {Name('k', Uniform(0, 5)), Name('k', Uniform(0, 5))};
      q.query = left.query.InKeys(keys);
      q.reference = [left, keys] {
        std::vector<RefHit> hits;
        for (const RefHit& h : left.reference()) {
          if (std::find(keys.begin(), keys.end(), h.key) != keys.end()) hits.push_back(h);
        }
        return hits;
      };
      return q;
    }
    RandomQuery right = Query(phases, depth - 1);
    if (kind == 2 || kind == 7) {
      q.query = left.query.And(right.query);
      q.reference = [left, right] {
        std::vector<RefHit> hits;
        for (const RefHit& a : left.reference()) {
          for (const RefHit& b : right.reference()) {
            if (a.key != b.key) continue;
            const double s = std::max(a.start, b.start), e = std::min(a.end, b.end);
            const bool point = a.start == a.end || b.start == b.end;
            if (s < e || (s == e && point)) hits.push_back(Join(a, b, s, e));
          }
        }
        return hits;
      };
    } else if (kind == 3) {
      q.query = left.query.Or(right.query);
      q.reference = [left, right] {
        std::vector<RefHit> hits = left.reference();
        for (const RefHit& b : right.reference()) hits.push_back(b);
        std::sort(hits.begin(), hits.end());
        hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
        return hits;
      };
    } else {
      const double gap = Uniform(0, 400);
      q.query = left.query.Then(right.query, gap);
      q.reference = [left, right, gap] {
        std::vector<RefHit> hits;
        for (const RefHit& a : left.reference()) {
          for (const RefHit& b : right.reference()) {
            if (a.key == b.key && b.start >= a.end && b.start - a.end <= gap) {
              hits.push_back(Join(a, b, a.start, b.end));
            }
          }
        }
        return hits;
      };
    }
    return q;
  }

 private:
  // Built by appending: "k" + std::to_string(n) trips a GCC 12 -Wrestrict false positive.
  static std::string Name(char prefix, int n) {
    std::string name(1, prefix);
    name += std::to_string(n);
    return name;
  }
  static RefHit Join(const RefHit& a, const RefHit& b, double start, double end) {
    RefHit hit{a.key, start, end, a.phases};
    hit.phases.insert(hit.phases.end(), b.phases.begin(), b.phases.end());
    return hit;
  }
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random_); }
  std::mt19937 random_;
};

std::vector<RefHit> FromHits(const std::vector<QueryHit>& hits) {
  std::vector<RefHit> out;
  for (const QueryHit& h : hits) {
    RefHit r{std::string(h.key), h.start_ms, h.end_ms, {}};
    for (const MatchedPhase& p : h.phases) {
      r.phases.emplace_back(std::string(p.channel), std::string(p.value), p.start_ms, p.end_ms);
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string Show(const std::vector<RefHit>& hits) {
  std::ostringstream out;
  for (const RefHit& h : hits) out << h.key << " " << h.start << "-" << h.end << "; ";
  return out.str();
}

TEST(EagerLazyProperty, EagerLazyAndBruteForceAgreeOnRandomIndexes) {
  size_t nonempty = 0;
  for (uint32_t seed = 1; seed <= 400; ++seed) {
    Generator generator(seed);
    const std::vector<TestPhase> phases = generator.Phases();
    const auto data = testing::MakeIndex(phases);
    const RandomQuery q = generator.Query(phases, 3);
    auto eager = Evaluate(data.index, q.query);
    ASSERT_TRUE(eager.ok()) << eager.status().ToString();
    auto cursor = QueryCursor::Open(data.index, q.query);
    ASSERT_TRUE(cursor.ok());
    std::vector<QueryHit> lazy;
    QueryHit hit;
    while (cursor->Next(&hit)) lazy.push_back(hit);
    std::vector<RefHit> expected = q.reference();
    std::sort(expected.begin(), expected.end());
    const std::vector<RefHit> got_eager = FromHits(*eager);
    ASSERT_EQ(got_eager, expected) << "seed " << seed << " query " << q.query.ToString()
                                   << "\n got " << Show(got_eager) << "\nwant " << Show(expected);
    ASSERT_EQ(FromHits(lazy), got_eager) << "seed " << seed << " query " << q.query.ToString();
    nonempty += !expected.empty();
  }
  EXPECT_GT(nonempty, 100u);  // the generator exercises more than empty results
}

TEST(EagerLazyProperty, TextFormOfRandomQueriesGivesTheSameHits) {
  for (uint32_t seed = 1000; seed < 1100; ++seed) {
    Generator generator(seed);
    const std::vector<TestPhase> phases = generator.Phases();
    const auto data = testing::MakeIndex(phases);
    const RandomQuery q = generator.Query(phases, 3);
    const std::string text = q.query.ToString();
    auto parsed = PhaseQuery::Parse(text, data.index);
    if (!parsed.ok()) {
      // Only a key absent from the index is refused in the text form.
      ASSERT_NE(parsed.status().message().find("no phases for motion key"), std::string_view::npos)
          << text << ": " << parsed.status().ToString();
      continue;
    }
    EXPECT_EQ(parsed->ToString(), text);
    auto from_text = Evaluate(data.index, *parsed);
    auto from_builder = Evaluate(data.index, q.query);
    ASSERT_TRUE(from_text.ok() && from_builder.ok());
    EXPECT_EQ(FromHits(*from_text), FromHits(*from_builder)) << text;
  }
}

}  // namespace
}  // namespace mocapdb
