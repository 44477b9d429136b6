#include "engine/fragment_reader.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "engine/chunk_read.h"
#include "engine/compression.h"
#include "engine/motion_geometry.h"
#include "engine/read_jobs.h"
#include "format/checksum.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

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

Status ReadCompressed(const MotionAccess& motion, const GetRequest& request, ReadScratch& scratch) {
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
  ReadScratch& scratch = ThreadReadScratch();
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
      const uint32_t joint = PlaceOfFragment(motion.mode(), f, e.block_count).joint;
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
