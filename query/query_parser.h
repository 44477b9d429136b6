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
// Queries longer than kMaxQueryBytes or nested deeper than kMaxQueryDepth
// are refused, so a hostile query cannot exhaust the stack.
inline constexpr size_t kMaxQueryBytes = 64 * 1024;
inline constexpr int kMaxQueryDepth = 100;
Result<QueryNodePtr> ParseQueryText(std::string_view text);

// The canonical text of a tree; ParseQueryText(FormatQuery(t)) gives t back.
std::string FormatQuery(const QueryNode& node);

}  // namespace mocapdb
