#include "engine/fragment_reader.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/compression.h"
#include "engine/motion_geometry.h"
#include "engine/row_scatter.h"
#include "format/checksum.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// Frames per tile of the frame-major verify-and-copy loop: a multiple of 16
// frames keeps every tile a whole number of 64-byte checksum stripes for
// Quats (16 B) and Vec3s (12 B), so the streams advance in place; 256 frames
// (4 KiB per column) measured best for 38 joints: smaller tiles pay the
// per-call cost of the streams, larger ones spill the output rows from L2.
constexpr uint32_t kTileFrames = 256;

// One output column: where column `column` goes.
struct Job {
  uint32_t column = 0;
  uint32_t element_bytes = 16;
  std::byte* destination = nullptr;  // element of frame request.frames.begin
  size_t destination_stride = 0;     // bytes between consecutive frames
  ColumnRef ref;
};

struct Scratch {
  std::vector<Job> jobs;
  std::vector<ChecksumStream> streams;
  std::vector<std::byte> fragment;
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

void CopyFrames(const std::byte* source, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride) {
  if (count == 0) return;
  if (stride == element_bytes) {
    std::memcpy(destination, source, size_t{count} * element_bytes);
  } else if (element_bytes == 16) {
    for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, source + i * 16, 16);
  } else {
    for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, source + i * 12, 12);
  }
}

template <size_t kBytes>
void FillFramesOf(const std::byte* value, uint32_t count, std::byte* destination, size_t stride) {
  std::byte element[kBytes];
  std::memcpy(element, value, kBytes);
  for (uint32_t i = 0; i < count; ++i) std::memcpy(destination + i * stride, element, kBytes);
}

void FillFrames(const std::byte* value, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride) {
  if (element_bytes == 16) {
    FillFramesOf<16>(value, count, destination, stride);
  } else {
    FillFramesOf<12>(value, count, destination, stride);
  }
}

void Poison(const PoseBuffer& out) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  std::fill(out.rotations.begin(), out.rotations.end(), Quat{kNan, kNan, kNan, kNan});
  std::fill(out.root_positions.begin(), out.root_positions.end(), Vec3{kNan, kNan, kNan});
  std::fill(out.translations.begin(), out.translations.end(), Vec3{kNan, kNan, kNan});
}

Status CheckRequest(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out) {
  const ff::MotionEntry& e = motion.entry;
  auto what = [&] { return *motion.path + ": motion '" + std::string(motion.key) + "': "; };
  if (request.frames.begin > request.frames.end || request.frames.end > e.frame_count) {
    return Status::InvalidArgument(what() + "frames " + std::to_string(request.frames.begin) + ":" +
                                   std::to_string(request.frames.end) + " outside its " +
                                   std::to_string(e.frame_count) + " frames");
  }
  for (uint32_t joint : request.joints) {
    if (joint >= e.joint_count) {
      return Status::InvalidArgument(what() + "joint " + std::to_string(joint) + " of " +
                                     std::to_string(e.joint_count));
    }
  }
  size_t frames = request.frames.size();
  size_t joints = request.joints.empty() ? e.joint_count : request.joints.size();
  if ((!out.rotations.empty() && out.rotations.size() != frames * joints) ||
      (!out.root_positions.empty() && out.root_positions.size() != frames) ||
      (!out.translations.empty() && out.translations.size() != frames * e.translated_count)) {
    return Status::InvalidArgument(what() + "an output buffer has the wrong size (rotations " +
                                   std::to_string(frames * joints) + ", root positions " +
                                   std::to_string(frames) + ", translations " +
                                   std::to_string(frames * e.translated_count) + " wanted)");
  }
  return Status::Ok();
}

