// Internal to query_plan.cc and query_evaluator.cc: the bound tree of a plan
// and the meter that holds evaluation to its budget.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "query/query_plan.h"

namespace mocapdb {

// The hits of one node in the current motion, canonically sorted, with the
// phases they point into.
struct NodeHits {
  std::vector<PlanHit> hits;
  std::vector<PhaseRef> phases;
};

struct QueryPlan::Node {
  struct LabelCursor {
    uint32_t label = 0;
    uint32_t group = 0;  // moves forward only, as motions are visited in order
  };
  QueryNode::Kind kind = QueryNode::Kind::kPhase;
  std::vector<LabelCursor> labels;  // leaves; several for a value on any channel
  std::vector<std::unique_ptr<Node>> children;
  int64_t min_us = 0;  // kDuration
  int64_t max_us = QueryNode::kUnbounded;
  std::vector<int64_t> gaps_us;   // kThen
  std::vector<uint32_t> motions;  // kKeys: sorted, every key list applied
  size_t motion_position = 0;
  NodeHits out;  // empty except while the parent uses it, and at the root
};

namespace query_internal {

// Counts the work and the bytes of hits held during one motion's evaluation
// against a QueryBudget. Every operator charges what it produces before it
// keeps it and stops as soon as a charge is refused; the first refusal's
// Status is kept.
class WorkMeter {
 public:
  WorkMeter(const QueryBudget& budget, std::chrono::nanoseconds time_left, QueryStats* stats);

  // Records `units` of work; false once the time budget is spent (the clock
  // is read every kClockInterval units, so a check costs a few cycles).
  bool Work(uint64_t units);
  // Records `bytes` more held; false when that passes the memory budget.
  bool Hold(uint64_t bytes);
  void Release(uint64_t bytes) { held_ -= std::min(held_, bytes); }
  bool exhausted() const { return !error_.ok(); }
  const Status& error() const { return error_; }

 private:
  static constexpr uint64_t kClockInterval = 4096;
  const QueryBudget& budget_;
  std::chrono::steady_clock::time_point deadline_;
  bool timed_;
  uint64_t held_ = 0;
  uint64_t until_clock_ = kClockInterval;
  QueryStats& stats_;
  Status error_;
};

// Computes node->out for `motion` (query_evaluator.cc). False when the meter
// refused a charge; the nodes' buffers may then hold partial results (clear
// them with ClearHits).
bool EvaluateNode(const PhaseIndex& index, WorkMeter* meter, QueryPlan::Node* node,
                  uint32_t motion);
// Empties the buffers of `node` and of every node below it.
void ClearHits(QueryPlan::Node* node, WorkMeter* meter);

}  // namespace query_internal
}  // namespace mocapdb
