// The plan of one materializing read (Database::Get): one Job per output
// column, made from the request and the motion's column table, and the
// per-thread scratch that reads reuse. Internal to engine/ (fragment_reader.cc
// and chunk_read.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/motion_access.h"
#include "format/checksum.h"
#include "mocapdb/database.h"

namespace mocapdb::internal {

// One output column: where column `column` goes.
struct Job {
  uint32_t column = 0;
  uint32_t element_bytes = 16;
  std::byte* destination = nullptr;  // element of frame request.frames.begin
  size_t destination_stride = 0;     // bytes between consecutive frames
  ColumnRef ref;
};

struct ReadScratch {
  std::vector<Job> jobs;
  std::vector<ChecksumStream> streams;
  std::vector<std::byte> fragment;
};

// The calling thread's scratch (thread_local: a steady stream of reads
// allocates nothing).
ReadScratch& ThreadReadScratch();

// Copies `count` elements of `element_bytes` (16 or 12) from `source`
// (contiguous) to `destination`, `stride` bytes apart.
void CopyFrames(const std::byte* source, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride);

// InvalidArgument unless the frames, joints and buffer sizes fit the motion.
Status CheckRequest(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out);

// Fills *jobs with one job per output column; constant columns are written
// right away and left out. REQUIRES: CheckRequest passed.
Status PlanJobs(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out,
                std::vector<Job>* jobs);

// Overwrites every output buffer with NaN (after a failed read).
void Poison(const PoseBuffer& out);

}  // namespace mocapdb::internal
