#include "mocapdb/phase_query.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mocapdb/sample.h"
#include "query/query_node.h"
#include "query/query_parser.h"
#include "query/query_plan.h"

namespace mocapdb {
namespace {

int64_t MsToUs(double ms) {
  if (!(ms < 9.2e15)) return QueryNode::kUnbounded;
  return static_cast<int64_t>(std::llround(ms * 1000.0));
}

// `left OP right`, appended to left's chain when left is already an OP chain,
// so a builder loop makes one flat node, as the parser does.
QueryNodePtr Chain(QueryNode::Kind kind, const QueryNodePtr& left, QueryNodePtr right,
                   int64_t gap_us = 0) {
  auto node = std::make_shared<QueryNode>();
  node->kind = kind;
  if (left && left->kind == kind) {
    node->children = left->children;
    node->gaps_us = left->gaps_us;
  } else {
    node->children = {left};
  }
  node->children.push_back(std::move(right));
  if (kind == QueryNode::Kind::kThen) node->gaps_us.push_back(gap_us);
  return node;
}

static_assert(PhaseQuery::kDefaultThenGapMs * 1000 == QueryNode::kDefaultThenGapUs);

// spec/phase-index.md, "From milliseconds to frames".
void SetFrames(const std::optional<MotionTiming>& timing, QueryHit* hit) {
  hit->start_frame.reset();
  hit->end_frame.reset();
  hit->raw_data_damaged = timing && timing->damaged;
  if (!timing || !(timing->frame_time > 0) || timing->frame_count == 0) return;
  const double frames_per_ms = 1.0 / (1000.0 * NominalFrameTime(timing->frame_time));
  const double start = std::round(hit->start_ms * frames_per_ms);
  if (!(start < timing->frame_count)) return;
  const double end = std::round(hit->end_ms * frames_per_ms);
  const auto start_frame = static_cast<uint32_t>(start < 0 ? 0 : start);
  uint32_t end_frame = timing->frame_count;
  if (end < timing->frame_count) end_frame = static_cast<uint32_t>(end < 0 ? 0 : end);
  hit->start_frame = start_frame;
  hit->end_frame = std::max(end_frame, start_frame + 1);
}

void FillHit(const QueryPlan& plan, uint32_t motion, const std::optional<MotionTiming>& timing,
             const PlanHit& source, QueryHit* hit) {
  const PhaseIndex& index = plan.index();
  hit->key = index.MotionKey(motion);
  hit->start_ms = static_cast<double>(source.start_us) / 1000.0;
  hit->end_ms = static_cast<double>(source.end_us) / 1000.0;
  SetFrames(timing, hit);
  hit->phases.resize(source.phase_count);
  for (uint32_t i = 0; i < source.phase_count; ++i) {
    const PhaseRef& ref = plan.phases()[source.phase_begin + i];
    const PhaseInterval interval = index.Interval(ref.interval);
    MatchedPhase& phase = hit->phases[i];
    phase.channel = index.ChannelName(index.LabelChannel(ref.label));
    phase.value = index.LabelValue(ref.label);
    phase.start_ms = static_cast<double>(interval.start_us) / 1000.0;
    phase.end_ms = static_cast<double>(interval.end_us) / 1000.0;
  }
}

}  // namespace

// The lazy walk over the motions that both interfaces share: a motion's hits
// are pulled from the plan as they are read, the next motion's when the
// current one has no more.
struct QueryCursor::State {
  std::unique_ptr<QueryPlan> plan;
  uint32_t next_motion = 0;
  uint32_t motion = 0;
  size_t position = 0;
  std::optional<MotionTiming> timing;
  Status status;

