#include "engine/read_advice.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <memory>

#include "engine/motion_geometry.h"

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// Motions with at most this much data are not probed (PrepareColdRead).
constexpr uint64_t kUnprobedDataBytes = 16 * 1024;

// A touch slower than this found its page unmapped. A load of a mapped page
// costs at most a few hundred nanoseconds (a TLB and a cache miss), a page
// fault 1 us or more (15-40 us on this project's VMs); the time stamp counter
// runs at 1 to 4 GHz, so 5,000 ticks are 1.25 to 5 us.
#if defined(__x86_64__)
constexpr uint64_t kUnmappedTouchTicks = 5'000;
uint64_t Ticks() { return __rdtsc(); }
#else
constexpr uint64_t kUnmappedTouchTicks = 2'000;  // nanoseconds
uint64_t Ticks() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
#endif

// Staging holds at most this much: a larger read is advised instead, so that
// one read of a huge motion does not take that much memory beside its output.
constexpr uint64_t kMostStagedBytes = uint64_t{64} << 20;
// A thread keeps its staging buffer for the next read up to this size.
constexpr uint64_t kKeptStagingBytes = uint64_t{16} << 20;
constexpr size_t kPage = 4096;
// A staged read is announced to the kernel in pieces of this size (Stage).
constexpr uint64_t kReadPieceBytes = uint64_t{512} << 10;

// The thread's staging buffer: page-aligned, never value-initialized (the
// pread writes it).
class StagingBuffer {
 public:
  // At least `bytes` of storage, or nullptr if the allocation failed.
  std::byte* Reserve(size_t bytes) {
    if (bytes > capacity_) {
      const size_t rounded = (bytes + kPage - 1) / kPage * kPage;
      bytes_.reset(static_cast<std::byte*>(std::aligned_alloc(kPage, rounded)));
      capacity_ = bytes_ ? rounded : 0;
    }
    return bytes_.get();
  }
  // Gives a buffer too large to keep back (after its read: at the next
  // PrepareColdRead of a probed motion).
  void Trim() {
    if (capacity_ > kKeptStagingBytes) {
      bytes_.reset();
      capacity_ = 0;
    }
  }

 private:
  struct Free {
    void operator()(std::byte* p) const { std::free(p); }
  };
  std::unique_ptr<std::byte, Free> bytes_;
  size_t capacity_ = 0;
};

StagingBuffer& ThreadStaging() {
  thread_local StagingBuffer staging;
  return staging;
}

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
  if (plan.verify) {  // whole checksum units
    const ChecksumUnits units = ChecksumUnitsOf(e.flags, e.block_frames);
    const UnitRange held = UnitsHolding(units, span);
    lo = ChecksumUnitFrames(units, held.first, span.valid).lo;
    hi = ChecksumUnitFrames(units, held.last, span.valid).hi;
  }
  const std::byte* chunk = read.chunk(block);
  return {chunk + uint64_t{lo} * read.element_bytes, chunk + uint64_t{hi} * read.element_bytes};
}

// True if a probe touch of the plan's bytes was slower than a load of a
// mapped page.
bool PlanUnmapped(const MotionAccess& motion, const ReadPlan& plan) {
  const BlockRange blocks = BlocksHolding(plan.frames, motion.entry.block_frames);
  const uint32_t first_block = blocks.first;
  const uint32_t last_block = blocks.last;
  // A few probes, spread over the plan's columns and its first and last
  // blocks, keep a warm read's cost flat in the number of columns. The last
  // touches the read's last byte: a compressed read's others may all be the
  // first byte of one fragment.
  const size_t n = plan.column_count;
  const std::pair<size_t, uint32_t> probes[] = {
      {0, first_block}, {n / 3, first_block}, {2 * n / 3, first_block}, {n - 1, last_block}};
  uint64_t before = Ticks();
  for (size_t i = 0; i < std::size(probes); ++i) {
    const ByteRange range =
        RangeOf(motion, plan, plan.columns()[probes[i].first], probes[i].second);
    if (range.begin == range.end) continue;
    Touch(i + 1 == std::size(probes) ? range.end - 1 : range.begin);
    const uint64_t after = Ticks();
    if (after - before > kUnmappedTouchTicks) return true;
    before = after;
  }
  return false;
}

// Calls visit(range) for every planned range, block by block, each block's
// columns in plan order; a fragment that several columns share is visited
// once per block.
template <typename Visit>
void ForEachPlannedRange(const MotionAccess& motion, const ReadPlan& plan, Visit&& visit) {
  const BlockRange blocks = BlocksHolding(plan.frames, motion.entry.block_frames);
  for (uint32_t block = blocks.first; block <= blocks.last; ++block) {
    const std::byte* previous = nullptr;
    for (const ColumnRead& read : plan.columns()) {
      const ByteRange range = RangeOf(motion, plan, read, block);
      if (range.begin == range.end || range.begin == previous) continue;
      previous = range.begin;
      visit(range);
    }
  }
}

