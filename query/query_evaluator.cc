// The operators of PhaseQuery within one motion (spec/phase-query.md, "Cost"),
// as streams: each node's hits are pulled group by group (a group: the hits
// with one start), in canonical order, so a reader that wants the first hits
// of a motion makes only the work those need, however many hits follow.
//
// A chain `A & B & C` or `A then B then C` is a row of stages: stage i holds,
// for each partial hit of operands 0..i, its interval and where it came from
// (a partial hit of stage i - 1 and a hit of operand i), never a copy of the
// phases, so a chain of n operands costs O(hits) per stage instead of
// O(hits * i); the phases are written once, for the final hits. Each stage is
// a sweep over inputs in start order: `&` keeps the intervals still open on
// either side and drops one the moment it can meet nothing more, `then`
// binary-searches the window [end, end + gap] of the right operand. Every
// pair examined is a hit or retires an interval, so an operator's work is
// linear in its input and output (plus sorting each group).
//
// Both sweeps emit partial hits whose start is that of the input they are
// taking, which never decreases: a stage's output is a stream in start order
// whose groups are complete as soon as an input with a later start is taken.
// The stages of one chain are driven by a loop, not by recursion, so a chain
// of 30,000 operands runs on a small stack; recursion follows nesting only.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "query/query_plan_internal.h"

namespace mocapdb::query_internal {
namespace {

using Kind = QueryNode::Kind;
using Node = QueryPlan::Node;

int64_t SaturatingAdd(int64_t a, int64_t b) {
  int64_t sum;
  if (__builtin_add_overflow(a, b, &sum)) return b > 0 ? INT64_MAX : INT64_MIN;
  return sum;
}

template <typename A, typename B>
bool StartsBefore(const A& a, const B& b) {
  return a.start_us != b.start_us ? a.start_us < b.start_us : a.end_us <= b.end_us;
}

bool Less(const NodeHits& hits, const PlanHit& a, const PlanHit& b) {
  if (a.start_us != b.start_us) return a.start_us < b.start_us;
  if (a.end_us != b.end_us) return a.end_us < b.end_us;
  const uint32_t n = std::min(a.phase_count, b.phase_count);
  for (uint32_t i = 0; i < n; ++i) {
    const PhaseRef& x = hits.phases[a.phase_begin + i];
    const PhaseRef& y = hits.phases[b.phase_begin + i];
    if (x.label != y.label) return x.label < y.label;
    if (x.interval != y.interval) return x.interval < y.interval;
  }
  return a.phase_count < b.phase_count;
}

// What one turn of a chain stage's sweep achieved.
enum class StageTurn { kProgress, kNeedsLeft, kRefused };

class MotionEvaluator {
 public:
  MotionEvaluator(const PhaseIndex& index, WorkMeter* meter, uint32_t motion)
      : index_(index), meter_(*meter), motion_(motion) {}

  bool Pull(Node* node) {
    switch (node->kind) {
      case Kind::kPhase:
      case Kind::kAnyChannel:
        return Leaf(node);
      case Kind::kAnd:
      case Kind::kThen:
        return Chain(node);
      case Kind::kOr:
        return Union(node);
      case Kind::kDuration:
      case Kind::kKeys:
        return Filter(node);
    }
    return true;
  }

 private:
  // Pulls `node` until hit `position` is ready or the node is exhausted.
  bool Reach(Node* node, size_t position) {
    while (node->ready <= position && !node->exhausted) {
      if (!Pull(node)) return false;
    }
    return true;
  }

  bool Push(NodeHits* out, const PlanHit& hit) {
    out->hits.push_back(hit);
    return meter_.Work(1) && meter_.Hold(sizeof(PlanHit));
  }
  bool CopyPhases(const NodeHits& from, const PlanHit& hit, NodeHits* out) {
    out->phases.insert(out->phases.end(), from.phases.begin() + hit.phase_begin,
                       from.phases.begin() + hit.phase_begin + hit.phase_count);
    return meter_.Work(hit.phase_count) && meter_.Hold(hit.phase_count * sizeof(PhaseRef));
  }
  bool CopyHit(const NodeHits& from, const PlanHit& hit, NodeHits* out) {
    const auto begin = static_cast<uint32_t>(out->phases.size());
    return CopyPhases(from, hit, out) &&
           Push(out, {hit.start_us, hit.end_us, begin, hit.phase_count});
  }
  // Sorts out->hits[from, end) canonically and makes them ready.
  static void Publish(Node* node, size_t from) {
    NodeHits& out = node->out;
    std::sort(out.hits.begin() + static_cast<ptrdiff_t>(from), out.hits.end(),
              [&out](const PlanHit& a, const PlanHit& b) { return Less(out, a, b); });
    node->ready = out.hits.size();
  }

