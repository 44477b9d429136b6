#include "query/phase_query.h"

#include <cmath>
#include <utility>

#include "query/query_node.h"

namespace mocapdb {
namespace {

int64_t MsToUs(double ms) {
  if (!(ms < 9.2e15)) return QueryNode::kUnbounded;
  return static_cast<int64_t>(std::llround(ms * 1000.0));
}

QueryNodePtr Binary(QueryNode::Kind kind, QueryNodePtr left, QueryNodePtr right) {
  auto node = std::make_shared<QueryNode>();
  node->kind = kind;
  node->children = {std::move(left), std::move(right)};
  return node;
}

}  // namespace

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
  return PhaseQuery(Binary(QueryNode::Kind::kAnd, root_, other.root_));
}

PhaseQuery PhaseQuery::Or(const PhaseQuery& other) const {
  return PhaseQuery(Binary(QueryNode::Kind::kOr, root_, other.root_));
}

PhaseQuery PhaseQuery::Then(const PhaseQuery& next, double max_gap_ms) const {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kThen;
  node->children = {root_, next.root_};
  node->max_us = MsToUs(max_gap_ms < 0 ? 0 : max_gap_ms);
  return PhaseQuery(std::move(node));
}

PhaseQuery PhaseQuery::WithDuration(double min_ms, double max_ms) const {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kDuration;
  node->children = {root_};
  node->min_us = min_ms > 0 ? MsToUs(min_ms) : 0;
  node->max_us = MsToUs(max_ms);
  return PhaseQuery(std::move(node));
}

PhaseQuery PhaseQuery::InKeys(std::vector<std::string> keys) const {
  auto node = std::make_shared<QueryNode>();
  node->kind = QueryNode::Kind::kKeys;
  node->children = {root_};
  node->keys = std::move(keys);
  return PhaseQuery(std::move(node));
}

}  // namespace mocapdb
