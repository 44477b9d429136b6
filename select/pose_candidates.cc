#include <algorithm>
#include <functional>
#include <limits>

#include "select/pose_candidates_internal.h"

namespace mocapdb::internal {
namespace {

struct Interval {
  uint64_t begin = 0;
  uint64_t end = 0;
};

// Rows of `frames` of `m` relative to its first row, clipped to its complete
// run and end margin; begin >= end when none is left.
Interval LocalRowsOf(const IndexedMotion& m, FrameRange frames, uint32_t end_margin) {
  const uint64_t run_end = m.rows > end_margin ? m.rows - end_margin : 0;
  const uint64_t begin = frames.begin > m.first_frame ? frames.begin - m.first_frame : 0;
  const uint64_t end = frames.end > m.first_frame ? frames.end - m.first_frame : 0;
  return {std::min(begin, run_end), std::min(end, run_end)};
}

// One non-empty segment inside its motion: local rows and its position in the
// query's order (the lower, the higher its priority).
struct LocalSegment {
  uint32_t begin = 0;
  uint32_t end = 0;
  uint32_t priority = 0;
};

// Appends the pieces of one motion to `pieces`, joining a piece to the one
// before it when both are one segment's.
class PieceWriter {
 public:
  PieceWriter(const std::vector<SegmentInput>& segments, std::vector<RowPiece>* pieces)
      : segments_(segments), pieces_(pieces) {}
  void StartMotion(uint64_t first_row) { first_row_ = first_row; }
  void Add(uint32_t begin, uint32_t end, uint32_t priority) {
    const uint64_t b = first_row_ + begin, e = first_row_ + end;
    const int64_t id = segments_[priority].id;
    if (!pieces_->empty() && pieces_->back().end == b && pieces_->back().segment == id) {
      pieces_->back().end = e;
    } else {
      pieces_->push_back({b, e, id});
    }
  }