  // Every phase of the leaf's labels in this motion, at once (bounded by the input).
  bool Leaf(Node* node) {
    NodeHits& out = node->out;
    for (Node::LabelCursor& cursor : node->labels) {
      cursor.group = index_.LowerBoundGroup(cursor.label, motion_, cursor.group);
      if (cursor.group == index_.GroupCount(cursor.label) ||
          index_.GroupMotion(cursor.label, cursor.group) != motion_) {
        continue;
      }
      const PhaseIndex::IntervalRange range = index_.GroupIntervals(cursor.label, cursor.group);
      for (uint64_t i = range.first; i < range.first + range.count; ++i) {
        const PhaseInterval interval = index_.Interval(i);
        out.phases.push_back({cursor.label, i});
        if (!meter_.Hold(sizeof(PhaseRef)) ||
            !Push(&out, {interval.start_us, interval.end_us,
                         static_cast<uint32_t>(out.phases.size() - 1), 1})) {
          return false;
        }
      }
    }
    if (node->labels.size() > 1) {
      Publish(node, 0);
    } else {
      node->ready = out.hits.size();
    }
    node->exhausted = true;
    return true;
  }

  // `Q{bounds}` and `Q & key=...`: the child's hits that pass, copied.
  bool Filter(Node* node) {
    if (node->kind == Kind::kKeys &&
        !std::binary_search(node->motions.begin(), node->motions.end(), motion_)) {
      node->exhausted = true;
      return true;
    }
    Node& child = *node->children[0];
    node->consumed.resize(1);
    size_t& taken = node->consumed[0];
    if (!Reach(&child, taken)) return false;
    if (taken >= child.ready) {
      node->exhausted = true;
      return true;
    }
    if (!meter_.Work(child.ready - taken)) return false;
    for (; taken < child.ready; ++taken) {
      const PlanHit& hit = child.out.hits[taken];
      const int64_t duration = hit.end_us - hit.start_us;
      if (node->kind == Kind::kDuration && (duration < node->min_us || duration > node->max_us)) {
        continue;
      }
      if (!CopyHit(child.out, hit, &node->out)) return false;
    }
    node->ready = node->out.hits.size();  // a filter keeps its child's order
    return true;
  }

  // Every hit of every operand, each once: the next start group of all of them.
  bool Union(Node* node) {
    node->consumed.resize(node->children.size());
    int64_t start = INT64_MAX;
    bool any = false;
    for (size_t c = 0; c < node->children.size(); ++c) {
      Node& child = *node->children[c];
      if (!Reach(&child, node->consumed[c])) return false;
      if (node->consumed[c] < child.ready) {
        start = std::min(start, child.out.hits[node->consumed[c]].start_us);
        any = true;
      }
    }
    if (!any) {
      node->exhausted = true;
      return true;
    }
    NodeHits& out = node->out;
    const size_t from = out.hits.size();
    for (size_t c = 0; c < node->children.size(); ++c) {
      Node& child = *node->children[c];
      size_t& taken = node->consumed[c];
      for (; taken < child.ready && child.out.hits[taken].start_us == start; ++taken) {
        if (!CopyHit(child.out, child.out.hits[taken], &out)) return false;
      }
    }
    Publish(node, from);
    const auto same = [&](const PlanHit& a, const PlanHit& b) {
      return !Less(out, a, b) && !Less(out, b, a);
    };
    const auto kept =
        std::unique(out.hits.begin() + static_cast<ptrdiff_t>(from), out.hits.end(), same);
    meter_.Release(static_cast<uint64_t>(out.hits.end() - kept) * sizeof(PlanHit));
    out.hits.erase(kept, out.hits.end());
    node->ready = out.hits.size();
    return true;
  }

  // `&` and `then` chains: the next groups of the last stage, with their phases.
  bool Chain(Node* node) {
    const size_t n = node->children.size();
    if (node->stages.size() != n) node->stages.resize(n);
    ChainStage& last = node->stages[n - 1];
    while (last.ready <= node->materialized && !last.exhausted) {
      if (!Drive(node, n - 1)) return false;
    }
    if (node->materialized >= last.ready) {
      node->exhausted = true;
      return true;
    }
    const size_t from = node->out.hits.size();
    std::vector<uint32_t>& chosen = node->chosen;
    chosen.resize(n);
    for (; node->materialized < last.ready; ++node->materialized) {
      uint32_t at = static_cast<uint32_t>(node->materialized);
      for (size_t i = n; i-- > 0;) {
        chosen[i] = node->stages[i].steps[at].operand;
        at = node->stages[i].steps[at].previous;
      }
      const Step& step = last.steps[node->materialized];
      PlanHit hit{step.start_us, step.end_us, static_cast<uint32_t>(node->out.phases.size()), 0};
      for (size_t i = 0; i < n; ++i) {
        const NodeHits& operand = node->children[i]->out;
        const PlanHit& part = operand.hits[chosen[i]];
        if (!CopyPhases(operand, part, &node->out)) return false;
        hit.phase_count += part.phase_count;
      }
      if (!Push(&node->out, hit)) return false;
    }
    Publish(node, from);
    return true;
  }