// Every planned range in file order, neighbours less than a page apart merged
// into one run.
void MergedRanges(const MotionAccess& motion, const ReadPlan& plan,
                  std::vector<ByteRange>* ranges) {
  ranges->clear();
  ForEachPlannedRange(motion, plan, [&](const ByteRange& range) { ranges->push_back(range); });
  std::sort(ranges->begin(), ranges->end(),
            [](const ByteRange& a, const ByteRange& b) { return a.begin < b.begin; });
  size_t runs = 0;
  for (const ByteRange& range : *ranges) {
    if (runs > 0 && range.begin - (*ranges)[runs - 1].end < std::ptrdiff_t(kPage)) {
      (*ranges)[runs - 1].end = std::max((*ranges)[runs - 1].end, range.end);
    } else {
      (*ranges)[runs++] = range;
    }
  }
  ranges->resize(runs);
}

void WillNeed(const std::byte* begin, const std::byte* end) {
  const uintptr_t start = reinterpret_cast<uintptr_t>(begin) / kPage * kPage;
  ::madvise(reinterpret_cast<void*>(start), reinterpret_cast<uintptr_t>(end) - start,
            MADV_WILLNEED);
}

// Reads extent bytes [0, `length`) of scratch.motion from the mapped file into
// the thread's staging buffer and points the motion and the plan's columns at
// that copy. False (nothing changed) if the buffer or the read failed.
bool Stage(const MappedFile& map, uint64_t length, ReadScratch& scratch) {
  MotionAccess& motion = scratch.motion;
  if (!map.file().is_open()) return false;
  // The copy keeps the extent's offset within its page, so every chunk keeps
  // the alignment it has in the map (spec 2, "Why 64-byte alignment").
  const size_t phase = motion.entry.extent_offset % kPage;
  StagingBuffer& staging = ThreadStaging();
  std::byte* buffer = staging.Reserve(phase + length);
  if (buffer == nullptr) return false;
  // The read announced in pieces first: each becomes its own disk request,
  // all in flight together, and the pread then waits on them. One pread of
  // the whole becomes a single request (the device takes up to 4 MiB), served
  // alone: 1.4x slower for a 2 MiB motion on this project's disk
  // (bench/REPORT.md, "Cold reads, session 8").
  const int fd = map.file().fd();
  for (uint64_t done = 0; length > kReadPieceBytes && done < length; done += kReadPieceBytes) {
    ::posix_fadvise(fd, off_t(motion.entry.extent_offset + done),
                    off_t(std::min(kReadPieceBytes, length - done)), POSIX_FADV_WILLNEED);
  }
  Result<size_t> read = map.file().ReadUpTo(motion.entry.extent_offset, buffer + phase, length);
  if (!read.ok() || *read != length) {
    staging.Trim();
    return false;
  }
  const std::byte* staged = buffer + phase;
  // A compressed column has no chunk in the map (its base is null): it is
  // found through the fragment table, which moves with the extent.
  for (ColumnRead& column : scratch.plan.columns()) {
    if (column.ref.base != nullptr) column.ref.base = staged + (column.ref.base - motion.extent);
  }
  motion.extent = staged;
  return true;
}

}  // namespace

void PrepareColdRead(const MappedFile& map, ReadScratch& scratch) {
  const MotionAccess& motion = scratch.motion;
  const ReadPlan& plan = scratch.plan;
  // Data of a few pages faults in in as few reads as staging would take, and
  // the probes' clock reads would be a large part of a small Get's cost.
  if (motion.entry.data_length <= kUnprobedDataBytes) return;
  ThreadStaging().Trim();
  if (!PlanUnmapped(motion, plan)) return;
  // Staged: the extent from its first byte (header, table, data) up to the
  // last planned one, when the planned bytes, header and table are at least
  // half of it; a few frames of every column of a long motion are not.
  const std::byte* last = motion.data();
  uint64_t wanted = static_cast<uint64_t>(motion.data() - motion.extent);
  ForEachPlannedRange(motion, plan, [&](const ByteRange& range) {
    last = std::max(last, range.end);
    wanted += static_cast<uint64_t>(range.end - range.begin);
  });
  const uint64_t length = static_cast<uint64_t>(last - motion.extent);
  if (length <= kMostStagedBytes && 2 * wanted >= length && Stage(map, length, scratch)) return;
  std::vector<ByteRange>& runs = scratch.ranges;
  MergedRanges(motion, plan, &runs);
  for (const ByteRange& run : runs) WillNeed(run.begin, run.end);
}

Status FetchPlannedRead(const MotionAccess& motion, ReadScratch& scratch, RemoteFile& remote) {
  const ReadPlan& plan = scratch.plan;
  const BlockRange blocks = BlocksHolding(plan.frames, motion.entry.block_frames);
  std::vector<RemoteFile::Range> ranges;
  for (uint32_t block = blocks.first; block <= blocks.last; ++block) {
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
