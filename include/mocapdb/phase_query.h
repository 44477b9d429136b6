// PhaseQuery: multi-channel queries over the compiled phase index.
//
// Open the index of a Database with PhaseIndex::Open(db) (phase_index.h; it
// reads the section "phase-index" straight from the map), then build a query,
// either from text with PhaseQuery::Parse(text, index) (the language of
// spec/phase-query.md: `Dribble=ForwardD & Hand=Rhand`, `|`, parentheses,
// quoting, `Track[attr]=value`, `A then[<=500ms] B`, `{>=200ms}` duration
// bounds, `key=006_02` or `key in (...)`) or with the C++ builder
// (PhaseQuery::Phase("Dribble", "ForwardD").And(PhaseQuery::Phase("Hand",
// "Rhand"))). Run it eagerly with Evaluate(), which returns every hit in a
// vector, or lazily with a QueryCursor, whose Next() does only the work for
// the next hit (one motion at a time; time to the first hit does not grow with
// the number of hits). Both yield the same sequence, ordered by motion key
// (bytewise), then start time, then end time, then the matched phases. A hit
// is a time segment of one motion where the query holds: for `A & B` the
// intersection of an A phase and a B phase. Its frames are half-open
// [start_frame, end_frame) derived from the motion's raw data at query time
// (absent when the Database has no raw data for the key, or when it is
// damaged: raw_data_damaged says which). Hits borrow their
// strings from the index: they are valid while the PhaseIndex's bytes are
// (for an index opened from a Database, while the Database is open).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/phase_index.h"
#include "mocapdb/status.h"

namespace mocapdb {

// One phase that contributed to a hit, with its own interval.
struct MatchedPhase {
  std::string_view channel;
  std::string_view value;
  double start_ms = 0.0;
  double end_ms = 0.0;
};

struct QueryHit {
  std::string_view key;  // the motion key, borrowed from the index
  double start_ms = 0.0;
  double end_ms = 0.0;
  std::optional<uint32_t> start_frame;  // [start_frame, end_frame), absent without raw data
  std::optional<uint32_t> end_frame;
  bool raw_data_damaged = false;     // frames absent because the raw data is damaged (MotionTiming)
  std::vector<MatchedPhase> phases;  // in the order of the query's conditions
};

// Limits on the work of one query (spec/phase-query.md, "Cost"). Evaluation
// that would pass one stops with Status::ResourceExhausted naming the limit
// and the motion; the hits already returned stay valid.
struct QueryBudget {
  // The most bytes evaluation may hold at once for the hits of one motion,
  // intermediate and final, with their phases.
  size_t max_memory_bytes = size_t{512} << 20;
  // The most time evaluation may take: for Evaluate the whole call, for a
  // cursor the sum over its Next calls. Zero means no limit.
  std::chrono::nanoseconds max_time{0};
};

// What evaluation did, for tests and tuning. `work` counts the hits every
// operator produced, the pairs of hits it examined and the phases it copied:
// it is what the costs of spec/phase-query.md bound.
struct QueryStats {
  uint64_t work = 0;
  uint64_t peak_memory_bytes = 0;
  uint64_t motions_evaluated = 0;
};

struct QueryNode;  // internal: the syntax tree (query_node.h)

// An immutable query; cheap to copy (shares its tree).
class PhaseQuery {
 public:
  // The bound of `then` when the text or the builder gives none.
  static constexpr double kDefaultThenGapMs = 1000.0;

  // Parses `text` and checks every channel, value and key against `index`.
  // Errors are InvalidArgument with the column, a caret line and, for an
  // unknown name, the nearest known one:
  //   query:1:9: unknown value 'ForwardX' on channel 'Dribble'; did you mean 'ForwardD'?
  //     Dribble=ForwardX
  //             ^
  static Result<PhaseQuery> Parse(std::string_view text, const PhaseIndex& index);

  // --- Builder (names are checked when the query is run) ---------------------
  // `channel` may be an ANVIL qualified channel "Track[attribute]".
  static PhaseQuery Phase(std::string_view channel, std::string_view value);
  // `value` on any channel.
  static PhaseQuery Value(std::string_view value);
  // The segments where both hold at once in the same motion.
  PhaseQuery And(const PhaseQuery& other) const;
  PhaseQuery Or(const PhaseQuery& other) const;
  // A hit of this, then a hit of `next` starting 0..max_gap_ms after it ends;
  // the hit spans from this one's start to next's end.
  PhaseQuery Then(const PhaseQuery& next, double max_gap_ms = kDefaultThenGapMs) const;
  // Keeps the hits whose duration (end - start) is within [min_ms, max_ms].
  PhaseQuery WithDuration(double min_ms,
                          double max_ms = std::numeric_limits<double>::infinity()) const;
  // Keeps the hits of these motions only.
  PhaseQuery InKeys(std::vector<std::string> keys) const;

  // The query in the text language (parses back to the same query).
  std::string ToString() const;

  const std::shared_ptr<const QueryNode>& root() const { return root_; }

 private:
  explicit PhaseQuery(std::shared_ptr<const QueryNode> root) : root_(std::move(root)) {}
  std::shared_ptr<const QueryNode> root_;
};

// A channel name, value or key as a query must write it: bare when every byte
// may stand in an unquoted name (spec/phase-query.md), else in double quotes
// with '"' and '\' escaped ("Global error[type]" -> "\"Global error[type]\"").
std::string QueryName(std::string_view name);
// How messages show a name: the bare form in single quotes ('Dribble'), or the
// quoted form as it is ("\"Global error[type]\""), so what is shown can be typed.
std::string ShownName(std::string_view name);

// Every hit of `query`, up to `limit`, in the documented order. The work is
// bounded by `budget`; with a limit, motions after the one that completes it
// are not evaluated.
Result<std::vector<QueryHit>> Evaluate(const PhaseIndex& index, const PhaseQuery& query,
                                       size_t limit = std::numeric_limits<size_t>::max(),
                                       const QueryBudget& budget = {});

// Lazy evaluation. Not thread-safe; movable. Valid while the index's bytes are
// (the PhaseIndex object itself may go away: the cursor keeps a copy).
class QueryCursor {
 public:
  static Result<QueryCursor> Open(const PhaseIndex& index, const PhaseQuery& query,
                                  const QueryBudget& budget = {});
  QueryCursor(QueryCursor&&) noexcept;
  QueryCursor& operator=(QueryCursor&&) noexcept;
  ~QueryCursor();

  // Writes the next hit into *hit (reusing its phases vector) and returns
  // true, or returns false when there are no more hits or evaluation failed:
  // check status() after the last Next.
  bool Next(QueryHit* hit);
  // Ok, or why Next stopped early (ResourceExhausted: the budget ran out).
  const Status& status() const;
  const QueryStats& stats() const;

 private:
  struct State;
  explicit QueryCursor(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace mocapdb
