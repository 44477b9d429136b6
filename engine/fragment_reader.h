// Materializing reads of a stored motion (Database::Get): any frame range and
// joint subset into caller-owned buffers, frame-major or joint-major, touching
// only the chunks (or, compressed, the fragments) that hold them. Internal to
// engine/.
//
// With verification, every checksum unit read (a whole chunk, or in format
// version 2 a 256-frame stripe of it) is checked while it is copied (one pass
// over the bytes), the header region before anything
// is read, and every compressed fragment before it is decompressed. On any
// error the output buffers are overwritten with NaN, so no number from a
// damaged chunk survives in them.
//
// Thread safety: reentrant; per-thread scratch (thread_local) is reused, so a
// steady stream of reads allocates nothing.
#pragma once

#include "engine/motion_access.h"
#include "mocapdb/database.h"

namespace mocapdb::internal {

Status ReadPoses(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out);

// Verifies every chunk or fragment of a motion (for Check); appends problems.
Status VerifyMotionData(const MotionAccess& motion, std::vector<std::string>* problems);

}  // namespace mocapdb::internal
