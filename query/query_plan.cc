#include "query/query_plan.h"

#include <algorithm>
#include <string>

#include "mocapdb/phase_query.h"
#include "query/query_errors.h"
#include "query/query_plan_internal.h"

namespace mocapdb {
namespace {

using Kind = QueryNode::Kind;
using Node = QueryPlan::Node;

// How many channels an unknown channel's hint lists at most.
constexpr size_t kMaxHints = 8;

class Binder {
 public:
  Binder(const PhaseIndex& index, std::string_view text, bool strict_keys)
      : index_(index), text_(text), strict_keys_(strict_keys) {}

  Result<std::unique_ptr<Node>> Bind(const QueryNode& query, int depth = 1) {
    if (depth > QueryPlan::kMaxPlanDepth) {
      return Status::InvalidArgument("query nested more than " +
                                     std::to_string(QueryPlan::kMaxPlanDepth) + " levels deep");
    }
    auto node = std::make_unique<Node>();
    node->kind = query.kind;
    node->min_us = query.min_us;
    node->max_us = query.max_us;
    node->gaps_us = query.gaps_us;
    size_t min_children = 1;
    size_t max_children = 1;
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
      case Kind::kAnd:
      case Kind::kOr:
      case Kind::kThen:
        min_children = 2;
        max_children = SIZE_MAX;
        break;
      case Kind::kDuration:
        break;
    }
    const bool malformed =
        query.children.size() < min_children || query.children.size() > max_children ||
        std::any_of(query.children.begin(), query.children.end(),
                    [](const QueryNodePtr& child) { return !child; }) ||
        (query.kind == Kind::kThen && query.gaps_us.size() + 1 != query.children.size());
    if (malformed) return Status::InvalidArgument("malformed query: an operator lacks an operand");
    node->children.reserve(query.children.size());
    for (const QueryNodePtr& child : query.children) {
      MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Node> bound, Bind(*child, depth + 1));
      node->children.push_back(std::move(bound));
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

  // The motions every key list names (their intersection), sorted.
  Status BindKeys(const QueryNode& query, Node* node) {
    for (size_t l = 0; l < query.key_lists.size(); ++l) {
      const QueryNode::KeyList& list = query.key_lists[l];
      std::vector<uint32_t> motions;
      for (size_t i = 0; i < list.keys.size(); ++i) {
        const std::optional<uint32_t> motion = index_.FindMotion(list.keys[i]);
        if (motion) {
          motions.push_back(*motion);
        } else if (strict_keys_) {
          const auto nearest = NearestName(list.keys[i], index_.motion_count(), [&](size_t k) {
            return index_.MotionKey(static_cast<uint32_t>(k));
          });
          const uint32_t position = i < list.columns.size() ? list.columns[i] : 0;
          return QueryError(
              text_, position,
              "no phases for motion key " + ShownName(list.keys[i]) + DidYouMean(nearest));
        }
      }
      std::sort(motions.begin(), motions.end());
      motions.erase(std::unique(motions.begin(), motions.end()), motions.end());
      if (l == 0) {
        node->motions = std::move(motions);
      } else {
        std::vector<uint32_t> both;
        std::set_intersection(node->motions.begin(), node->motions.end(), motions.begin(),
                              motions.end(), std::back_inserter(both));
        node->motions = std::move(both);
      }
    }
    return Status::Ok();
  }

  std::string NoPhasesNote() const {
    return index_.empty() ? " (the database has no phases: annotate it first)" : "";
  }

  const PhaseIndex& index_;
  std::string_view text_;
  bool strict_keys_;
};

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
    case Kind::kOr: {
      uint32_t best = kNone;
      for (const std::unique_ptr<Node>& child : node->children) {
        best = std::min(best, NextCandidate(index, child.get(), motion));
      }
      return best;
    }
    case Kind::kDuration:
      return NextCandidate(index, node->children[0].get(), motion);
    case Kind::kKeys:
      while (true) {
        auto& pos = node->motion_position;
        while (pos < node->motions.size() && node->motions[pos] < motion) ++pos;
        if (pos == node->motions.size()) return kNone;
        const uint32_t child = NextCandidate(index, node->children[0].get(), node->motions[pos]);
        if (child == node->motions[pos] || child == kNone) return child;
        motion = child;
      }
    case Kind::kAnd:
    case Kind::kThen:
      // Leapfrog: every operand must have the motion.
      for (size_t agreeing = 0; agreeing < node->children.size();) {
        for (const std::unique_ptr<Node>& child : node->children) {
          const uint32_t next = NextCandidate(index, child.get(), motion);
          if (next == kNone) return kNone;
          if (next != motion) {
            motion = next;
            agreeing = 0;
            break;
          }
          ++agreeing;
        }
      }
      return motion;
  }
  return kNone;
}

}  // namespace