// Fills scratch.jobs with one job per output column; constant columns are
// written right away and left out.
Status PlanJobs(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out,
                std::vector<Job>* jobs) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t frames = request.frames.size();
  jobs->clear();
  auto add = [&](uint32_t column, std::byte* destination, size_t stride) -> Status {
    MOCAPDB_ASSIGN_OR_RETURN(ColumnRef ref, ResolveColumn(motion, column));
    if (ref.constant) {
      FillFrames(ref.base, frames, ref.element_bytes, destination, stride);
      return Status::Ok();
    }
    jobs->push_back(Job{column, ref.element_bytes, destination, stride, ref});
    return Status::Ok();
  };
  if (!out.rotations.empty()) {
    size_t joints = request.joints.empty() ? e.joint_count : request.joints.size();
    auto* base = reinterpret_cast<std::byte*>(out.rotations.data());
    bool frame_major = request.order == PoseOrder::kFrameMajor;
    for (size_t i = 0; i < joints; ++i) {
      uint32_t joint = request.joints.empty() ? static_cast<uint32_t>(i) : request.joints[i];
      std::byte* destination = base + (frame_major ? i : i * frames) * sizeof(Quat);
      MOCAPDB_RETURN_IF_ERROR(
          add(joint, destination, frame_major ? joints * sizeof(Quat) : sizeof(Quat)));
    }
  }
  if (!out.root_positions.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.root_positions.data());
    if ((e.flags & ff::kFlagRootTranslated) != 0) {
      MOCAPDB_RETURN_IF_ERROR(add(e.joint_count, base, sizeof(Vec3)));
    } else {
      std::fill(out.root_positions.begin(), out.root_positions.end(), Vec3{});
    }
  }
  if (!out.translations.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.translations.data());
    for (uint32_t slot = 0; slot < e.translated_count; ++slot) {
      MOCAPDB_RETURN_IF_ERROR(
          add(e.joint_count + slot, base + slot * sizeof(Vec3), e.translated_count * sizeof(Vec3)));
    }
  }
  return Status::Ok();
}

uint64_t StoredUnitChecksum(const MotionAccess& motion, const ChecksumUnits& units,
                            uint32_t ordinal, uint32_t block, uint32_t unit) {
  uint64_t value;
  std::memcpy(
      &value,
      motion.table() +
          ChecksumUnitIndex(units, ordinal, motion.entry.block_count, block, unit) * sizeof(value),
      sizeof(value));
  return value;
}

Status UnitMismatch(const MotionAccess& motion, uint32_t column, const ColumnRef& ref,
                    uint32_t block, const ChecksumUnits& units, uint32_t unit) {
  uint32_t lo, hi;
  ChecksumUnitFrames(units, unit, BlockValidFrames(motion.entry, block), &lo, &hi);
  const std::byte* at =
      ref.base + uint64_t{block} * ref.block_stride + uint64_t{lo} * ref.element_bytes;
  std::string where = "column " + std::to_string(column) + " block " + std::to_string(block);
  if (units.striped) {
    const uint64_t first = uint64_t{block} * motion.entry.block_frames;
    where += " frames " + std::to_string(first + lo) + ":" + std::to_string(first + hi);
  }
  return Status::Corruption(motion.Where(motion.FileOffset(at), where) + "checksum mismatch");
}

// Two rotation columns whose frame-major rows sit side by side: they are
// moved together (row_scatter.h).
bool AdjacentQuatRows(const Job& a, const Job& b) {
  return a.element_bytes == 16 && b.element_bytes == 16 &&
         a.destination_stride == b.destination_stride && a.destination_stride != 16 &&
         b.destination == a.destination + 16;
}

// Checksums (when verifying) and copies frames [lo, hi) of one chunk for one
// job, `copy_lo`..`copy_hi` of them into the output; one pass over the bytes.
void StreamChunkPart(const Job& job, const std::byte* chunk, uint32_t lo, uint32_t hi,
                     uint32_t copy_lo, uint32_t copy_hi, std::byte* block_destination,
                     ChecksumStream* stream) {
  const uint32_t a = std::max(lo, copy_lo);
  const uint32_t b = std::min(hi, copy_hi);
  const std::byte* source = chunk + size_t{lo} * job.element_bytes;
  const size_t bytes = size_t{hi - lo} * job.element_bytes;
  std::byte* destination = block_destination + size_t{a} * job.destination_stride;
  if (stream != nullptr && a == lo && b == hi) {
    if (job.destination_stride == job.element_bytes) {
      stream->UpdateAndCopy(source, bytes, destination);
      return;
    }
    if (job.element_bytes == 16) {
      stream->UpdateAndScatter16(source, bytes, destination, job.destination_stride);
      return;
    }
  }
  if (stream != nullptr) stream->Update(source, bytes);
  if (a < b) {
    CopyFrames(chunk + size_t{a} * job.element_bytes, b - a, job.element_bytes, destination,
               job.destination_stride);
  }
}