 private:
  const std::vector<SegmentInput>& segments_;
  std::vector<RowPiece>* pieces_;
  uint64_t first_row_ = 0;
};

bool ByBeginThenPriority(const LocalSegment& a, const LocalSegment& b) {
  return a.begin < b.begin || (a.begin == b.begin && a.priority < b.priority);
}

// The rows each of one motion's segments owns. When the segments, in priority
// order, also ascend by first row, a segment owns its rows past the furthest
// end before it: O(1) each. Otherwise they are sorted by first row and swept
// with a min-heap of the open segments' (priority, end), ended ones popped
// when they reach the top. `local` is reordered; `open` is scratch space.
void SweepMotion(std::vector<LocalSegment>& local, std::vector<uint64_t>& open, PieceWriter& out) {
  if (std::is_sorted(local.begin(), local.end(), ByBeginThenPriority)) {
    uint32_t covered = 0;
    for (const LocalSegment& s : local) {
      const uint32_t begin = std::max(s.begin, covered);
      if (begin < s.end) out.Add(begin, s.end, s.priority);
      covered = std::max(covered, s.end);
    }
    return;
  }
  std::sort(local.begin(), local.end(), ByBeginThenPriority);
  const auto later = std::greater<uint64_t>();  // a min-heap
  auto end_of = [](uint64_t entry) { return static_cast<uint32_t>(entry); };
  open.clear();
  uint32_t row = 0;
  for (size_t next = 0;;) {
    while (!open.empty() && end_of(open.front()) <= row) {
      std::pop_heap(open.begin(), open.end(), later);
      open.pop_back();
    }
    if (open.empty()) {
      if (next == local.size()) return;
      row = local[next].begin;
    }
    for (; next < local.size() && local[next].begin <= row; ++next) {
      open.push_back(uint64_t{local[next].priority} << 32 | local[next].end);
      std::push_heap(open.begin(), open.end(), later);
    }
    const uint32_t owner_end = end_of(open.front());
    const uint32_t stop = next < local.size() ? std::min(owner_end, local[next].begin) : owner_end;
    out.Add(row, stop, static_cast<uint32_t>(open.front() >> 32));
    row = stop;
  }
}

// The rows of `segments` as ascending disjoint pieces, each row given to the
// first segment holding it. Segments that come grouped by ascending motion
// (a PhaseQuery's hits) are taken as they are; others are bucketed by motion
// first (a counting sort, O(S + M)).
std::vector<RowPiece> OwnedPieces(const std::vector<IndexedMotion>& motions,
                                  const std::vector<SegmentInput>& segments, uint32_t end_margin) {
  std::vector<uint32_t> order(segments.size());
  const bool grouped = std::is_sorted(
      segments.begin(), segments.end(),
      [](const SegmentInput& a, const SegmentInput& b) { return a.motion < b.motion; });
  if (grouped) {
    for (uint32_t s = 0; s < order.size(); ++s) order[s] = s;
  } else {
    std::vector<uint32_t> next(motions.size() + 1, 0);
    for (const SegmentInput& s : segments) ++next[s.motion + 1];
    for (size_t m = 1; m <= motions.size(); ++m) next[m] += next[m - 1];
    for (uint32_t s = 0; s < segments.size(); ++s) order[next[segments[s].motion]++] = s;
  }
  std::vector<RowPiece> pieces;
  PieceWriter out(segments, &pieces);
  std::vector<LocalSegment> local;
  std::vector<uint64_t> open;
  for (size_t i = 0; i < order.size();) {
    const uint32_t m = segments[order[i]].motion;
    local.clear();
    for (; i < order.size() && segments[order[i]].motion == m; ++i) {
      Interval rows = LocalRowsOf(motions[m], segments[order[i]].frames, end_margin);
      if (rows.begin < rows.end) {
        local.push_back(
            {static_cast<uint32_t>(rows.begin), static_cast<uint32_t>(rows.end), order[i]});
      }
    }
    out.StartMotion(motions[m].first_row);
    SweepMotion(local, open, out);
  }
  return pieces;
}

// The rows of the exclusions as ascending disjoint intervals.
std::vector<Interval> ExcludedRows(const std::vector<IndexedMotion>& motions,
                                   const std::vector<ExclusionInput>& exclusions) {
  std::vector<Interval> cut;
  for (const ExclusionInput& e : exclusions) {
    const IndexedMotion& m = motions[e.motion];
    Interval rows = LocalRowsOf(m, e.frames, 0);
    if (rows.begin < rows.end) cut.push_back({m.first_row + rows.begin, m.first_row + rows.end});
  }
  std::sort(cut.begin(), cut.end(),
            [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
  std::vector<Interval> merged;  // disjoint and ascending: ends ascend too
  for (const Interval& i : cut) {
    if (!merged.empty() && i.begin <= merged.back().end) {
      merged.back().end = std::max(merged.back().end, i.end);
    } else {
      merged.push_back(i);
    }
  }
  return merged;
}

// `pieces` without the rows of `cut` (ascending, disjoint).
std::vector<RowPiece> Without(const std::vector<RowPiece>& pieces,
                              const std::vector<Interval>& cut) {
  std::vector<RowPiece> kept;
  kept.reserve(pieces.size() + cut.size());
  auto it = cut.begin();
  for (const RowPiece& piece : pieces) {
    while (it != cut.end() && it->end <= piece.begin) ++it;
    uint64_t cursor = piece.begin;
    for (auto c = it; c != cut.end() && c->begin < piece.end; ++c) {
      if (c->begin > cursor) kept.push_back({cursor, c->begin, piece.segment});
      cursor = std::max(cursor, c->end);
    }
    if (cursor < piece.end) kept.push_back({cursor, piece.end, piece.segment});
  }
  return kept;
}

// The piece holding `row`, or nullptr. REQUIRES: pieces ascending, disjoint.
const RowPiece* PieceHolding(uint64_t row, const std::vector<RowPiece>& pieces) {
  auto it = std::upper_bound(pieces.begin(), pieces.end(), row,
                             [](uint64_t r, const RowPiece& p) { return r < p.begin; });
  if (it == pieces.begin() || row >= std::prev(it)->end) return nullptr;
  return &*std::prev(it);
}

}  // namespace

CandidateRows Candidates(const std::vector<IndexedMotion>& motions,
                         const std::vector<SegmentInput>* segments,
                         const std::vector<ExclusionInput>& exclusions, uint32_t end_margin,
                         std::optional<uint64_t> skip_row) {
  CandidateRows out;
  if (segments) {
    out.pieces = OwnedPieces(motions, *segments, end_margin);
  } else {
    for (const IndexedMotion& m : motions) {
      Interval rows = LocalRowsOf(m, {m.first_frame, m.first_frame + m.rows}, end_margin);
      if (rows.begin < rows.end) {
        out.pieces.push_back({m.first_row + rows.begin, m.first_row + rows.end, -1});
      }
    }
  }
  std::vector<Interval> cut = ExcludedRows(motions, exclusions);
  if (skip_row) {
    // The skip row is a candidate when a piece holds it and no exclusion does.
    auto after = std::upper_bound(cut.begin(), cut.end(), *skip_row,
                                  [](uint64_t r, const Interval& i) { return r < i.begin; });
    const bool excluded = after != cut.begin() && *skip_row < std::prev(after)->end;
    const RowPiece* piece = excluded ? nullptr : PieceHolding(*skip_row, out.pieces);
    if (piece != nullptr) {
      out.skipped_segment = piece->segment;
      cut.insert(after, {*skip_row, *skip_row + 1});
    }
  }
  if (!cut.empty()) out.pieces = Without(out.pieces, cut);
  for (const RowPiece& p : out.pieces) {
    out.rows += p.end - p.begin;
    if (!out.runs.empty() && out.runs.back().end == p.begin) {
      out.runs.back().end = p.end;
    } else {
      out.runs.push_back({p.begin, p.end, -1});
    }
  }
  return out;
}

}  // namespace mocapdb::internal