  // Turns the stages below and at `target` until `target` makes progress.
  // A stage that needs input hands the turn down to the stage before it, and
  // back up once that one progressed: a loop, whatever the chain's length.
  bool Drive(Node* node, size_t target) {
    size_t stage = target;
    while (true) {
      switch (Turn(node, stage)) {
        case StageTurn::kRefused:
          return false;
        case StageTurn::kNeedsLeft:
          --stage;
          break;
        case StageTurn::kProgress:
          if (stage == target) return true;
          ++stage;
          break;
      }
    }
  }

  // Ends the pending group of `stage` (every step from `ready` on: one start)
  // sorted by end, the order the next stage's sweep needs (a point before the
  // intervals that start where it is).
  static void EndGroup(ChainStage* stage) {
    std::sort(stage->steps.begin() + static_cast<ptrdiff_t>(stage->ready), stage->steps.end(),
              [](const Step& a, const Step& b) { return a.end_us < b.end_us; });
    stage->ready = stage->steps.size();
  }
  static StageTurn Finish(ChainStage* stage) {
    EndGroup(stage);
    stage->exhausted = true;
    return StageTurn::kProgress;
  }
  // True (and the group ended) when the pending group is complete because the
  // next input starts later.
  static bool GroupEndsBefore(ChainStage* stage, int64_t next_start) {
    if (stage->steps.size() == stage->ready || next_start <= stage->steps[stage->ready].start_us) {
      return false;
    }
    EndGroup(stage);
    return true;
  }

  StageTurn Turn(Node* node, size_t i) {
    ChainStage& stage = node->stages[i];
    if (stage.exhausted) return StageTurn::kProgress;
    if (i == 0) return FirstStage(node);
    ChainStage& left = node->stages[i - 1];
    if (stage.left >= left.ready && !left.exhausted) return StageTurn::kNeedsLeft;
    const bool progressed = node->kind == Kind::kAnd ? Intersect(node, i) : Sequence(node, i);
    if (meter_.exhausted()) return StageTurn::kRefused;
    return progressed || stage.exhausted ? StageTurn::kProgress : StageTurn::kNeedsLeft;
  }

  // Stage 0: the hits of operand 0 as partial hits.
  StageTurn FirstStage(Node* node) {
    ChainStage& stage = node->stages[0];
    Node& operand = *node->children[0];
    if (!Reach(&operand, stage.steps.size())) return StageTurn::kRefused;
    if (stage.steps.size() >= operand.ready) {
      stage.exhausted = true;
      return StageTurn::kProgress;
    }
    for (auto h = static_cast<uint32_t>(stage.steps.size()); h < operand.ready; ++h) {
      const PlanHit& hit = operand.out.hits[h];
      stage.steps.push_back({hit.start_us, hit.end_us, h, h});
      if (!meter_.Hold(sizeof(Step))) return StageTurn::kRefused;
    }
    stage.ready = stage.steps.size();
    return StageTurn::kProgress;
  }