namespace query_internal {

WorkMeter::WorkMeter(const QueryBudget& budget, QueryStats* stats)
    : budget_(budget), timed_(budget.max_time.count() > 0), stats_(*stats) {}

void WorkMeter::StartCall(std::chrono::nanoseconds time_left) {
  deadline_ = std::chrono::steady_clock::now() + time_left;
}

bool WorkMeter::Work(uint64_t units) {
  stats_.work += units;
  if (units < until_clock_) {
    until_clock_ -= units;
    return error_.ok();
  }
  until_clock_ = kClockInterval;
  if (timed_ && error_.ok() && std::chrono::steady_clock::now() > deadline_) {
    error_ = Status::ResourceExhausted(
        "query exceeds its time budget of " +
        std::to_string(
            std::chrono::duration_cast<std::chrono::milliseconds>(budget_.max_time).count()) +
        " ms (QueryBudget::max_time, --timeout)");
  }
  return error_.ok();
}

bool WorkMeter::Hold(uint64_t bytes) {
  held_ += bytes;
  stats_.peak_memory_bytes = std::max(stats_.peak_memory_bytes, held_);
  if (held_ > budget_.max_memory_bytes && error_.ok()) {
    error_ = Status::ResourceExhausted("query exceeds its memory budget of " +
                                       std::to_string(budget_.max_memory_bytes >> 20) +
                                       " MiB (QueryBudget::max_memory_bytes, --max-memory)");
  }
  return error_.ok();
}

}  // namespace query_internal

Result<std::unique_ptr<QueryPlan>> QueryPlan::Bind(const PhaseIndex& index, const QueryNode& root,
                                                   std::string_view text, bool strict_keys,
                                                   const QueryBudget& budget) {
  Binder binder(index, text, strict_keys);
  std::unique_ptr<QueryPlan> plan(new QueryPlan());
  plan->index_ = index;
  plan->budget_ = budget;
  plan->meter_ = std::make_unique<query_internal::WorkMeter>(plan->budget_, &plan->stats_);
  MOCAPDB_ASSIGN_OR_RETURN(plan->root_, binder.Bind(root));
  return plan;
}

QueryPlan::~QueryPlan() = default;

std::span<const PlanHit> QueryPlan::hits() const { return {root_->out.hits.data(), root_->ready}; }
const std::vector<PhaseRef>& QueryPlan::phases() const { return root_->out.phases; }

uint32_t QueryPlan::NextCandidate(uint32_t motion) {
  if (motion >= index_.motion_count()) return kNoMotion;
  return mocapdb::NextCandidate(index_, root_.get(), motion);
}

void QueryPlan::StartMotion(uint32_t motion) {
  query_internal::ResetNode(root_.get(), meter_.get());
  motion_ = motion;
  ++stats_.motions_evaluated;
}

bool QueryPlan::motion_done() const { return motion_ == kNoMotion || root_->exhausted; }

Status QueryPlan::PullHits() {
  using std::chrono::nanoseconds;
  if (!meter_->error().ok()) return meter_->error();
  // The clock is read only under a time budget: a pull is often one group of
  // one hit, and two clock reads would be most of its cost.
  const bool timed = budget_.max_time.count() > 0;
  std::chrono::steady_clock::time_point started;
  if (timed) {
    started = std::chrono::steady_clock::now();
    meter_->StartCall(std::max(nanoseconds(0), budget_.max_time - time_spent_));
  }
  const size_t before = root_->ready;
  bool pulled = true;
  while (pulled && root_->ready == before && !root_->exhausted) {
    pulled = query_internal::PullNode(index_, meter_.get(), root_.get(), motion_);
  }
  if (timed) time_spent_ += std::chrono::steady_clock::now() - started;
  if (pulled) return Status::Ok();
  return meter_->error().WithContext("motion '" + std::string(index_.MotionKey(motion_)) + "'");
}

}  // namespace mocapdb