// Copies frames [lo, hi) of one block for every job (only those inside
// [copy_lo, copy_hi) reach the output), feeding each job's stream when
// verifying. Jobs with a contiguous destination (joint-major output) stream
// their span at once; strided ones (frame-major) go tile by tile across all
// jobs so that the output rows being filled stay in cache, two adjacent
// rotation columns at a time.
void CopyBlockSpan(std::vector<Job>& jobs, ChecksumStream* streams, uint32_t block,
                   std::ptrdiff_t first_offset, uint32_t lo, uint32_t hi, uint32_t copy_lo,
                   uint32_t copy_hi) {
  auto stream_of = [&](size_t i) { return streams != nullptr ? &streams[i] : nullptr; };
  // Frame `first` of this block would land at job.destination + first_offset *
  // stride (it may lie before the buffer when the range starts inside the
  // block; only frames >= copy_lo are written).
  auto block_destination = [&](const Job& job) {
    return job.destination + first_offset * std::ptrdiff_t(job.destination_stride);
  };
  bool strided = false;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    if (job.destination_stride != job.element_bytes) {
      strided = true;
      continue;
    }
    StreamChunkPart(job, job.ref.base + uint64_t{block} * job.ref.block_stride, lo, hi, copy_lo,
                    copy_hi, block_destination(job), stream_of(i));
  }
  for (uint32_t tile = lo; strided && tile < hi; tile += kTileFrames) {
    const uint32_t tile_end = std::min(hi, tile + kTileFrames);
    for (size_t i = 0; i < jobs.size();) {
      const Job& job = jobs[i];
      if (job.destination_stride == job.element_bytes) {
        ++i;
        continue;
      }
      const std::byte* chunk = job.ref.base + uint64_t{block} * job.ref.block_stride;
      std::byte* destination = block_destination(job);
      if (i + 1 < jobs.size() && AdjacentQuatRows(job, jobs[i + 1])) {
        const Job& next = jobs[i + 1];
        const std::byte* next_chunk = next.ref.base + uint64_t{block} * next.ref.block_stride;
        const uint32_t a = std::max(tile, copy_lo);
        const uint32_t b = std::min(tile_end, copy_hi);
        const size_t bytes = size_t{tile_end - tile} * 16;
        if (streams != nullptr && a == tile && b == tile_end) {
          streams[i].UpdatePairAndInterleave16(
              streams[i + 1], chunk + size_t{tile} * 16, next_chunk + size_t{tile} * 16, bytes,
              destination + size_t{tile} * job.destination_stride, job.destination_stride);
        } else {
          if (streams != nullptr) {
            streams[i].Update(chunk + size_t{tile} * 16, bytes);
            streams[i + 1].Update(next_chunk + size_t{tile} * 16, bytes);
          }
          if (a < b) {
            ScatterColumnPair16(chunk + size_t{a} * 16, next_chunk + size_t{a} * 16, b - a,
                                destination + size_t{a} * job.destination_stride,
                                job.destination_stride);
          }
        }
        i += 2;
        continue;
      }
      StreamChunkPart(job, chunk, tile, tile_end, copy_lo, copy_hi, destination, stream_of(i));
      ++i;
    }
  }
}

// Uncompressed: block by block; when verifying, checksum unit by unit (the
// whole chunk, or the 256-frame stripes that hold the requested frames), each
// unit checked as soon as it has been copied.
Status ReadUncompressed(const MotionAccess& motion, const GetRequest& request, Scratch& scratch) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t begin = request.frames.begin;
  const uint32_t end = request.frames.end;
  const uint32_t p = e.block_frames;
  const bool verify = request.verify_checksums;
  const ChecksumUnits units = ChecksumUnitsOf(e.flags, p);
  std::vector<Job>& jobs = scratch.jobs;
  if (verify && scratch.streams.size() < jobs.size()) scratch.streams.resize(jobs.size());
  for (uint32_t block = begin / p; block <= (end - 1) / p; ++block) {
    const uint32_t first = block * p;
    const uint32_t valid = BlockValidFrames(e, block);
    const uint32_t copy_lo = std::max(begin, first) - first;
    const uint32_t copy_hi = std::min(end, first + valid) - first;
    const std::ptrdiff_t first_offset = std::ptrdiff_t{first} - std::ptrdiff_t{begin};
    if (!verify) {
      CopyBlockSpan(jobs, nullptr, block, first_offset, copy_lo, copy_hi, copy_lo, copy_hi);
      continue;
    }
    // Verifying reads whole units; only the requested frames are copied.
    for (uint32_t unit = copy_lo / units.frames; unit <= (copy_hi - 1) / units.frames; ++unit) {
      uint32_t lo, hi;
      ChecksumUnitFrames(units, unit, valid, &lo, &hi);
      for (size_t i = 0; i < jobs.size(); ++i) {
        scratch.streams[i].Reset(ChecksumUnitSeed(units, jobs[i].column, block, unit));
      }
      CopyBlockSpan(jobs, scratch.streams.data(), block, first_offset, lo, hi, copy_lo, copy_hi);
      for (size_t i = 0; i < jobs.size(); ++i) {
        if (scratch.streams[i].Finish() !=
            StoredUnitChecksum(motion, units, jobs[i].ref.ordinal, block, unit)) {
          return UnitMismatch(motion, jobs[i].column, jobs[i].ref, block, units, unit);
        }
      }
    }
  }
  return Status::Ok();
}

