// Internal: the syntax tree of a PhaseQuery, as built by the parser or the
// builder, before its names are bound to an index (see query_plan.h).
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
    kAnd,         // children[0] & children[1]
    kOr,          // children[0] | children[1]
    kThen,        // children[0] then[<= max_us] children[1]
    kDuration,    // children[0] with duration in [min_us, max_us]
    kKeys,        // children[0] restricted to the motions `keys`
  };
  static constexpr int64_t kUnbounded = std::numeric_limits<int64_t>::max();
  // The bound of `then` when none is given (spec/phase-query.md).
  static constexpr int64_t kDefaultThenGapUs = 1'000'000;

  Kind kind = Kind::kPhase;
  std::string channel;
  std::string value;
  std::vector<std::shared_ptr<const QueryNode>> children;
  int64_t min_us = 0;
  int64_t max_us = kUnbounded;
  std::vector<std::string> keys;
  // 1-based byte positions of the names in the query text, for errors; 0
  // when the node came from the builder.
  uint32_t channel_column = 0;
  uint32_t value_column = 0;
  std::vector<uint32_t> key_columns;
};

using QueryNodePtr = std::shared_ptr<const QueryNode>;

}  // namespace mocapdb
