// Internal: a PhaseQuery bound to one PhaseIndex (names resolved to label and
// motion ids) and its per-motion evaluation.
//
// Evaluation is motion by motion. NextCandidate(m) finds the smallest motion
// id >= m where the query may hold, by leapfrogging over the label postings
// (which are sorted by motion) without looking at intervals; StartMotion(m)
// and PullHits() then compute that motion's hits as a stream, with sweeps over
// the sorted interval lists (query_evaluator.cc), in the canonical order:
// (start, end, matched phases as (label id, interval id) sequences), only as
// many as are pulled. The eager and the lazy interface both drive this; a
// plan is not thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/status.h"
#include "query/query_node.h"

namespace mocapdb {
namespace query_internal {
class WorkMeter;
}

// One phase of the index: a label and a global interval id.
struct PhaseRef {
  uint32_t label;
  uint64_t interval;
};

// A hit inside one motion: [start_us, end_us] and its phases, a slice of the
// phase arena of the hits' owner.
struct PlanHit {
  int64_t start_us;
  int64_t end_us;
  uint32_t phase_begin;
  uint32_t phase_count;
};

class QueryPlan {
 public:
  // Binds `root` to `index`. Unknown channels and values are InvalidArgument
  // with the nearest known name (pointing into `text`, the query's source, if
  // given). Unknown keys are an error when strict_keys (the text language,
  // where they are typos), else they match nothing (the builder). A tree
  // nested deeper than kMaxPlanDepth (only the builder can make one) is
  // InvalidArgument.
  static Result<std::unique_ptr<QueryPlan>> Bind(const PhaseIndex& index, const QueryNode& root,
                                                 std::string_view text = {},
                                                 bool strict_keys = false,
                                                 const QueryBudget& budget = {});
  ~QueryPlan();

  static constexpr int kMaxPlanDepth = 1000;
  static constexpr uint32_t kNoMotion = UINT32_MAX;
  // The smallest motion id >= motion where the query may have hits, or
  // kNoMotion. REQUIRES: calls with non-decreasing `motion`.
  uint32_t NextCandidate(uint32_t motion);
  // Starts the hits of `motion` (hits() empty, motion_done() false).
  // REQUIRES: motion was returned by NextCandidate (and no call since).
  void StartMotion(uint32_t motion);
  // Computes more hits of the current motion, in canonical order: at least
  // one more in hits(), or motion_done(). Fails with ResourceExhausted when the
  // budget runs out (the hits before stay; the plan is then done).
  Status PullHits();
  // True when the current motion has no more hits (or none was started).
  bool motion_done() const;
  // The current motion's hits computed so far, canonically sorted.
  std::span<const PlanHit> hits() const;
  const std::vector<PhaseRef>& phases() const;
  const PhaseIndex& index() const { return index_; }
  const QueryStats& stats() const { return stats_; }

  struct Node;

 private:
  QueryPlan() = default;
  PhaseIndex index_;  // a copy (small): the plan outlives the caller's object
  std::unique_ptr<Node> root_;
  QueryBudget budget_;
  std::chrono::nanoseconds time_spent_{0};
  QueryStats stats_;
  std::unique_ptr<query_internal::WorkMeter> meter_;  // of the current motion
  uint32_t motion_ = kNoMotion;
};

}  // namespace mocapdb