struct VaryingCounts {
  uint32_t quats = 0;
  uint32_t vecs = 0;
};

VaryingCounts CountVarying(const MotionAccess& motion) {
  VaryingCounts counts;
  for (uint32_t c = 0; c < motion.columns(); ++c) {
    ff::ColumnDesc desc;
    std::memcpy(&desc, motion.extent + uint64_t{c} * sizeof(desc), sizeof(desc));
    if ((desc.ordinal & ff::kConstantColumnBit) != 0) continue;
    (c < motion.entry.joint_count ? counts.quats : counts.vecs)++;
  }
  return counts;
}

bool JointVarying(const MotionAccess& motion, uint32_t joint) {
  ff::ColumnDesc desc;
  std::memcpy(&desc, motion.extent + uint64_t{joint} * sizeof(desc), sizeof(desc));
  return (desc.ordinal & ff::kConstantColumnBit) == 0;
}

// Loads fragment `index` (of joint `joint`) into `raw`, checked and decompressed.
Status LoadFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                    const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw) {
  const ff::MotionEntry& e = motion.entry;
  ff::FragmentDesc desc;
  const std::byte* at = motion.table() + uint64_t{index} * sizeof(desc);
  std::memcpy(&desc, at, sizeof(desc));
  std::string where = motion.Where(motion.FileOffset(at), "fragment " + std::to_string(index));
  FragmentShape shape = ShapeOfFragment(motion.mode(), e.block_frames, joint,
                                        JointVarying(motion, joint), counts.quats, counts.vecs);
  if (e.block_count == 0) shape = FragmentShape{e.block_frames, 0, 0};
  if (shape.raw_size() > ff::kMaxRawFragmentBytes || desc.raw_length != shape.raw_size()) {
    return Status::Corruption(where + "its size " + std::to_string(desc.raw_length) +
                              " does not follow from the layout");
  }
  if (desc.offset > e.data_length || desc.stored_length > e.data_length - desc.offset) {
    return Status::Corruption(where + "compressed bytes outside the data region");
  }
  std::span<const std::byte> stored(motion.data() + desc.offset, desc.stored_length);
  if (verify && Checksum64(stored.data(), stored.size(),
                           ff::FragmentSeed(index, desc.raw_length)) != desc.checksum) {
    return Status::Corruption(where + "checksum mismatch");
  }
  raw->resize(desc.raw_length);
  if (desc.raw_length == 0) return Status::Ok();
  return DecompressFragment(stored, shape, *raw, where);
}

