#include "tests/query/phase_test_support.h"

#include <gtest/gtest.h>

#include <sstream>

#include "query/phase_index_builder.h"

namespace mocapdb::testing {

TestIndex MakeIndex(const std::vector<TestPhase>& phases, TimingSource timing) {
  PhaseIndexBuilder builder;
  for (const TestPhase& p : phases) {
    builder.Add(p.key, p.channel, p.value, p.start_ms * 1000, p.end_ms * 1000);
  }
  TestIndex result;
  result.bytes = builder.Build();
  auto index = PhaseIndex::FromBytes(result.bytes, std::move(timing));
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  if (index.ok()) result.index = *index;
  return result;
}

std::vector<QueryHit> RunEager(const PhaseIndex& index, const std::string& text) {
  auto query = PhaseQuery::Parse(text, index);
  EXPECT_TRUE(query.ok()) << query.status().ToString();
  if (!query.ok()) return {};
  auto hits = Evaluate(index, *query);
  EXPECT_TRUE(hits.ok()) << hits.status().ToString();
  return hits.ok() ? *hits : std::vector<QueryHit>{};
}

std::vector<QueryHit> RunLazy(const PhaseIndex& index, const std::string& text) {
  auto query = PhaseQuery::Parse(text, index);
  EXPECT_TRUE(query.ok()) << query.status().ToString();
  if (!query.ok()) return {};
  auto cursor = QueryCursor::Open(index, *query);
  EXPECT_TRUE(cursor.ok()) << cursor.status().ToString();
  std::vector<QueryHit> hits;
  QueryHit hit;
  while (cursor.ok() && cursor->Next(&hit)) hits.push_back(hit);
  return hits;
}

std::vector<std::string> Describe(const std::vector<QueryHit>& hits) {
  std::vector<std::string> lines;
  for (const QueryHit& hit : hits) {
    std::ostringstream line;
    line << hit.key << " " << hit.start_ms << "-" << hit.end_ms;
    lines.push_back(line.str());
  }
  return lines;
}

}  // namespace mocapdb::testing
