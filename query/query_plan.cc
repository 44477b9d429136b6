#include "query/query_plan.h"

#include <algorithm>
#include <string>

#include "mocapdb/phase_query.h"
#include "query/query_errors.h"

namespace mocapdb {

struct QueryPlan::Node {
  struct LabelCursor {
    uint32_t label = 0;
    uint32_t group = 0;  // moves forward only, as motions are visited in order
  };
  QueryNode::Kind kind = QueryNode::Kind::kPhase;
  std::vector<LabelCursor> labels;  // leaves; several for a value on any channel
  std::unique_ptr<Node> left;
  std::unique_ptr<Node> right;
  int64_t min_us = 0;
  int64_t max_us = QueryNode::kUnbounded;
  std::vector<uint32_t> motions;  // kKeys, sorted
  size_t motion_position = 0;
  std::vector<PlanHit> hits;  // this node's hits in the current motion
};

namespace {

using Kind = QueryNode::Kind;
using Node = QueryPlan::Node;

// How many channels an unknown channel's hint lists at most.
constexpr size_t kMaxHints = 8;

class Binder {
 public:
  Binder(const PhaseIndex& index, std::string_view text, bool strict_keys)
      : index_(index), text_(text), strict_keys_(strict_keys) {}

  Result<std::unique_ptr<Node>> Bind(const QueryNode& query) {
    auto node = std::make_unique<Node>();
    node->kind = query.kind;
    node->min_us = query.min_us;
    node->max_us = query.max_us;
    switch (query.kind) {
      case Kind::kPhase:
        MOCAPDB_RETURN_IF_ERROR(BindPhase(query, node.get()));
        return node;
      case Kind::kAnyChannel:
        MOCAPDB_RETURN_IF_ERROR(BindAnyChannel(query, node.get()));
        return node;
      case Kind::kKeys:
        MOCAPDB_RETURN_IF_ERROR(BindKeys(query, node.get()));
        break;
      default:
        break;
    }
    const size_t arity =
        query.kind == Kind::kAnd || query.kind == Kind::kOr || query.kind == Kind::kThen ? 2 : 1;
    if (query.children.size() != arity || !query.children[0] ||
        (arity == 2 && !query.children[1])) {
      return Status::InvalidArgument("malformed query: an operator lacks an operand");
    }
    MOCAPDB_ASSIGN_OR_RETURN(node->left, Bind(*query.children[0]));
    if (arity == 2) {
      MOCAPDB_ASSIGN_OR_RETURN(node->right, Bind(*query.children[1]));
    }
    return node;
  }

 private:
  Status BindPhase(const QueryNode& query, Node* node) {
    const std::optional<uint32_t> channel = index_.FindChannel(query.channel);
    if (!channel) {
      // An ANVIL track with several attributes is a channel per attribute,
      // "Track[attr]": the track's name alone is the likely mistake.
      std::vector<std::string> extending;
      for (uint32_t i = 0; i < index_.channel_count() && extending.size() < kMaxHints; ++i) {
        const std::string_view name = index_.ChannelName(i);
        if (name.size() > query.channel.size() && name.starts_with(query.channel)) {
          extending.emplace_back(name);
        }
      }
      const auto nearest = NearestName(query.channel, index_.channel_count(), [&](size_t i) {
        return index_.ChannelName(static_cast<uint32_t>(i));
      });
      return QueryError(text_, query.channel_column,
                        "unknown channel " + ShownName(query.channel) +
                            (extending.empty() ? DidYouMean(nearest) : DidYouMeanOneOf(extending)) +
                            NoPhasesNote());
    }
    const std::optional<uint32_t> label = index_.FindLabel(*channel, query.value);
    if (!label) {
      const PhaseIndex::LabelRange range = index_.ChannelLabels(*channel);
      const auto nearest = NearestName(query.value, range.count, [&](size_t i) {
        return index_.LabelValue(range.first + static_cast<uint32_t>(i));
      });
      return QueryError(text_, query.value_column,
                        "unknown value " + ShownName(query.value) + " on channel " +
                            ShownName(query.channel) + DidYouMean(nearest));
    }
    node->labels.push_back({*label, 0});
    return Status::Ok();
  }

  Status BindAnyChannel(const QueryNode& query, Node* node) {
    const std::optional<uint32_t> value = index_.FindValueName(query.value);
    if (!value) {
      if (index_.FindChannel(query.value)) {
        return QueryError(text_, query.value_column,
                          ShownName(query.value) + " is a channel, not a value; write " +
                              QueryName(query.value) + "=VALUE");
      }
      const auto nearest = NearestName(query.value, index_.value_name_count(), [&](size_t i) {
        return index_.ValueName(static_cast<uint32_t>(i));
      });
      return QueryError(text_, query.value_column,
                        "unknown value " + ShownName(query.value) + " (on any channel)" +
                            DidYouMean(nearest) + NoPhasesNote());
    }
    for (uint32_t i = 0; i < index_.ValueNameLabelCount(*value); ++i) {
      node->labels.push_back({index_.ValueNameLabel(*value, i), 0});
    }
    return Status::Ok();
  }

