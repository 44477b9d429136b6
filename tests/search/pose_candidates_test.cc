// The candidate rows of a pose search (search/pose_candidates.cc) against a
// row-by-row reference written from spec/features.md section 6: each row goes
// to the first segment in the query's order that holds it, inside the motion's
// complete run less the end margin, minus exclusions and the continuation row.
// Each way SegmentOwners takes a motion apart is driven: segments in ascending
// order (as a PhaseQuery's hits come), scrambled, heavily overlapping ones
// across many short motions (the bitmap), few scattered over long motions (the
// heap sweep), grouped by motion or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "search/pose_candidates_internal.h"

namespace mocapdb::internal {
namespace {

std::vector<IndexedMotion> CandidateTestMotions(std::mt19937_64& rng, int count,
                                                uint32_t max_rows) {
  std::vector<IndexedMotion> motions;
  uint64_t row = 0;
  for (int i = 0; i < count; ++i) {
    IndexedMotion m;
    m.key = std::to_string(i);
    m.key.insert(m.key.begin(), 'm');
    m.first_row = row;
    m.first_frame = static_cast<uint32_t>(rng() % 4);
    m.rows = 1 + static_cast<uint32_t>(rng() % max_rows);
    row += m.rows;
    motions.push_back(m);
  }
  return motions;
}

struct CandidateCase {
  std::vector<IndexedMotion> motions;
  std::vector<SegmentInput> segments;
  std::vector<ExclusionInput> exclusions;
  uint32_t end_margin = 0;
  std::optional<uint64_t> skip_row;
};

// Row -> segment of every candidate row, one row at a time.
std::map<uint64_t, int64_t> OwnersRowByRow(const CandidateCase& c, bool with_segments) {
  std::map<uint64_t, int64_t> owners;
  for (uint32_t m = 0; m < c.motions.size(); ++m) {
    const IndexedMotion& motion = c.motions[m];
    for (uint32_t r = 0; r < motion.rows; ++r) {
      const uint32_t frame = motion.first_frame + r;
      if (r + c.end_margin >= motion.rows) continue;
      bool excluded = false;
      for (const ExclusionInput& e : c.exclusions) {
        excluded |= e.motion == m && frame >= e.frames.begin && frame < e.frames.end;
      }
      if (excluded || c.skip_row == motion.first_row + r) continue;
      int64_t owner = with_segments ? -2 : -1;
      for (size_t s = 0; with_segments && s < c.segments.size(); ++s) {
        const SegmentInput& seg = c.segments[s];
        if (seg.motion == m && frame >= seg.frames.begin && frame < seg.frames.end) {
          owner = seg.id;
          break;
        }
      }
      if (owner >= -1) owners[motion.first_row + r] = owner;
    }
  }
  return owners;
}

// The skip row's segment had it not been skipped, as the reference sees it.
std::optional<int64_t> SkippedRowByRow(CandidateCase c, bool with_segments) {
  if (!c.skip_row) return std::nullopt;
  const uint64_t row = *c.skip_row;
  c.skip_row.reset();
  auto owners = OwnersRowByRow(c, with_segments);
  auto it = owners.find(row);
  return it == owners.end() ? std::nullopt : std::optional<int64_t>(it->second);
}

void ExpectCandidatesAsRowByRow(const CandidateCase& c, bool with_segments) {
  CandidateRows got = Candidates(c.motions, with_segments ? &c.segments : nullptr, c.exclusions,
                                 c.end_margin, c.skip_row);
  std::map<uint64_t, int64_t> owners;
  uint64_t previous_end = 0;
  for (size_t i = 0; i < got.pieces.size(); ++i) {
    const RowPiece& p = got.pieces[i];
    ASSERT_LT(p.begin, p.end) << i;
    if (i > 0) {
      ASSERT_GE(p.begin, previous_end) << "pieces not ascending and disjoint at " << i;
    }
    previous_end = p.end;
    for (uint64_t r = p.begin; r < p.end; ++r) owners[r] = p.segment;
  }
  EXPECT_EQ(owners, OwnersRowByRow(c, with_segments));
  EXPECT_EQ(got.rows, owners.size());
  EXPECT_EQ(got.skipped_segment, SkippedRowByRow(c, with_segments));
  // The runs are the same rows, joined: no two touch.
  uint64_t run_rows = 0;
  for (size_t i = 0; i < got.runs.size(); ++i) {
    const RowPiece& run = got.runs[i];
    EXPECT_EQ(run.segment, -1);
    if (i > 0) {
      EXPECT_GT(run.begin, got.runs[i - 1].end) << "runs not joined at " << i;
    }
    for (uint64_t r = run.begin; r < run.end; ++r) EXPECT_TRUE(owners.count(r)) << r;
    run_rows += run.end - run.begin;
  }
  EXPECT_EQ(run_rows, owners.size());
}

// `per_motion` segments on each of `motions` motions; `ascending`: each
// motion's in order of first frame and grouped by ascending motion (a
// PhaseQuery's hits), otherwise scrambled.
CandidateCase RandomCandidateCase(std::mt19937_64& rng, int motions, int per_motion, bool ascending,
                                  uint32_t max_rows = 150) {
  CandidateCase c;
  c.motions = CandidateTestMotions(rng, motions, max_rows);
  for (uint32_t m = 0; m < c.motions.size(); ++m) {
    const IndexedMotion& motion = c.motions[m];
    for (int s = 0; s < per_motion; ++s) {
      uint32_t begin = static_cast<uint32_t>(rng() % (motion.first_frame + motion.rows + 6));
      uint32_t length = static_cast<uint32_t>(rng() % 70);  // some empty
      c.segments.push_back({m, {begin, begin + length}, 0});
    }
  }
  if (ascending) {
    std::stable_sort(
        c.segments.begin(), c.segments.end(), [](const SegmentInput& a, const SegmentInput& b) {
          return a.motion < b.motion || (a.motion == b.motion && a.frames.begin < b.frames.begin);
        });
  } else {
    std::shuffle(c.segments.begin(), c.segments.end(), rng);
  }
  // Ids as a filter's hits have them: their position, with gaps (hits without frames).
  for (size_t s = 0; s < c.segments.size(); ++s) c.segments[s].id = static_cast<int64_t>(3 * s + 1);
  c.end_margin = static_cast<uint32_t>(rng() % 20);
  for (int e = 0; e < 3; ++e) {
    uint32_t m = static_cast<uint32_t>(rng() % motions);
    uint32_t begin = static_cast<uint32_t>(rng() % (c.motions[m].rows + 4));
    c.exclusions.push_back({m, {begin, begin + static_cast<uint32_t>(rng() % 40)}});
  }
  return c;
}

TEST(PoseCandidates, ScrambledOverlappingSegmentsGiveEachRowToTheFirstHoldingIt) {
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < 40; ++trial) {
    CandidateCase c = RandomCandidateCase(rng, 25, 1 + trial % 12, /*ascending=*/false);
    if (trial % 2 == 0) c.exclusions.clear();
    const IndexedMotion& last = c.motions.back();
    c.skip_row = rng() % (last.first_row + last.rows);
    ExpectCandidatesAsRowByRow(c, true);
    if (HasFatalFailure()) return;
  }
}

TEST(PoseCandidates, SegmentsInAscendingOrderGiveEachRowToTheFirstHoldingIt) {
  std::mt19937_64 rng(16);
  for (int trial = 0; trial < 40; ++trial) {
    CandidateCase c = RandomCandidateCase(rng, 25, 1 + trial % 12, /*ascending=*/true);
    const IndexedMotion& last = c.motions.back();
    if (trial % 3 != 0) c.skip_row = rng() % (last.first_row + last.rows);
    ExpectCandidatesAsRowByRow(c, true);
    if (HasFatalFailure()) return;
  }
}

// Segments of at most 70 rows scattered over motions of up to 20,000: too
// sparse to paint, swept with the heap.
TEST(PoseCandidates, FewSegmentsScatteredOverLongMotionsAreSweptExactly) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 10; ++trial) {
    CandidateCase c = RandomCandidateCase(rng, 6, 2 + trial % 5, /*ascending=*/false, 20000);
    c.skip_row = rng() % (c.motions.back().first_row + c.motions.back().rows);
    ExpectCandidatesAsRowByRow(c, true);
    if (HasFatalFailure()) return;
  }
}

