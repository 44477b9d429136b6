#include <algorithm>

#include "select/pose_candidates_internal.h"

namespace mocapdb::internal {
namespace {

struct Interval {
  uint64_t begin = 0;
  uint64_t end = 0;
};

// Row interval of `frames` of `m`, clipped to its complete run and end margin.
Interval RowsOf(const IndexedMotion& m, FrameRange frames, uint32_t end_margin) {
  uint64_t run_end = m.rows > end_margin ? m.rows - end_margin : 0;
  uint64_t begin = frames.begin > m.first_frame ? frames.begin - m.first_frame : 0;
  uint64_t end = frames.end > m.first_frame ? frames.end - m.first_frame : 0;
  begin = std::min<uint64_t>(begin, run_end);
  end = std::min<uint64_t>(end, run_end);
  return {m.first_row + begin, m.first_row + std::max(begin, end)};
}

struct Edge {
  uint64_t row;
  uint32_t priority;
  bool opens;
};

// Appends the pieces of one motion's segment edges (any order) to `pieces`:
// a sweep with a min-heap of the open segments' priorities (closed ones are
// popped lazily). `open` and `closed` are scratch space.
void SweepMotion(std::vector<Edge>& edges, const std::vector<SegmentInput>& segments,
                 std::vector<uint32_t>& open, std::vector<uint8_t>& closed,
                 std::vector<RowPiece>* pieces) {
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.row < b.row; });
  auto lower = [](uint32_t a, uint32_t b) { return a > b; };
  open.clear();
  uint64_t from = 0;
  for (size_t e = 0; e < edges.size();) {
    const uint64_t row = edges[e].row;
    while (!open.empty() && closed[open.front()]) {
      std::pop_heap(open.begin(), open.end(), lower);
      open.pop_back();
    }
    if (!open.empty() && row > from) {
      const int64_t id = segments[open.front()].id;
      if (!pieces->empty() && pieces->back().end == from && pieces->back().segment == id) {
        pieces->back().end = row;
      } else {
        pieces->push_back({from, row, id});
      }
    }
    for (; e < edges.size() && edges[e].row == row; ++e) {
      if (edges[e].opens) {
        open.push_back(edges[e].priority);
        std::push_heap(open.begin(), open.end(), lower);
      } else {
        closed[edges[e].priority] = 1;
      }
    }
    from = row;
  }
}

// The rows of `segments` (priority order: a row covered by several belongs to
// the first), as ascending disjoint pieces. The segments are bucketed by
// motion (a counting sort, O(S + M)) and each motion's few are swept on their
// own, so the cost is linear in the segments, with no allocation per segment,
// whatever their overlap (issue 15: one sort of all 2 S edges made 5,000
// overlapping segments cost more than scanning their 131k frames).
std::vector<RowPiece> OwnedPieces(const std::vector<IndexedMotion>& motions,
                                  const std::vector<SegmentInput>& segments, uint32_t end_margin) {
  std::vector<uint32_t> start(motions.size() + 1, 0);
  for (const SegmentInput& s : segments) ++start[s.motion + 1];
  for (size_t m = 0; m < motions.size(); ++m) start[m + 1] += start[m];
  std::vector<uint32_t> by_motion(segments.size());
  {
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (size_t s = 0; s < segments.size(); ++s) {
      by_motion[next[segments[s].motion]++] = static_cast<uint32_t>(s);
    }
  }
  std::vector<RowPiece> pieces;
  std::vector<Edge> edges;
  std::vector<uint32_t> open;
  std::vector<uint8_t> closed(segments.size(), 0);
  for (size_t m = 0; m < motions.size(); ++m) {
    if (start[m] == start[m + 1]) continue;
    edges.clear();
    for (uint32_t i = start[m]; i < start[m + 1]; ++i) {
      const uint32_t s = by_motion[i];
      Interval rows = RowsOf(motions[m], segments[s].frames, end_margin);
      if (rows.end <= rows.begin) continue;
      edges.push_back({rows.begin, s, true});
      edges.push_back({rows.end, s, false});
    }
    SweepMotion(edges, segments, open, closed, &pieces);
  }
  return pieces;
}

}  // namespace

std::vector<RowPiece> CandidatePieces(const std::vector<IndexedMotion>& motions,
                                      const std::optional<std::vector<SegmentInput>>& segments,
                                      const std::vector<ExclusionInput>& exclusions,
                                      uint32_t end_margin, std::optional<uint64_t> skip_row) {
  std::vector<RowPiece> pieces;
  if (segments) {
    pieces = OwnedPieces(motions, *segments, end_margin);
  } else {
    for (const IndexedMotion& m : motions) {
      Interval rows = RowsOf(m, {m.first_frame, m.first_frame + m.rows}, end_margin);
      if (rows.end > rows.begin) pieces.push_back({rows.begin, rows.end, -1});
    }
  }
  std::vector<Interval> cut;
  for (const ExclusionInput& e : exclusions) {
    Interval rows = RowsOf(motions[e.motion], e.frames, 0);
    if (rows.end > rows.begin) cut.push_back(rows);
  }
  if (skip_row) cut.push_back({*skip_row, *skip_row + 1});
  if (cut.empty()) return pieces;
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
  std::vector<RowPiece> kept;
  for (const RowPiece& piece : pieces) {
    uint64_t cursor = piece.begin;
    auto it = std::upper_bound(merged.begin(), merged.end(), cursor,
                               [](uint64_t row, const Interval& i) { return row < i.end; });
    for (; it != merged.end() && it->begin < piece.end; ++it) {
      if (it->begin > cursor) kept.push_back({cursor, it->begin, piece.segment});
      cursor = std::max(cursor, it->end);
    }
    if (cursor < piece.end) kept.push_back({cursor, piece.end, piece.segment});
  }
  return kept;
}

}  // namespace mocapdb::internal
