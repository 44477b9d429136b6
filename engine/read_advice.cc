#include "engine/read_advice.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "engine/motion_geometry.h"

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// Motions with at most this much data are not advised (AdviseColdRead).
constexpr uint64_t kUnadvisedDataBytes = 16 * 1024;

// A first touch slower than this read the disk. A minor fault measures 1-3 us
// on these machines, a 4 KiB read from the disk 100 us or more; the time
// stamp counter runs at 1 to 4 GHz, so 50,000 ticks are 12 to 50 us.
#if defined(__x86_64__)
constexpr uint64_t kColdTouchTicks = 50'000;
uint64_t Ticks() { return __rdtsc(); }
#else
constexpr uint64_t kColdTouchTicks = 20'000;  // nanoseconds
uint64_t Ticks() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
#endif

void Touch(const std::byte* at) {
  std::byte value = *static_cast<const volatile std::byte*>(at);
  static_cast<void>(value);
}

// The stored bytes block `block` of column `read` contributes to the read:
// the asked frames of its chunk (whole checksum units when verifying), or the
// compressed fragment that holds it. Empty when the fragment's descriptor
// points outside the data region (the executor reports that).
ByteRange RangeOf(const MotionAccess& motion, const ReadPlan& plan, const ColumnRead& read,
                  uint32_t block) {
  const ff::MotionEntry& e = motion.entry;
  if (motion.compressed()) {
    ff::FragmentDesc desc;
    const uint32_t fragment =
        FragmentOf(motion.mode(), read.column, e.joint_count, block, e.block_count);
    std::memcpy(&desc, motion.table() + uint64_t{fragment} * sizeof(desc), sizeof(desc));
    if (desc.offset > e.data_length || desc.stored_length > e.data_length - desc.offset) return {};
    return {motion.data() + desc.offset, motion.data() + desc.offset + desc.stored_length};
  }
  const BlockSpan span =
      BlockSpanOf(e.frame_count, e.block_frames, block, plan.frames.begin, plan.frames.end);
  uint32_t lo = span.copy_lo;
  uint32_t hi = span.copy_hi;
  if (plan.verify) {
    const ChecksumUnits units = ChecksumUnitsOf(e.flags, e.block_frames);
    const uint64_t unit = units.frames;
    lo = static_cast<uint32_t>(lo / unit * unit);
    hi = static_cast<uint32_t>(std::min<uint64_t>(span.valid, (hi + unit - 1) / unit * unit));
  }
  const std::byte* chunk = read.chunk(block);
  return {chunk + uint64_t{lo} * read.element_bytes, chunk + uint64_t{hi} * read.element_bytes};
}

void WillNeed(const std::byte* begin, const std::byte* end) {
  static const uintptr_t page = uintptr_t(::sysconf(_SC_PAGESIZE));
  const uintptr_t start = reinterpret_cast<uintptr_t>(begin) / page * page;
  ::madvise(reinterpret_cast<void*>(start), reinterpret_cast<uintptr_t>(end) - start,
            MADV_WILLNEED);
}

}  // namespace

void AdviseColdRead(const MotionAccess& motion, ReadScratch& scratch) {
  // Data of a few pages faults in in as few reads as advice would queue, and
  // the probes' clock reads would be a large part of a small Get's cost.
  if (motion.entry.data_length <= kUnadvisedDataBytes) return;
  const ReadPlan& plan = scratch.plan;
  const uint32_t p = motion.entry.block_frames;
  const uint32_t first_block = plan.frames.begin / p;
  const uint32_t last_block = (plan.frames.end - 1) / p;
  // A few probes, spread over the plan's columns and its first and last
  // blocks, keep a warm read's cost flat in the number of columns.
  const size_t n = plan.column_count;
  const std::pair<size_t, uint32_t> probes[] = {
      {0, first_block}, {n / 3, first_block}, {2 * n / 3, first_block}, {n - 1, last_block}};
  bool cold = false;
  uint64_t before = Ticks();
  for (const auto& [index, block] : probes) {
    const ByteRange range = RangeOf(motion, plan, plan.columns()[index], block);
    if (range.begin == range.end) continue;
    Touch(range.begin);
    const uint64_t after = Ticks();
    if (after - before > kColdTouchTicks) {
      cold = true;
      break;
    }
    before = after;
  }
  if (!cold) return;
  // Every range, in file order, neighbours less than a page apart merged: one
  // system call per run of bytes.
  std::vector<ByteRange>& ranges = scratch.ranges;
  ranges.clear();
  for (uint32_t block = first_block; block <= last_block; ++block) {
    for (const ColumnRead& read : plan.columns()) {
      const ByteRange range = RangeOf(motion, plan, read, block);
      if (range.begin != range.end) ranges.push_back(range);
    }
  }
  std::sort(ranges.begin(), ranges.end(),
            [](const ByteRange& a, const ByteRange& b) { return a.begin < b.begin; });
  static const ptrdiff_t page = ptrdiff_t(::sysconf(_SC_PAGESIZE));
  ByteRange run = ranges.front();
  for (size_t i = 1; i < ranges.size(); ++i) {
    if (ranges[i].begin - run.end < page) {
      run.end = std::max(run.end, ranges[i].end);
      continue;
    }
    WillNeed(run.begin, run.end);
    run = ranges[i];
  }
  WillNeed(run.begin, run.end);
}

Status FetchPlannedRead(const MotionAccess& motion, ReadScratch& scratch, RemoteFile& remote) {
  const ReadPlan& plan = scratch.plan;
  const uint32_t p = motion.entry.block_frames;
  std::vector<RemoteFile::Range> ranges;
  for (uint32_t block = plan.frames.begin / p; block <= (plan.frames.end - 1) / p; ++block) {
    for (const ColumnRead& read : plan.columns()) {
      const ByteRange range = RangeOf(motion, plan, read, block);
      if (range.begin == range.end) continue;
      ranges.push_back({static_cast<uint64_t>(range.begin - remote.data()),
                        static_cast<uint64_t>(range.end - range.begin)});
    }
  }
  return remote.Fetch(ranges);
}

}  // namespace mocapdb::internal
