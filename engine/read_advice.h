// Cold reads (spec/format.md 6.5): a materializing read knows every byte
// range it will touch before it touches one (the read plan), so when those
// bytes are not mapped yet it fetches them before the executor runs, instead
// of letting the copy's page faults read them one after another.
//
// Whether the bytes are mapped is told by timing four touches of planned
// bytes (the first, a third and two thirds of the way through the columns in
// the first block, the last column in the last block): a load of a mapped
// page takes nanoseconds, a page fault microseconds (15-40 us on this
// project's VMs even when the page is in the page cache), a read from the
// disk 100 us or more. A warm read makes no system call.
//
// An unmapped read whose planned bytes fill at least half of the extent up to
// its last planned byte (a whole motion, a frame range of a frame-blocked
// layout, most of a motion's frames) is **staged**: those first bytes of the
// extent are read with one pread of the mapped file into a per-thread buffer,
// and the motion and plan are pointed at that copy, so the executor runs
// unchanged on the same bytes at the same offsets within the extent (its
// messages name the same file offsets). Faulting the map instead costs a
// fault per 16 pages (fault-around), the page tables filled and, on a
// virtualized machine, the hypervisor's shadow of every new mapping; a pread
// copies from the page cache through the kernel's own map and lets the kernel
// size the disk requests (bench/REPORT.md, "Cold reads, session 8").
//
// Any other unmapped read is advised: every planned range, sorted and merged,
// is given to madvise(MADV_WILLNEED), so that its reads are queued together
// and the copy then waits on them. The map itself is MADV_RANDOM
// (mapped_file.cc), so a fault reads its own page and no read-around of bytes
// nobody asked for. Views are neither staged nor advised: they stay a pointer
// into the map. Neither changes a result; a failed or short pread leaves the
// read on the map.
// Internal to engine/.
#pragma once

#include "engine/mapped_file.h"
#include "engine/motion_access.h"
#include "engine/read_plan.h"
#include "engine/remote_file.h"

namespace mocapdb::internal {

// Probes scratch.plan's bytes and, when they are not mapped, stages or
// advises them. After it, scratch.motion and scratch.plan may point into the
// thread's staging buffer instead of `map`, valid until the thread's next
// PrepareColdRead.
// REQUIRES: scratch.plan made by PlanRead for scratch.motion, not empty;
// scratch.motion's pointers are into `map`.
void PrepareColdRead(const MappedFile& map, ReadScratch& scratch);

// For a file read by URL: fetches every byte range of the plan that is not
// cached, in one batch (spec/remote.md). REQUIRES as AdviseColdRead, and the
// motion's extent head present (Find fetched it).
Status FetchPlannedRead(const MotionAccess& motion, ReadScratch& scratch, RemoteFile& remote);

}  // namespace mocapdb::internal
