// Cold reads (spec/format.md 6.5): a materializing read knows every byte
// range it will touch before it touches one (the read plan), so when those
// bytes are not in memory it tells the kernel all of them at once
// (madvise MADV_WILLNEED on exactly those ranges: their reads are queued
// together, and the copy then waits on them) instead of letting the copy's
// page faults read them one after another. The map itself is MADV_RANDOM
// (mapped_file.cc), so a fault reads its own page and no read-around of bytes
// nobody asked for. Views are not advised: they stay a pointer into the map.
//
// Whether the bytes are in memory is told by timing four touches of planned
// bytes (the first, a third and two thirds of the way through the columns in
// the first block, the last column in the last block; a load: nanoseconds
// when mapped, a few microseconds for a minor fault, tens of microseconds or
// more for a read from the disk), so a warm read makes no system call. A read
// whose probed bytes are in memory while others are not is not advised: its
// faults read those page by page.
// Internal to engine/.
#pragma once

#include "engine/motion_access.h"
#include "engine/read_plan.h"
#include "engine/remote_file.h"

namespace mocapdb::internal {

// REQUIRES: scratch.plan made by PlanRead for `motion`, not empty.
void AdviseColdRead(const MotionAccess& motion, ReadScratch& scratch);

// For a file read by URL: fetches every byte range of the plan that is not
// cached, in one batch (spec/remote.md). REQUIRES as AdviseColdRead, and the
// motion's extent head present (Find fetched it).
Status FetchPlannedRead(const MotionAccess& motion, ReadScratch& scratch, RemoteFile& remote);

}  // namespace mocapdb::internal
