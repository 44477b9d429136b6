#include <algorithm>
#include <map>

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

// Appends `piece` minus the intervals of `taken` (disjoint, keyed by begin),
// and adds what it appended to `taken`.
void AddUncovered(RowPiece piece, std::map<uint64_t, uint64_t>* taken, std::vector<RowPiece>* out) {
  uint64_t cursor = piece.begin;
  auto it = taken->upper_bound(cursor);
  if (it != taken->begin()) {
    auto previous = std::prev(it);
    if (previous->second > cursor) cursor = previous->second;
  }
  std::vector<Interval> added;
  while (cursor < piece.end) {
    uint64_t stop = piece.end;
    if (it != taken->end() && it->first < stop) stop = it->first;
    if (stop > cursor) added.push_back({cursor, stop});
    if (it == taken->end() || it->first >= piece.end) break;
    cursor = std::max(cursor, it->second);
    ++it;
  }
  for (const Interval& a : added) {
    out->push_back({a.begin, a.end, piece.segment});
    (*taken)[a.begin] = a.end;
  }
}

}  // namespace

std::vector<RowPiece> CandidatePieces(const std::vector<IndexedMotion>& motions,
                                      const std::optional<std::vector<SegmentInput>>& segments,
                                      const std::vector<ExclusionInput>& exclusions,
                                      uint32_t end_margin, std::optional<uint64_t> skip_row) {
  std::vector<RowPiece> pieces;
  if (segments) {
    std::map<uint64_t, uint64_t> taken;
    for (size_t s = 0; s < segments->size(); ++s) {
      const SegmentInput& segment = (*segments)[s];
      Interval rows = RowsOf(motions[segment.motion], segment.frames, end_margin);
      if (rows.end > rows.begin) {
        AddUncovered({rows.begin, rows.end, segment.id}, &taken, &pieces);
      }
    }
    std::sort(pieces.begin(), pieces.end(),
              [](const RowPiece& a, const RowPiece& b) { return a.begin < b.begin; });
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