  Status BindKeys(const QueryNode& query, Node* node) {
    for (size_t i = 0; i < query.keys.size(); ++i) {
      const std::optional<uint32_t> motion = index_.FindMotion(query.keys[i]);
      if (motion) {
        node->motions.push_back(*motion);
      } else if (strict_keys_) {
        const auto nearest = NearestName(query.keys[i], index_.motion_count(), [&](size_t k) {
          return index_.MotionKey(static_cast<uint32_t>(k));
        });
        const uint32_t position = i < query.key_columns.size() ? query.key_columns[i] : 0;
        return QueryError(
            text_, position,
            "no phases for motion key " + ShownName(query.keys[i]) + DidYouMean(nearest));
      }
    }
    std::sort(node->motions.begin(), node->motions.end());
    node->motions.erase(std::unique(node->motions.begin(), node->motions.end()),
                        node->motions.end());
    return Status::Ok();
  }

  std::string NoPhasesNote() const {
    return index_.empty() ? " (the database has no phases: annotate it first)" : "";
  }

  const PhaseIndex& index_;
  std::string_view text_;
  bool strict_keys_;
};

int64_t SaturatingAdd(int64_t a, int64_t b) {
  int64_t sum;
  if (__builtin_add_overflow(a, b, &sum)) return b > 0 ? INT64_MAX : INT64_MIN;
  return sum;
}

}  // namespace

Result<std::unique_ptr<QueryPlan>> QueryPlan::Bind(const PhaseIndex& index, const QueryNode& root,
                                                   std::string_view text, bool strict_keys) {
  Binder binder(index, text, strict_keys);
  std::unique_ptr<QueryPlan> plan(new QueryPlan());
  plan->index_ = index;
  MOCAPDB_ASSIGN_OR_RETURN(plan->root_, binder.Bind(root));
  return plan;
}

QueryPlan::~QueryPlan() = default;

const std::vector<PlanHit>& QueryPlan::hits() const { return root_->hits; }

namespace {

uint32_t NextCandidate(const PhaseIndex& index, Node* node, uint32_t motion) {
  constexpr uint32_t kNone = QueryPlan::kNoMotion;
  switch (node->kind) {
    case Kind::kPhase:
    case Kind::kAnyChannel: {
      uint32_t best = kNone;
      for (Node::LabelCursor& cursor : node->labels) {
        cursor.group = index.LowerBoundGroup(cursor.label, motion, cursor.group);
        if (cursor.group < index.GroupCount(cursor.label)) {
          best = std::min(best, index.GroupMotion(cursor.label, cursor.group));
        }
      }
      return best;
    }
    case Kind::kOr:
      return std::min(NextCandidate(index, node->left.get(), motion),
                      NextCandidate(index, node->right.get(), motion));
    case Kind::kDuration:
      return NextCandidate(index, node->left.get(), motion);
    case Kind::kKeys:
      while (true) {
        auto& pos = node->motion_position;
        while (pos < node->motions.size() && node->motions[pos] < motion) ++pos;
        if (pos == node->motions.size()) return kNone;
        const uint32_t child = NextCandidate(index, node->left.get(), node->motions[pos]);
        if (child == node->motions[pos] || child == kNone) return child;
        motion = child;
      }
    case Kind::kAnd:
    case Kind::kThen:
      while (true) {
        const uint32_t left = NextCandidate(index, node->left.get(), motion);
        if (left == kNone) return kNone;
        const uint32_t right = NextCandidate(index, node->right.get(), left);
        if (right == left || right == kNone) return right;
        motion = right;
      }
  }
  return kNone;
}

// Evaluates nodes within one motion; hits go into each node's buffer and
// their phases into the shared arena.
class MotionEvaluator {
 public:
  MotionEvaluator(const PhaseIndex& index, std::vector<PhaseRef>* arena)
      : index_(index), arena_(*arena) {}

  void Evaluate(Node* node, uint32_t motion) {
    node->hits.clear();
    switch (node->kind) {
      case Kind::kPhase:
      case Kind::kAnyChannel:
        return Leaf(node, motion);
      case Kind::kAnd:
        Evaluate(node->left.get(), motion);
        if (node->left->hits.empty()) return;
        Evaluate(node->right.get(), motion);
        return Intersect(node);
      case Kind::kThen:
        Evaluate(node->left.get(), motion);
        if (node->left->hits.empty()) return;
        Evaluate(node->right.get(), motion);
        return Sequence(node);
      case Kind::kOr:
        Evaluate(node->left.get(), motion);
        Evaluate(node->right.get(), motion);
        return Union(node);
      case Kind::kDuration:
        Evaluate(node->left.get(), motion);
        for (const PlanHit& hit : node->left->hits) {
          const int64_t duration = hit.end_us - hit.start_us;
          if (duration >= node->min_us && duration <= node->max_us) node->hits.push_back(hit);
        }
        return;
      case Kind::kKeys:
        if (std::binary_search(node->motions.begin(), node->motions.end(), motion)) {
          Evaluate(node->left.get(), motion);
          node->hits.swap(node->left->hits);
        }
        return;
    }
  }

