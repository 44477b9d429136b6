// The operators of PhaseQuery within one motion (spec/phase-query.md, "Cost").
//
// Every node leaves its hits canonically sorted in node->out. A chain
// `A & B & C` or `A then B then C` is folded left to right over "steps":
// step i holds, for each partial hit, its interval and where it came from (a
// partial hit of step i - 1 and a hit of operand i), never a copy of the
// phases, so a chain of n operands costs O(hits) per step instead of
// O(hits * i); the phases are written once, for the final hits. Each step is
// a sweep over lists sorted by (start, end): `&` keeps the intervals still
// open on either side and drops one the moment it can meet nothing more,
// `then` binary-searches the window [end, end + gap] of the right operand.
// Every pair examined is a hit or retires an interval, so an operator's work
// is linear in its input and output (plus the sorts).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "query/query_plan_internal.h"

namespace mocapdb::query_internal {
namespace {

using Kind = QueryNode::Kind;
using Node = QueryPlan::Node;

// A partial hit of a fold: the interval, the partial hit of the previous step
// (or, in step 0, the hit of operand 0) it extends, and the hit of this step's
// operand it was combined with.
struct Step {
  int64_t start_us;
  int64_t end_us;
  uint32_t previous;
  uint32_t operand;
};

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

class MotionEvaluator {
 public:
  MotionEvaluator(const PhaseIndex& index, WorkMeter* meter) : index_(index), meter_(*meter) {}

  bool Evaluate(Node* node, uint32_t motion) {
    switch (node->kind) {
      case Kind::kPhase:
      case Kind::kAnyChannel:
        return Leaf(node, motion);
      case Kind::kAnd:
      case Kind::kThen:
        return Fold(node, motion);
      case Kind::kOr:
        return Union(node, motion);
      case Kind::kDuration: {
        Node& child = *node->children[0];
        if (!Evaluate(&child, motion)) return false;
        std::vector<PlanHit>& hits = child.out.hits;
        if (!meter_.Work(hits.size())) return false;
        std::erase_if(hits, [&](const PlanHit& hit) {
          const int64_t duration = hit.end_us - hit.start_us;
          return duration < node->min_us || duration > node->max_us;
        });
        std::swap(node->out, child.out);
        return true;
      }
      case Kind::kKeys:
        if (std::binary_search(node->motions.begin(), node->motions.end(), motion)) {
          Node& child = *node->children[0];
          if (!Evaluate(&child, motion)) return false;
          std::swap(node->out, child.out);
        }
        return true;
    }
    return true;
  }

 private:
  bool Push(NodeHits* out, const PlanHit& hit) {
    out->hits.push_back(hit);
    return meter_.Work(1) && meter_.Hold(sizeof(PlanHit));
  }
  bool CopyPhases(const NodeHits& from, const PlanHit& hit, NodeHits* out) {
    out->phases.insert(out->phases.end(), from.phases.begin() + hit.phase_begin,
                       from.phases.begin() + hit.phase_begin + hit.phase_count);
    return meter_.Work(hit.phase_count) && meter_.Hold(hit.phase_count * sizeof(PhaseRef));
  }
  void Sort(NodeHits* out) {
    std::sort(out->hits.begin(), out->hits.end(),
              [out](const PlanHit& a, const PlanHit& b) { return Less(*out, a, b); });
  }
  void Clear(NodeHits* hits) {
    meter_.Release(hits->hits.size() * sizeof(PlanHit) + hits->phases.size() * sizeof(PhaseRef));
    hits->hits.clear();
    hits->phases.clear();
  }

