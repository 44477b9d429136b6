// Helpers for the query tests: small in-memory phase indexes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"

namespace mocapdb::testing {

struct TestPhase {
  std::string key;
  std::string channel;
  std::string value;
  int64_t start_ms;
  int64_t end_ms;
};

// An index and the bytes it reads from (kept alive together).
struct TestIndex {
  std::vector<std::byte> bytes;
  PhaseIndex index;
};

// Builds an index from phases; fails the test if it does not open.
// `timing` gives every motion whose key is listed raw data.
TestIndex MakeIndex(const std::vector<TestPhase>& phases, TimingSource timing = {});

// The hits of `text`, evaluated eagerly; fails the test on an error.
std::vector<QueryHit> RunEager(const PhaseIndex& index, const std::string& text);
// The same, lazily.
std::vector<QueryHit> RunLazy(const PhaseIndex& index, const std::string& text);

// "key start-end" per hit, for readable comparisons.
std::vector<std::string> Describe(const std::vector<QueryHit>& hits);

}  // namespace mocapdb::testing
