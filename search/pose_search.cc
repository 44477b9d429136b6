// PoseIndex::Search: candidates first (filter, exclusions, continuation), then
// the bounded scan (spec/features.md section 6).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "search/pose_index_impl_internal.h"

namespace mocapdb {
namespace {

// The segment a matched row was reported in: the piece holding it, or the
// continuation row's own. REQUIRES: pieces ascending, disjoint.
int64_t SegmentOf(const internal::ScoredRow& scored,
                  const std::vector<internal::RowPiece>& pieces) {
  auto it = std::upper_bound(pieces.begin(), pieces.end(), scored.row,
                             [](uint64_t r, const internal::RowPiece& p) { return r < p.begin; });
  if (it == pieces.begin() || scored.row >= std::prev(it)->end) return scored.segment;
  return std::prev(it)->segment;
}

// The deadline `budget` after `start`, saturated: start + budget would wrap
// the clock for a budget near its maximum (and so end the scan at once).
std::chrono::steady_clock::time_point DeadlineAfter(std::chrono::steady_clock::time_point start,
                                                    std::chrono::microseconds budget) {
  using Clock = std::chrono::steady_clock;
  if (budget <= std::chrono::microseconds::zero()) return start;
  const auto room =
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::time_point::max() - start);
  if (budget >= room) return Clock::time_point::max();
  return start + std::chrono::duration_cast<Clock::duration>(budget);
}

}  // namespace

Status CheckContinuationBias(double bias, std::string_view name) {
  if (std::isfinite(bias) && std::abs(bias) <= kMaxContinuationBias) return Status::Ok();
  char text[32];
  std::snprintf(text, sizeof text, "%g", bias);
  return Status::InvalidArgument(std::string(name) +
                                 ": the continuation bias must be a finite number from -1e6 to "
                                 "1e6, not " +
                                 text);
}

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
  MOCAPDB_RETURN_IF_ERROR(CheckContinuationBias(options.continuation_bias, "pose search"));
  if (options.filter && options.segments) {
    return Status::InvalidArgument("pose search: give a filter or segments, not both");
  }
  // A key is looked up only when it differs from the previous one: segments
  // and hits usually come grouped by motion.
  const internal::IndexedMotion* last = nullptr;
  auto find_motion = [&](std::string_view key) -> const internal::IndexedMotion* {
    if (last == nullptr || last->key != key) last = index.FindMotion(key);
    return last;
  };
  auto motion_index = [&](std::string_view key) -> Result<uint32_t> {
    const internal::IndexedMotion* m = find_motion(key);
    if (m == nullptr) return Status::NotFound("pose search: no motion '" + std::string(key) + "'");
    return static_cast<uint32_t>(m - index.motions.data());
  };

  // segments[i].id indexes the hits (or options.segments): their frames are
  // what a match reports.
  std::optional<std::vector<internal::SegmentInput>> segments;
  std::vector<QueryHit> hits;
  if (options.filter) {
    MOCAPDB_RETURN_IF_ERROR(index.LoadPhases());
    if (!index.phases) {
      return Status::NotFound("pose search: the database has no phase index for the filter");
    }
    MOCAPDB_ASSIGN_OR_RETURN(
        hits, Evaluate(*index.phases, *options.filter, SIZE_MAX, options.filter_budget));
    segments.emplace();
    segments->reserve(hits.size());
    for (size_t h = 0; h < hits.size(); ++h) {
      const QueryHit& hit = hits[h];
      // A hit on a motion without raw data has no frames to search.
      if (!hit.start_frame || !hit.end_frame) continue;
      const internal::IndexedMotion* m = find_motion(hit.key);
      if (m == nullptr) continue;
      segments->push_back({static_cast<uint32_t>(m - index.motions.data()),
                           {*hit.start_frame, *hit.end_frame},
                           static_cast<int64_t>(h)});
    }
  } else if (options.segments) {
    segments.emplace();
    segments->reserve(options.segments->size());
    for (size_t i = 0; i < options.segments->size(); ++i) {
      const PoseSegment& s = (*options.segments)[i];
      MOCAPDB_ASSIGN_OR_RETURN(uint32_t m, motion_index(s.key));
      segments->push_back({m, s.frames, static_cast<int64_t>(i)});
    }
  }
  auto segment_frames = [&](int64_t id) -> FrameRange {
    if (options.filter) return {*hits[id].start_frame, *hits[id].end_frame};
    return (*options.segments)[id].frames;
  };
  std::vector<internal::ExclusionInput> exclusions;
  for (const ExcludedFrames& e : options.excluded) {
    MOCAPDB_ASSIGN_OR_RETURN(uint32_t m, motion_index(e.key));
    exclusions.push_back({m, e.frames});
  }
  // The continuation row, the frame after the current one if it is indexed.
  std::optional<uint64_t> continuation;
  if (options.current) {
    MOCAPDB_ASSIGN_OR_RETURN(uint32_t m, motion_index(options.current->key));
    const internal::IndexedMotion& motion = index.motions[m];
    const uint64_t next = uint64_t{options.current->frame} + 1;
    if (next >= motion.first_frame && next - motion.first_frame < motion.rows) {
      continuation = motion.first_row + (next - motion.first_frame);
    }
  }
  internal::CandidateRows candidates = internal::Candidates(
      index.motions, segments ? &*segments : nullptr, exclusions, options.end_margin, continuation);

  std::vector<float> q(index.stride, 0.0f);
  std::copy(query.begin(), query.end(), q.begin());
  internal::TopK top(options.k);
  PoseSearchResult result;
  result.candidate_frames = candidates.rows;
  if (candidates.skipped_segment) {
    const uint64_t row = *continuation;
    float cost =
        internal::RowCost(q.data(), index.values.data() + row * index.stride, index.stride) -
        options.continuation_bias;
    top.Offer(cost, row, *candidates.skipped_segment);
    ++result.candidate_frames;
    ++result.evaluated_frames;
  }

  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (options.budget) deadline = DeadlineAfter(start, *options.budget);
  internal::ScanCounters counters;
  internal::ScanPieces(index.scan_data(), q, candidates.runs, use_bounds, deadline, &top,
                       &counters);
  result.evaluated_frames += counters.evaluated;
  result.budget_exhausted = counters.budget_exhausted;

  for (const internal::ScoredRow& scored : top.TakeSorted()) {
    const internal::IndexedMotion& m = index.MotionOfRow(scored.row);
    PoseMatch match;
    match.key = m.key;
    match.frame = m.first_frame + static_cast<uint32_t>(scored.row - m.first_row);
    match.cost = scored.cost;
    // The scan saw runs without segments; the pieces say whose a row is (the
    // continuation row, taken out of them, was offered with its own).
    const int64_t segment = segments ? SegmentOf(scored, candidates.pieces) : -1;
    if (segment >= 0) {
      match.segment = segment;
      match.segment_frames = segment_frames(segment);
    }
    result.matches.push_back(match);
  }
  return result;
}

}  // namespace mocapdb