 private:
  bool Less(const PlanHit& a, const PlanHit& b) const {
    if (a.start_us != b.start_us) return a.start_us < b.start_us;
    if (a.end_us != b.end_us) return a.end_us < b.end_us;
    const uint32_t n = std::min(a.phase_count, b.phase_count);
    for (uint32_t i = 0; i < n; ++i) {
      const PhaseRef& x = arena_[a.phase_begin + i];
      const PhaseRef& y = arena_[b.phase_begin + i];
      if (x.label != y.label) return x.label < y.label;
      if (x.interval != y.interval) return x.interval < y.interval;
    }
    return a.phase_count < b.phase_count;
  }
  void Sort(std::vector<PlanHit>* hits) const {
    std::sort(hits->begin(), hits->end(),
              [this](const PlanHit& a, const PlanHit& b) { return Less(a, b); });
  }

  void Leaf(Node* node, uint32_t motion) {
    for (Node::LabelCursor& cursor : node->labels) {
      cursor.group = index_.LowerBoundGroup(cursor.label, motion, cursor.group);
      if (cursor.group == index_.GroupCount(cursor.label) ||
          index_.GroupMotion(cursor.label, cursor.group) != motion) {
        continue;
      }
      const PhaseIndex::IntervalRange range = index_.GroupIntervals(cursor.label, cursor.group);
      for (uint64_t i = range.first; i < range.first + range.count; ++i) {
        const PhaseInterval interval = index_.Interval(i);
        node->hits.push_back(
            {interval.start_us, interval.end_us, static_cast<uint32_t>(arena_.size()), 1});
        arena_.push_back({cursor.label, i});
      }
    }
    if (node->labels.size() > 1) Sort(&node->hits);
  }

  void Emit(Node* node, int64_t start_us, int64_t end_us, const PlanHit& a, const PlanHit& b) {
    const auto begin = static_cast<uint32_t>(arena_.size());
    for (uint32_t i = 0; i < a.phase_count; ++i) {
      const PhaseRef phase = arena_[a.phase_begin + i];
      arena_.push_back(phase);
    }
    for (uint32_t i = 0; i < b.phase_count; ++i) {
      const PhaseRef phase = arena_[b.phase_begin + i];
      arena_.push_back(phase);
    }
    node->hits.push_back({start_us, end_us, begin, a.phase_count + b.phase_count});
  }

  // Pairs whose intervals share a segment of positive length, or a point
  // when one of them is a point; both lists are sorted by start.
  void Intersect(Node* node) {
    const std::vector<PlanHit>& left = node->left->hits;
    const std::vector<PlanHit>& right = node->right->hits;
    size_t first = 0;  // right[0, first) all end before the current left start
    for (const PlanHit& a : left) {
      while (first < right.size() && right[first].end_us < a.start_us) ++first;
      for (size_t j = first; j < right.size() && right[j].start_us <= a.end_us; ++j) {
        const PlanHit& b = right[j];
        if (b.end_us < a.start_us) continue;
        const int64_t start = std::max(a.start_us, b.start_us);
        const int64_t end = std::min(a.end_us, b.end_us);
        const bool point = a.start_us == a.end_us || b.start_us == b.end_us;
        if (start < end || (start == end && point)) Emit(node, start, end, a, b);
      }
    }
    Sort(&node->hits);
  }

  // Pairs where the right one starts 0..max_us after the left one ends.
  void Sequence(Node* node) {
    const std::vector<PlanHit>& left = node->left->hits;
    const std::vector<PlanHit>& right = node->right->hits;
    for (const PlanHit& a : left) {
      const int64_t latest = SaturatingAdd(a.end_us, node->max_us);
      auto j = std::partition_point(right.begin(), right.end(),
                                    [&](const PlanHit& b) { return b.start_us < a.end_us; });
      for (; j != right.end() && j->start_us <= latest; ++j) {
        Emit(node, a.start_us, std::max(a.end_us, j->end_us), a, *j);
      }
    }
    Sort(&node->hits);
  }

  void Union(Node* node) {
    const std::vector<PlanHit>& left = node->left->hits;
    const std::vector<PlanHit>& right = node->right->hits;
    size_t i = 0, j = 0;
    while (i < left.size() || j < right.size()) {
      if (j == right.size() || (i < left.size() && Less(left[i], right[j]))) {
        node->hits.push_back(left[i++]);
      } else if (i == left.size() || Less(right[j], left[i])) {
        node->hits.push_back(right[j++]);
      } else {  // the same hit from both sides
        node->hits.push_back(left[i++]);
        ++j;
      }
    }
  }

  const PhaseIndex& index_;
  std::vector<PhaseRef>& arena_;
};

}  // namespace

uint32_t QueryPlan::NextCandidate(uint32_t motion) {
  if (motion >= index_.motion_count()) return kNoMotion;
  return mocapdb::NextCandidate(index_, root_.get(), motion);
}

void QueryPlan::EvaluateMotion(uint32_t motion) {
  arena_.clear();
  MotionEvaluator(index_, &arena_).Evaluate(root_.get(), motion);
}

}  // namespace mocapdb
