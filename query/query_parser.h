// Internal: the text language of PhaseQuery (spec/phase-query.md) to and
// from the syntax tree. Parsing checks syntax only; names are checked against
// an index when the tree is bound (query_plan.h).
#pragma once

#include <string>
#include <string_view>

#include "mocapdb/status.h"
#include "query/query_node.h"

namespace mocapdb {

// Errors are InvalidArgument "query:1:COLUMN: ..." with a caret line.
// Queries longer than kMaxQueryBytes or with more than kMaxQueryDepth nested
// parentheses are refused (100 levels are accepted). Parentheses are the only
// recursion: chains of any length parse into n-ary nodes (query_node.h), so
// a hostile query cannot exhaust the stack.
inline constexpr size_t kMaxQueryBytes = 64 * 1024;
inline constexpr int kMaxQueryDepth = 100;
Result<QueryNodePtr> ParseQueryText(std::string_view text);

// The canonical text of a tree; ParseQueryText(FormatQuery(t)) gives t back.
std::string FormatQuery(const QueryNode& node);

}  // namespace mocapdb
