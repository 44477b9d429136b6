#include <algorithm>
#include <functional>

#include "search/segment_owners_internal.h"

namespace mocapdb::internal {
namespace {

constexpr uint64_t kAll = ~uint64_t{0};

bool ByBeginThenPriority(const LocalSegment& a, const LocalSegment& b) {
  return a.begin < b.begin || (a.begin == b.begin && a.priority < b.priority);
}

void Append(uint32_t begin, uint32_t end, uint32_t priority, std::vector<LocalSegment>* owned) {
  owned->push_back({begin, end, priority});
}

// REQUIRES: sorted by ByBeginThenPriority and that order is the priority
// order. A row of segment j is an earlier one's iff it lies below the
// furthest end of those before j (their first rows are all <= j's).
void OwnInOrder(const std::vector<LocalSegment>& segments, std::vector<LocalSegment>* owned) {
  uint32_t covered = 0;
  for (const LocalSegment& s : segments) {
    const uint32_t begin = std::max(s.begin, covered);
    if (begin < s.end) Append(begin, s.end, s.priority, owned);
    covered = std::max(covered, s.end);
  }
}

// Paints the rows [low, low + 64 * words) in priority order: each segment
// takes the rows no earlier one took, as runs of clear bits found 64 at a
// time; a run is recorded at its first row, and the recorded starts, read
// back in row order, are the pieces ascending (a run cut by a word boundary
// is two pieces, joined by the caller).
void Paint(const std::vector<LocalSegment>& segments, uint32_t low, uint32_t words, OwnerScratch& s,
           std::vector<LocalSegment>* owned) {
  s.owned_bits.assign(words, 0);
  s.start_bits.assign(words, 0);
  s.piece_owner.resize(size_t{words} * 64);
  s.piece_end.resize(size_t{words} * 64);
  for (const LocalSegment& seg : segments) {
    const uint32_t b = seg.begin - low, e = seg.end - low;
    for (uint32_t w = b / 64; w * 64 < e; ++w) {
      uint64_t mask = kAll;
      if (w == b / 64) mask &= kAll << (b % 64);
      if ((w + 1) * 64 > e) mask &= kAll >> (64 - (e - w * 64));
      uint64_t free = mask & ~s.owned_bits[w];
      s.owned_bits[w] |= free;
      while (free != 0) {
        const int x = __builtin_ctzll(free);
        const uint64_t rest = ~(free >> x);  // its lowest set bit ends the run
        const int length = rest == 0 ? 64 - x : __builtin_ctzll(rest);
        const uint32_t at = w * 64 + static_cast<uint32_t>(x);
        s.start_bits[w] |= uint64_t{1} << x;
        s.piece_owner[at] = seg.priority;
        s.piece_end[at] = at + static_cast<uint32_t>(length);
        free = x + length == 64 ? 0 : free & (kAll << (x + length));
      }
    }
  }
  for (uint32_t w = 0; w < words; ++w) {
    for (uint64_t bits = s.start_bits[w]; bits != 0; bits &= bits - 1) {
      const uint32_t at = w * 64 + static_cast<uint32_t>(__builtin_ctzll(bits));
      Append(low + at, low + s.piece_end[at], s.piece_owner[at], owned);
    }
  }
}

// Sorted by first row, swept: the owner of the rows from `row` on is the open
// segment of least priority; ended ones are popped when they reach the top.
void SweepWithHeap(std::vector<LocalSegment>& segments, std::vector<uint64_t>& open,
                   std::vector<LocalSegment>* owned) {
  std::sort(segments.begin(), segments.end(), ByBeginThenPriority);
  const auto later = std::greater<uint64_t>();  // a min-heap of (priority << 32 | end)
  auto end_of = [](uint64_t entry) { return static_cast<uint32_t>(entry); };
  open.clear();
  uint32_t row = 0;
  for (size_t next = 0;;) {
    while (!open.empty() && end_of(open.front()) <= row) {
      std::pop_heap(open.begin(), open.end(), later);
      open.pop_back();
    }
    if (open.empty()) {
      if (next == segments.size()) return;
      row = segments[next].begin;
    }
    for (; next < segments.size() && segments[next].begin <= row; ++next) {
      open.push_back(uint64_t{segments[next].priority} << 32 | segments[next].end);
      std::push_heap(open.begin(), open.end(), later);
    }
    const uint32_t owner_end = end_of(open.front());
    const uint32_t stop =
        next < segments.size() ? std::min(owner_end, segments[next].begin) : owner_end;
    Append(row, stop, static_cast<uint32_t>(open.front() >> 32), owned);
    row = stop;
  }
}

}  // namespace

void SegmentOwners(std::vector<LocalSegment>& segments, OwnerScratch& scratch,
                   std::vector<LocalSegment>* owned) {
  if (std::is_sorted(segments.begin(), segments.end(), ByBeginThenPriority)) {
    OwnInOrder(segments, owned);
    return;
  }
  uint32_t low = segments[0].begin, high = segments[0].end;
  uint64_t words_painted = 0;
  for (const LocalSegment& s : segments) {
    low = std::min(low, s.begin);
    high = std::max(high, s.end);
    words_painted += (s.end - 1) / 64 - s.begin / 64 + 1;
  }
  low = low / 64 * 64;
  const uint32_t words = (high - low + 63) / 64;
  if (words + words_painted <= 8 * uint64_t{segments.size()}) {
    Paint(segments, low, words, scratch, owned);
  } else {
    SweepWithHeap(segments, scratch.heap, owned);
  }
}

}  // namespace mocapdb::internal
