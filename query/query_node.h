// Internal: the syntax tree of a PhaseQuery, as built by the parser or the
// builder, before its names are bound to an index (see query_plan.h).
//
// Chains of one operator are single n-ary nodes (`A | B | C` is one kOr with
// three children, `A then B then[<=2s] C` one kThen with two gaps), and the
// key restrictions of one `&` chain are one kKeys node: the depth of a tree is
// the nesting of parentheses, never the length of the query, so no recursion
// over the tree (binding, evaluation, formatting, destruction) grows with a
// flat chain of 30,000 terms.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace mocapdb {

struct QueryNode {
  enum class Kind : uint8_t {
    kPhase,       // channel = value
    kAnyChannel,  // value on any channel
    kAnd,         // children[0] & children[1] & ..., folded left to right
    kOr,          // children[0] | children[1] | ...
    kThen,        // children[0] then[<= gaps_us[0]] children[1] then ...
    kDuration,    // children[0] with duration in [min_us, max_us]
    kKeys,        // children[0] restricted to the motions of every key list
  };
  static constexpr int64_t kUnbounded = std::numeric_limits<int64_t>::max();
  // The bound of `then` when none is given (spec/phase-query.md).
  static constexpr int64_t kDefaultThenGapUs = 1'000'000;

  // One `key=k` or `key in (...)` restriction; 1-based byte positions of the
  // keys in the query text for errors (empty when built by the builder).
  struct KeyList {
    std::vector<std::string> keys;
    std::vector<uint32_t> columns;
  };

  Kind kind = Kind::kPhase;
  std::string channel;
  std::string value;
  // kAnd, kOr, kThen: two or more; kDuration, kKeys: one; leaves: none.
  std::vector<std::shared_ptr<const QueryNode>> children;
  int64_t min_us = 0;              // kDuration
  int64_t max_us = kUnbounded;     // kDuration
  std::vector<int64_t> gaps_us;    // kThen: the bound between children[i] and [i + 1]
  std::vector<KeyList> key_lists;  // kKeys: all apply (their intersection)
  // 1-based byte positions of the names in the query text, for errors; 0
  // when the node came from the builder.
  uint32_t channel_column = 0;
  uint32_t value_column = 0;
};

using QueryNodePtr = std::shared_ptr<const QueryNode>;

}  // namespace mocapdb