  bool Leaf(Node* node, uint32_t motion) {
    NodeHits& out = node->out;
    for (Node::LabelCursor& cursor : node->labels) {
      cursor.group = index_.LowerBoundGroup(cursor.label, motion, cursor.group);
      if (cursor.group == index_.GroupCount(cursor.label) ||
          index_.GroupMotion(cursor.label, cursor.group) != motion) {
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
    if (node->labels.size() > 1) Sort(&out);
    return true;
  }

  // `&` and `then` chains. The operands are evaluated in order and the fold
  // stops at the first empty step: nothing after it can have hits.
  bool Fold(Node* node, uint32_t motion) {
    const size_t n = node->children.size();
    std::vector<std::vector<Step>> steps(n);
    bool ok = true;
    size_t evaluated = 0;
    for (size_t i = 0; ok && i < n; ++i) {
      Node& operand = *node->children[i];
      ok = Evaluate(&operand, motion);
      ++evaluated;
      if (!ok) break;
      const std::vector<PlanHit>& right = operand.out.hits;
      if (i == 0) {
        for (uint32_t h = 0; ok && h < right.size(); ++h) {
          steps[0].push_back({right[h].start_us, right[h].end_us, h, h});
          ok = meter_.Hold(sizeof(Step));
        }
      } else if (node->kind == Kind::kAnd) {
        ok = Intersect(steps[i - 1], right, &steps[i]);
      } else {
        ok = Sequence(steps[i - 1], right, node->gaps_us[i - 1], &steps[i]);
      }
      if (!ok || steps[i].empty()) break;
      std::sort(steps[i].begin(), steps[i].end(), [](const Step& a, const Step& b) {
        return a.start_us != b.start_us ? a.start_us < b.start_us : a.end_us < b.end_us;
      });
    }
    if (ok && evaluated == n && !steps[n - 1].empty()) ok = Materialize(node, steps);
    for (size_t i = 0; i < evaluated; ++i) Clear(&node->children[i]->out);
    for (const std::vector<Step>& step : steps) meter_.Release(step.size() * sizeof(Step));
    return ok;
  }

  // Pairs of `left` and `right` (both sorted by start, then end) that share
  // a segment of positive length, or a point when one of them is a point.
  // Intervals are taken in start order from either side; each is paired with
  // the intervals of the other side still open. An open interval that ended
  // before the current start, or at it when neither is a point, can meet
  // nothing later (points at a start sort before the intervals that start
  // there) and is retired when met.
  bool Intersect(const std::vector<Step>& left, const std::vector<PlanHit>& right,
                 std::vector<Step>* out) {
    std::vector<uint32_t> open_left;
    std::vector<uint32_t> open_right;
    size_t i = 0;
    size_t j = 0;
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
    while (i < left.size() || j < right.size()) {
      if (j == right.size() ? open_right.empty() : i == left.size() && open_left.empty()) break;
      const bool take_left =
          j == right.size() || (i < left.size() && StartsBefore(left[i], right[j]));
      if (take_left) {
        const Step& x = left[i];
        const auto emit = [&](uint32_t r, int64_t start, int64_t end) {
          out->push_back({start, end, static_cast<uint32_t>(i), r});
          return meter_.Hold(sizeof(Step));
        };
        if (!pair(x.start_us, x.end_us, x.start_us == x.end_us, open_right, right, emit)) {
          return false;
        }
        open_left.push_back(static_cast<uint32_t>(i++));
      } else {
        const PlanHit& x = right[j];
        const auto emit = [&](uint32_t l, int64_t start, int64_t end) {
          out->push_back({start, end, l, static_cast<uint32_t>(j)});
          return meter_.Hold(sizeof(Step));
        };
        if (!pair(x.start_us, x.end_us, x.start_us == x.end_us, open_left, left, emit)) {
          return false;
        }
        open_right.push_back(static_cast<uint32_t>(j++));
      }
    }
    return true;
  }

  // Pairs where the right hit starts 0..gap after the left one ends: for
  // each left hit a binary search, then only hits.
  bool Sequence(const std::vector<Step>& left, const std::vector<PlanHit>& right, int64_t gap,
                std::vector<Step>* out) {
    for (uint32_t a = 0; a < left.size(); ++a) {
      const int64_t end = left[a].end_us;
      const int64_t latest = SaturatingAdd(end, gap);
      auto b = std::partition_point(right.begin(), right.end(),
                                    [&](const PlanHit& hit) { return hit.start_us < end; });
      if (!meter_.Work(1)) return false;
      for (; b != right.end() && b->start_us <= latest; ++b) {
        out->push_back({left[a].start_us, std::max(end, b->end_us), a,
                        static_cast<uint32_t>(b - right.begin())});
        if (!meter_.Work(1) || !meter_.Hold(sizeof(Step))) return false;
      }
    }
    return true;
  }

  // The final hits of a fold with their phases: operand 0's, then 1's, ...
  bool Materialize(Node* node, const std::vector<std::vector<Step>>& steps) {
    const size_t n = steps.size();
    NodeHits& out = node->out;
    std::vector<uint32_t> chosen(n);
    for (const Step& last : steps[n - 1]) {
      uint32_t at = static_cast<uint32_t>(&last - steps[n - 1].data());
      for (size_t i = n; i-- > 0;) {
        chosen[i] = steps[i][at].operand;
        at = steps[i][at].previous;
      }
      PlanHit hit{last.start_us, last.end_us, static_cast<uint32_t>(out.phases.size()), 0};
      for (size_t i = 0; i < n; ++i) {
        const NodeHits& from = node->children[i]->out;
        const PlanHit& part = from.hits[chosen[i]];
        if (!CopyPhases(from, part, &out)) return false;
        hit.phase_count += part.phase_count;
      }
      if (!Push(&out, hit)) return false;
    }
    Sort(&out);
    return true;
  }

  // Every hit of every operand, each once.
  bool Union(Node* node, uint32_t motion) {
    NodeHits& out = node->out;
    bool ok = true;
    for (const std::unique_ptr<Node>& child : node->children) {
      ok = Evaluate(child.get(), motion);
      const NodeHits& from = child->out;
      for (size_t h = 0; ok && h < from.hits.size(); ++h) {
        const PlanHit& hit = from.hits[h];
        const auto begin = static_cast<uint32_t>(out.phases.size());
        ok = CopyPhases(from, hit, &out) &&
             Push(&out, {hit.start_us, hit.end_us, begin, hit.phase_count});
      }
      Clear(&child->out);
      if (!ok) return false;
    }
    Sort(&out);
    const auto same = [&](const PlanHit& a, const PlanHit& b) {
      return !Less(out, a, b) && !Less(out, b, a);
    };
    const size_t before = out.hits.size();
    out.hits.erase(std::unique(out.hits.begin(), out.hits.end(), same), out.hits.end());
    meter_.Release((before - out.hits.size()) * sizeof(PlanHit));
    return true;
  }

  const PhaseIndex& index_;
  WorkMeter& meter_;
};

}  // namespace

bool EvaluateNode(const PhaseIndex& index, WorkMeter* meter, QueryPlan::Node* node,
                  uint32_t motion) {
  return MotionEvaluator(index, meter).Evaluate(node, motion);
}

void ClearHits(QueryPlan::Node* node, WorkMeter* meter) {
  meter->Release(node->out.hits.size() * sizeof(PlanHit) +
                 node->out.phases.size() * sizeof(PhaseRef));
  node->out.hits.clear();
  node->out.phases.clear();
  for (const std::unique_ptr<QueryPlan::Node>& child : node->children) {
    ClearHits(child.get(), meter);
  }
}

}  // namespace mocapdb::query_internal
