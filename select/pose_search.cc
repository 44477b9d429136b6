// PoseIndex::Search: candidates first (filter, exclusions, continuation), then
// the bounded scan (spec/features.md section 6).
#include <algorithm>
#include <cmath>

#include "select/pose_index_impl_internal.h"

namespace mocapdb {
namespace {

// Splits the piece holding `row` around it; returns the piece's segment, or
// nullopt if no piece holds the row.
std::optional<int64_t> TakeRow(uint64_t row, std::vector<internal::RowPiece>* pieces) {
  auto it = std::upper_bound(pieces->begin(), pieces->end(), row,
                             [](uint64_t r, const internal::RowPiece& p) { return r < p.begin; });
  if (it == pieces->begin()) return std::nullopt;
  --it;
  if (row >= it->end) return std::nullopt;
  internal::RowPiece piece = *it;
  it = pieces->erase(it);
  if (row + 1 < piece.end) it = pieces->insert(it, {row + 1, piece.end, piece.segment});
  if (piece.begin < row) pieces->insert(it, {piece.begin, row, piece.segment});
  return piece.segment;
}

// The piece holding `row`, or nullptr. REQUIRES: pieces ascending, disjoint.
const internal::RowPiece* PieceOf(uint64_t row, const std::vector<internal::RowPiece>& pieces) {
  auto it = std::upper_bound(pieces.begin(), pieces.end(), row,
                             [](uint64_t r, const internal::RowPiece& p) { return r < p.begin; });
  if (it == pieces.begin() || row >= std::prev(it)->end) return nullptr;
  return &*std::prev(it);
}

std::optional<int64_t> SegmentOf(uint64_t row, const std::vector<internal::RowPiece>& pieces) {
  const internal::RowPiece* piece = PieceOf(row, pieces);
  return piece ? std::optional<int64_t>(piece->segment) : std::nullopt;
}

// Adjacent pieces joined (segments dropped): the scan's cost then depends on
// the rows that pass, not on how many segments they were cut into.
std::vector<internal::RowPiece> Runs(const std::vector<internal::RowPiece>& pieces) {
  std::vector<internal::RowPiece> runs;
  for (const internal::RowPiece& p : pieces) {
    if (!runs.empty() && runs.back().end == p.begin) {
      runs.back().end = p.end;
    } else {
      runs.push_back({p.begin, p.end, -1});
    }
  }
  return runs;
}

}  // namespace

Result<PoseSearchResult> PoseIndex::Search(std::span<const float> query,
                                           const PoseSearchOptions& options) const {
  return Run(query, options, /*use_bounds=*/true);
}

Result<PoseSearchResult> PoseIndex::SearchBruteForce(std::span<const float> query,
                                                     const PoseSearchOptions& options) const {
  return Run(query, options, /*use_bounds=*/false);
}

Result<PoseSearchResult> PoseIndex::Run(std::span<const float> query,
                                        const PoseSearchOptions& options, bool use_bounds) const {
  const Impl& index = *impl_;
  const auto start = std::chrono::steady_clock::now();
  if (query.size() != index.dims) {
    return Status::InvalidArgument("pose search: the query has " + std::to_string(query.size()) +
                                   " values, the schema " + std::to_string(index.dims));
  }
  for (size_t d = 0; d < query.size(); ++d) {
    if (!std::isfinite(query[d])) {
      return Status::InvalidArgument("pose search: query value " + std::to_string(d) +
                                     " is not finite");
    }
  }
  if (options.k == 0) return Status::InvalidArgument("pose search: k must be at least 1");
  if (options.filter && options.segments) {
    return Status::InvalidArgument("pose search: give a filter or segments, not both");
  }
  auto motion_index = [&](std::string_view key) -> Result<size_t> {
    const internal::IndexedMotion* m = index.FindMotion(key);
    if (m == nullptr) return Status::NotFound("pose search: no motion '" + std::string(key) + "'");
    return static_cast<size_t>(m - index.motions.data());
  };

  std::optional<std::vector<internal::SegmentInput>> segments;
  std::vector<FrameRange> segment_frames;
  if (options.filter) {
    if (!index.phases) {
      return Status::NotFound("pose search: the database has no phase index for the filter");
    }
    MOCAPDB_ASSIGN_OR_RETURN(std::vector<QueryHit> hits, Evaluate(*index.phases, *options.filter));
    segments.emplace();
    for (const QueryHit& hit : hits) {
      const internal::IndexedMotion* m = index.FindMotion(hit.key);
      FrameRange frames{hit.start_frame.value_or(0), hit.end_frame.value_or(0)};
      segment_frames.push_back(frames);
      // A hit on a motion without raw data has no frames to search.
      if (m == nullptr || !hit.start_frame || !hit.end_frame) continue;
      segments->push_back({static_cast<size_t>(m - index.motions.data()), frames,
                           static_cast<int64_t>(segment_frames.size() - 1)});
    }
  } else if (options.segments) {
    segments.emplace();
    for (const PoseSegment& s : *options.segments) {
      MOCAPDB_ASSIGN_OR_RETURN(size_t m, motion_index(s.key));
      segments->push_back({m, s.frames, static_cast<int64_t>(segment_frames.size())});
      segment_frames.push_back(s.frames);
    }
  }
  std::vector<internal::ExclusionInput> exclusions;
  for (const ExcludedFrames& e : options.excluded) {
    MOCAPDB_ASSIGN_OR_RETURN(size_t m, motion_index(e.key));
    exclusions.push_back({m, e.frames});
  }
  std::vector<internal::RowPiece> pieces = internal::CandidatePieces(
      index.motions, segments, exclusions, options.end_margin, std::nullopt);

  std::vector<float> q(index.stride, 0.0f);
  std::copy(query.begin(), query.end(), q.begin());
  internal::TopK top(options.k);
  PoseSearchResult result;
  if (options.current) {
    MOCAPDB_ASSIGN_OR_RETURN(size_t m, motion_index(options.current->key));
    const internal::IndexedMotion& motion = index.motions[m];
    const uint64_t next = uint64_t{options.current->frame} + 1;
    if (next >= motion.first_frame && next - motion.first_frame < motion.rows) {
      const uint64_t row = motion.first_row + (next - motion.first_frame);
      if (std::optional<int64_t> segment = TakeRow(row, &pieces)) {
        float cost =
            internal::RowCost(q.data(), index.values.data() + row * index.stride, index.stride) -
            options.continuation_bias;
        top.Offer(cost, row, *segment);
        ++result.candidate_frames;
        ++result.evaluated_frames;
      }
    }
  }
  for (const internal::RowPiece& p : pieces) result.candidate_frames += p.end - p.begin;

  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (options.budget) deadline = start + *options.budget;
  internal::ScanCounters counters;
  internal::ScanPieces(index.scan_data(), q, Runs(pieces), use_bounds, deadline, &top, &counters);
  result.evaluated_frames += counters.evaluated;
  result.budget_exhausted = counters.budget_exhausted;

  for (const internal::ScoredRow& scored : top.rows()) {
    const internal::IndexedMotion& m = index.MotionOfRow(scored.row);
    PoseMatch match;
    match.key = m.key;
    match.frame = m.first_frame + static_cast<uint32_t>(scored.row - m.first_row);
    match.cost = scored.cost;
    // The scan saw runs without segments; the pieces say whose a row is (the
    // continuation row, taken out of them, was offered with its own).
    const int64_t segment = segments ? SegmentOf(scored.row, pieces).value_or(scored.segment) : -1;
    if (segment >= 0) {
      match.segment = segment;
      match.segment_frames = segment_frames[segment];
    }
    result.matches.push_back(match);
  }
  return result;
}

}  // namespace mocapdb