Status ReadCompressed(const MotionAccess& motion, const GetRequest& request, Scratch& scratch) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t begin = request.frames.begin;
  const uint32_t end = request.frames.end;
  const uint32_t p = e.block_frames;
  const AccessMode mode = motion.mode();
  std::vector<Job>& jobs = scratch.jobs;
  auto joint_of = [&](const Job& job) { return job.column < e.joint_count ? job.column : 0u; };
  if (JointFragments(mode)) {
    std::stable_sort(jobs.begin(), jobs.end(),
                     [&](const Job& a, const Job& b) { return joint_of(a) < joint_of(b); });
  }
  VaryingCounts counts = CountVarying(motion);
  for (uint32_t block = begin / p; block <= (end - 1) / p; ++block) {
    const uint32_t first = block * p;
    const uint32_t copy_lo = std::max(begin, first) - first;
    const uint32_t copy_hi = std::min(end, first + BlockValidFrames(e, block)) - first;
    uint64_t loaded = UINT64_MAX;
    for (const Job& job : jobs) {
      uint32_t joint = JointFragments(mode) ? joint_of(job) : 0;
      uint32_t fragment = FragmentOf(mode, job.column, e.joint_count, block, e.block_count);
      if (fragment != loaded) {
        MOCAPDB_RETURN_IF_ERROR(LoadFragment(motion, fragment, joint, counts,
                                             request.verify_checksums, &scratch.fragment));
        loaded = fragment;
      }
      uint64_t chunk_bytes = job.element_bytes == 16 ? QuatChunkBytes(p) : VecChunkBytes(p);
      if (job.ref.offset > scratch.fragment.size() ||
          scratch.fragment.size() - job.ref.offset < chunk_bytes) {
        return Status::Corruption(
            motion.Where(e.extent_offset + uint64_t{job.column} * sizeof(ff::ColumnDesc),
                         "column " + std::to_string(job.column)) +
            "chunk outside its fragment");
      }
      const std::byte* chunk = scratch.fragment.data() + job.ref.offset;
      CopyFrames(chunk + size_t{copy_lo} * job.element_bytes, copy_hi - copy_lo, job.element_bytes,
                 job.destination + size_t{first + copy_lo - begin} * job.destination_stride,
                 job.destination_stride);
    }
  }
  if (scratch.fragment.capacity() > (uint64_t{64} << 20))
    std::vector<std::byte>().swap(scratch.fragment);
  return Status::Ok();
}

Status VerifyHeader(const MotionAccess& motion) {
  if (Checksum64(motion.extent, motion.entry.table_offset, ChecksumSeed::kHeader) !=
      motion.entry.header_checksum) {
    return Status::Corruption(motion.Where(motion.entry.extent_offset, "header") +
                              "checksum mismatch");
  }
  return Status::Ok();
}

}  // namespace

Status ReadPoses(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out) {
  MOCAPDB_RETURN_IF_ERROR(CheckRequest(motion, request, out));
  Status status;
  if (request.verify_checksums) status = VerifyHeader(motion);
  Scratch& scratch = ThreadScratch();
  if (status.ok()) status = PlanJobs(motion, request, out, &scratch.jobs);
  if (status.ok() && request.frames.size() > 0 && !scratch.jobs.empty()) {
    status = motion.compressed() ? ReadCompressed(motion, request, scratch)
                                 : ReadUncompressed(motion, request, scratch);
  }
  if (!status.ok()) Poison(out);
  return status;
}

Status VerifyMotionData(const MotionAccess& motion, std::vector<std::string>* problems) {
  Status first;
  auto note = [&](const Status& status) {
    if (status.ok()) return;
    if (first.ok()) first = status;
    if (problems != nullptr) problems->push_back(std::string(status.message()));
  };
  note(VerifyHeader(motion));
  if (!first.ok()) return first;
  const ff::MotionEntry& e = motion.entry;
  if (motion.compressed()) {
    VaryingCounts counts = CountVarying(motion);
    std::vector<std::byte> raw;
    for (uint32_t f = 0; f < e.fragment_count; ++f) {
      uint32_t joint = 0;
      if (motion.mode() == AccessMode::kByJoint) joint = f;
      if (motion.mode() == AccessMode::kByJointAndFrame) joint = f / e.block_count;
      note(LoadFragment(motion, f, joint, counts, true, &raw));
    }
  }
  for (uint32_t c = 0; c < motion.columns(); ++c) {
    auto ref = ResolveColumn(motion, c);
    if (!ref.ok()) {
      note(ref.status());
      continue;
    }
    if (ref->constant || motion.compressed()) continue;
    const ChecksumUnits units = ChecksumUnitsOf(e.flags, e.block_frames);
    for (uint32_t b = 0; b < e.block_count; ++b) {
      const std::byte* chunk = ref->base + uint64_t{b} * ref->block_stride;
      for (uint32_t unit = 0; unit < units.per_block; ++unit) {
        uint32_t lo, hi;
        ChecksumUnitFrames(units, unit, BlockValidFrames(e, b), &lo, &hi);
        uint64_t got =
            Checksum64(chunk + uint64_t{lo} * ref->element_bytes,
                       uint64_t{hi - lo} * ref->element_bytes, ChecksumUnitSeed(units, c, b, unit));
        if (got != StoredUnitChecksum(motion, units, ref->ordinal, b, unit)) {
          note(UnitMismatch(motion, c, *ref, b, units, unit));
        }
      }
    }
  }
  return first;
}

}  // namespace mocapdb::internal