  // Pairs of the previous stage's partial hits and operand i's hits that
  // share a segment of positive length, or a point when one of them is a
  // point. Inputs are taken in start order from either side; each is paired
  // with the inputs of the other side still open. An open interval that ended
  // before the current start, or at it when neither is a point, can meet
  // nothing later (points at a start come before the intervals that start
  // there) and is retired when met. Returns true when a group was ended
  // (false: the previous stage must give more first, or a refusal).
  bool Intersect(Node* node, size_t i) {
    ChainStage& stage = node->stages[i];
    const ChainStage& left = node->stages[i - 1];
    Node& operand = *node->children[i];
    const std::vector<PlanHit>& right = operand.out.hits;
    const auto pair = [&](int64_t start, int64_t end, bool point, auto& open, const auto& other,
                          auto emit) {
      for (size_t k = 0; k < open.size();) {
        const auto& y = other[open[k]];
        const bool y_point = y.start_us == y.end_us;
        if (!meter_.Work(1)) return false;
        if (y.end_us < start || (y.end_us == start && !point && !y_point)) {
          open[k] = open.back();
          open.pop_back();
          continue;
        }
        if (!emit(open[k], start, std::min(end, y.end_us))) return false;
        ++k;
      }
      return true;
    };
    while (true) {
      if (stage.left >= left.ready && !left.exhausted) return false;  // needs the left
      const bool left_done = stage.left >= left.ready;
      if (left_done && stage.open_left.empty()) return Finish(&stage), true;
      if (!Reach(&operand, stage.right)) return false;
      const bool right_done = stage.right >= operand.ready;
      if (right_done && (stage.open_right.empty() || left_done)) return Finish(&stage), true;
      const bool take_left =
          right_done || (!left_done && StartsBefore(left.steps[stage.left], right[stage.right]));
      const int64_t start =
          take_left ? left.steps[stage.left].start_us : right[stage.right].start_us;
      if (GroupEndsBefore(&stage, start)) return true;
      if (take_left) {
        const Step& x = left.steps[stage.left];
        const auto l = static_cast<uint32_t>(stage.left);
        const auto emit = [&](uint32_t r, int64_t from, int64_t to) {
          stage.steps.push_back({from, to, l, r});
          return meter_.Hold(sizeof(Step));
        };
        if (!pair(x.start_us, x.end_us, x.start_us == x.end_us, stage.open_right, right, emit)) {
          return false;
        }
        stage.open_left.push_back(l);
        ++stage.left;
      } else {
        const PlanHit& x = right[stage.right];
        const auto r = static_cast<uint32_t>(stage.right);
        const auto emit = [&](uint32_t l, int64_t from, int64_t to) {
          stage.steps.push_back({from, to, l, r});
          return meter_.Hold(sizeof(Step));
        };
        if (!pair(x.start_us, x.end_us, x.start_us == x.end_us, stage.open_left, left.steps,
                  emit)) {
          return false;
        }
        stage.open_right.push_back(r);
        ++stage.right;
      }
    }
  }

  // Pairs where operand i's hit starts 0..gap after the previous stage's
  // partial hit ends: for each of those, the operand is pulled past the end
  // of its window, binary-searched, and only hits are formed.
  bool Sequence(Node* node, size_t i) {
    ChainStage& stage = node->stages[i];
    const ChainStage& left = node->stages[i - 1];
    Node& operand = *node->children[i];
    const int64_t gap = node->gaps_us[i - 1];
    while (true) {
      if (stage.left >= left.ready) {
        if (!left.exhausted) return false;
        return Finish(&stage), true;
      }
      const Step& a = left.steps[stage.left];
      if (GroupEndsBefore(&stage, a.start_us)) return true;
      const int64_t latest = SaturatingAdd(a.end_us, gap);
      while (!operand.exhausted &&
             (operand.ready == 0 || operand.out.hits[operand.ready - 1].start_us <= latest)) {
        if (!Pull(&operand)) return false;
      }
      const auto ready_end = operand.out.hits.begin() + static_cast<ptrdiff_t>(operand.ready);
      auto b = std::partition_point(operand.out.hits.begin(), ready_end,
                                    [&](const PlanHit& hit) { return hit.start_us < a.end_us; });
      if (!meter_.Work(1)) return false;
      for (; b != ready_end && b->start_us <= latest; ++b) {
        stage.steps.push_back({a.start_us, std::max(a.end_us, b->end_us),
                               static_cast<uint32_t>(stage.left),
                               static_cast<uint32_t>(b - operand.out.hits.begin())});
        if (!meter_.Work(1) || !meter_.Hold(sizeof(Step))) return false;
      }
      ++stage.left;
    }
  }

  const PhaseIndex& index_;
  WorkMeter& meter_;
  const uint32_t motion_;
};

}  // namespace

bool PullNode(const PhaseIndex& index, WorkMeter* meter, QueryPlan::Node* node, uint32_t motion) {
  return MotionEvaluator(index, meter, motion).Pull(node);
}

void ResetNode(QueryPlan::Node* node, WorkMeter* meter) {
  uint64_t bytes =
      node->out.hits.size() * sizeof(PlanHit) + node->out.phases.size() * sizeof(PhaseRef);
  node->out.hits.clear();
  node->out.phases.clear();
  node->ready = 0;
  node->exhausted = false;
  // The stages are emptied, not destroyed: their buffers keep their capacity
  // for the next motion, so a motion's evaluation allocates only to grow.
  for (ChainStage& stage : node->stages) {
    bytes += stage.steps.size() * sizeof(Step);
    stage.Clear();
  }
  meter->Release(bytes);
  node->materialized = 0;
  node->consumed.assign(node->consumed.size(), 0);
  for (const std::unique_ptr<QueryPlan::Node>& child : node->children) {
    ResetNode(child.get(), meter);
  }
}

}  // namespace mocapdb::query_internal