// Grouped by motion but scrambled inside each motion, and motions in
// descending order: each way of taking the segments apart meets the other.
TEST(PoseCandidates, GroupedButUnorderedSegmentsAreSweptExactly) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    CandidateCase c = RandomCandidateCase(rng, 12, 8, /*ascending=*/false);
    std::stable_sort(c.segments.begin(), c.segments.end(),
                     [descending = trial % 2 == 1](const SegmentInput& a, const SegmentInput& b) {
                       return descending ? a.motion > b.motion : a.motion < b.motion;
                     });
    ExpectCandidatesAsRowByRow(c, true);
    if (HasFatalFailure()) return;
  }
}

TEST(PoseCandidates, WithoutSegmentsEveryRowButTheCutOnesIsACandidate) {
  std::mt19937_64 rng(18);
  for (int trial = 0; trial < 10; ++trial) {
    CandidateCase c = RandomCandidateCase(rng, 10, 0, false);
    c.skip_row = rng() % (c.motions.back().first_row + c.motions.back().rows);
    ExpectCandidatesAsRowByRow(c, false);
    if (HasFatalFailure()) return;
  }
}

TEST(PoseCandidates, AnExcludedSkipRowIsNoCandidate) {
  CandidateCase c;
  c.motions = {{"a", 0, 0, 50}, {"b", 50, 10, 50}};
  c.segments = {{1, {10, 40}, 0}, {1, {20, 60}, 1}};
  c.exclusions = {{1, {25, 30}}};
  c.skip_row = 50 + 16;  // frame 26 of "b": excluded
  CandidateRows got = Candidates(c.motions, &c.segments, c.exclusions, 0, c.skip_row);
  EXPECT_FALSE(got.skipped_segment);
  EXPECT_EQ(got.rows, 50u - 5u);
  c.skip_row = 50 + 35;  // frame 45: the second segment's, the first ended at 40
  got = Candidates(c.motions, &c.segments, c.exclusions, 0, c.skip_row);
  EXPECT_EQ(got.skipped_segment, 1);
  EXPECT_EQ(got.rows, 50u - 5u - 1u);
  ExpectCandidatesAsRowByRow(c, true);
}

}  // namespace
}  // namespace mocapdb::internal
