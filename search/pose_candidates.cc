#include <algorithm>

#include "search/pose_candidates_internal.h"
#include "search/segment_owners_internal.h"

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
  pieces.reserve(segments.size());  // as many as segments, unless overlaps cut them
  std::vector<LocalSegment> local, owned;
  OwnerScratch scratch;
  for (size_t i = 0; i < order.size();) {
    const uint32_t m = segments[order[i]].motion;
    const IndexedMotion& motion = motions[m];
    local.clear();
    for (; i < order.size() && segments[order[i]].motion == m; ++i) {
      Interval rows = LocalRowsOf(motion, segments[order[i]].frames, end_margin);
      if (rows.begin < rows.end) {
        local.push_back(
            {static_cast<uint32_t>(rows.begin), static_cast<uint32_t>(rows.end), order[i]});
      }
    }
    owned.clear();
    SegmentOwners(local, scratch, &owned);
    for (const LocalSegment& o : owned) {
      const uint64_t begin = motion.first_row + o.begin, end = motion.first_row + o.end;
      const int64_t id = segments[o.priority].id;
      if (!pieces.empty() && pieces.back().end == begin && pieces.back().segment == id) {
        pieces.back().end = end;  // a run the sweep cut, or one segment's two pieces
      } else {
        pieces.push_back({begin, end, id});
      }
    }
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