  bool Next(QueryHit* hit) {
    while (position >= plan->hits().size()) {
      if (!plan->motion_done()) {
        status = plan->PullHits();
        if (!status.ok()) {
          next_motion = QueryPlan::kNoMotion;
          return false;
        }
        continue;
      }
      if (next_motion == QueryPlan::kNoMotion) return false;
      motion = plan->NextCandidate(next_motion);
      if (motion == QueryPlan::kNoMotion) {
        next_motion = QueryPlan::kNoMotion;
        return false;
      }
      position = 0;
      next_motion = motion + 1;
      plan->StartMotion(motion);
      timing.reset();
    }
    if (position == 0) timing = plan->index().Timing(motion);
    FillHit(*plan, motion, timing, plan->hits()[position++], hit);
    return true;
  }
};

Result<PhaseQuery> PhaseQuery::Parse(std::string_view text, const PhaseIndex& index) {
  MOCAPDB_ASSIGN_OR_RETURN(QueryNodePtr root, ParseQueryText(text));
  MOCAPDB_RETURN_IF_ERROR(QueryPlan::Bind(index, *root, text, /*strict_keys=*/true).status());
  return PhaseQuery(std::move(root));
}

std::string PhaseQuery::ToString() const { return root_ ? FormatQuery(*root_) : ""; }

Result<QueryCursor> QueryCursor::Open(const PhaseIndex& index, const PhaseQuery& query,
                                      const QueryBudget& budget) {
  if (!query.root()) return Status::InvalidArgument("empty query");
  auto state = std::make_unique<State>();
  MOCAPDB_ASSIGN_OR_RETURN(state->plan, QueryPlan::Bind(index, *query.root(), {}, false, budget));
  return QueryCursor(std::move(state));
}

QueryCursor::QueryCursor(std::unique_ptr<State> state) : state_(std::move(state)) {}
QueryCursor::QueryCursor(QueryCursor&&) noexcept = default;
QueryCursor& QueryCursor::operator=(QueryCursor&&) noexcept = default;
QueryCursor::~QueryCursor() = default;

bool QueryCursor::Next(QueryHit* hit) { return state_ && state_->Next(hit); }

const Status& QueryCursor::status() const {
  static const Status kOk;
  return state_ ? state_->status : kOk;
}

const QueryStats& QueryCursor::stats() const {
  static const QueryStats kNone;
  return state_ ? state_->plan->stats() : kNone;
}

Result<std::vector<QueryHit>> Evaluate(const PhaseIndex& index, const PhaseQuery& query,
                                       size_t limit, const QueryBudget& budget) {
  MOCAPDB_ASSIGN_OR_RETURN(QueryCursor cursor, QueryCursor::Open(index, query, budget));
  std::vector<QueryHit> hits;
  // Each hit is filled in place: no copy of its phases.
  while (hits.size() < limit) {
    hits.emplace_back();
    if (!cursor.Next(&hits.back())) {
      hits.pop_back();
      break;
    }
  }
  MOCAPDB_RETURN_IF_ERROR(cursor.status());
  return hits;
}

PhaseQuery PhaseQuery::Phase(std::string_view channel, std::string_view value) {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kPhase;
  node->channel = std::string(channel);
  node->value = std::string(value);
  return PhaseQuery(std::move(node));
}

PhaseQuery PhaseQuery::Value(std::string_view value) {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kAnyChannel;
  node->value = std::string(value);
  return PhaseQuery(std::move(node));
}

PhaseQuery PhaseQuery::And(const PhaseQuery& other) const {
  return PhaseQuery(Chain(QueryNode::Kind::kAnd, root_, other.root_));
}

PhaseQuery PhaseQuery::Or(const PhaseQuery& other) const {
  return PhaseQuery(Chain(QueryNode::Kind::kOr, root_, other.root_));
}

PhaseQuery PhaseQuery::Then(const PhaseQuery& next, double max_gap_ms) const {
  return PhaseQuery(
      Chain(QueryNode::Kind::kThen, root_, next.root_, MsToUs(max_gap_ms < 0 ? 0 : max_gap_ms)));
}

// Bounds on bounds tighten one node, as in the parser (`Q{>=1s}{<=2s}`).
PhaseQuery PhaseQuery::WithDuration(double min_ms, double max_ms) const {
  auto node = std::make_shared<QueryNode>();
  if (root_ && root_->kind == QueryNode::Kind::kDuration) {
    *node = *root_;
  } else {
    node->kind = QueryNode::Kind::kDuration;
    node->children = {root_};
  }
  node->min_us = std::max(node->min_us, min_ms > 0 ? MsToUs(min_ms) : int64_t{0});
  node->max_us = std::min(node->max_us, max_ms > 0 ? MsToUs(max_ms) : int64_t{0});
  return PhaseQuery(std::move(node));
}

PhaseQuery PhaseQuery::InKeys(std::vector<std::string> keys) const {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kKeys;
  node->children = {root_};
  node->key_lists = {{std::move(keys), {}}};
  return PhaseQuery(std::move(node));
}

}  // namespace mocapdb
