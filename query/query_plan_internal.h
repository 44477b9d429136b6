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

// A partial hit of an `&` or `then` chain: its interval, the partial hit of
// the previous stage (in stage 0, the hit of operand 0) it extends, and the
// hit of this stage's operand it was combined with.
struct Step {
  int64_t start_us;
  int64_t end_us;
  uint32_t previous;
  uint32_t operand;
};

// Stage i of a chain: the partial hits of operands 0..i, produced as a stream
// in start order, and where its sweep stands (query_evaluator.cc).
struct ChainStage {
  std::vector<Step> steps;  // [0, ready) final and sorted; the rest share one start
  size_t ready = 0;
  bool exhausted = false;
  size_t left = 0;                   // the next partial hit of stage i - 1 to take
  size_t right = 0;                  // the next hit of operand i to take (`&`)
  std::vector<uint32_t> open_left;   // `&`: intervals of either side that may
  std::vector<uint32_t> open_right;  // still meet an interval to come

  // Back to the start of a motion, keeping the buffers' capacity.
  void Clear() {
    steps.clear();
    ready = 0;
    exhausted = false;
    left = 0;
    right = 0;
    open_left.clear();
    open_right.clear();
  }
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

  // The stream of this node's hits in the current motion: out.hits[0, ready)
  // are final, in canonical order, and never split a group of hits with the
  // same start; each pull adds whole groups or sets exhausted. Everything
  // pulled stays until the motion ends (a parent refers to it by index).
  NodeHits out;
  size_t ready = 0;
  bool exhausted = false;
  std::vector<ChainStage> stages;  // kAnd, kThen: one per operand
  size_t materialized = 0;         // kAnd, kThen: steps of the last stage in out
  std::vector<uint32_t> chosen;    // kAnd, kThen: scratch, an operand hit per stage
  std::vector<size_t> consumed;    // kOr, kDuration, kKeys: per child, hits taken
};

namespace query_internal {

// Counts the work and the bytes of hits held during one motion's evaluation
// against a QueryBudget. Every operator charges what it produces before it
// keeps it and stops as soon as a charge is refused; the first refusal's
// Status is kept. One meter lasts a whole motion (its hits are pulled over
// several calls); the time left is set again at each call.
class WorkMeter {
 public:
  WorkMeter(const QueryBudget& budget, QueryStats* stats);

  // Starts a call that may take `time_left` (when the budget is timed).
  void StartCall(std::chrono::nanoseconds time_left);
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

// Empties the streams of `node` and every node below it, for a new motion.
void ResetNode(QueryPlan::Node* node, WorkMeter* meter);
// One step of `node`'s stream in `motion` (query_evaluator.cc): adds whole
// groups of hits to node->out (advancing node->ready), or takes input and
// drops it (a filter), or sets node->exhausted; a caller pulls until it has
// what it needs. False when the meter refused a charge. REQUIRES:
// !node->exhausted.
bool PullNode(const PhaseIndex& index, WorkMeter* meter, QueryPlan::Node* node, uint32_t motion);

}  // namespace query_internal
}  // namespace mocapdb
