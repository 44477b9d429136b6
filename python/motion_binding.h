// mocapdb.Motion (a stored motion, read from the map) and mocapdb.MotionData
// (a motion in memory, as read from a BVH file).
#pragma once

#include <memory>
#include <string>

#include "mocapdb/motion.h"
#include "python/binding.h"

namespace mocapdb::python {

// A motion found in a Database. Holds the database alive, and `ref` holds the
// committed state it was found in (valid across commits and refreshes).
struct StoredMotion {
  DatabaseHandle owner;
  MotionRef ref;
  std::string key;  // owned: ref.key borrows from the map
};

// An in-memory motion, shared with every array that views its buffers.
struct MotionData {
  std::shared_ptr<const Motion> motion;
  std::vector<std::string> warnings;
};

StoredMotion FindMotion(const DatabaseHandle& owner, const std::string& key);
// Materializes frames of a stored motion (verified) as an in-memory Motion.
Motion ReadStoredMotion(const StoredMotion& motion, FrameRange frames);
// [begin, end) of a Python slice (or None: everything) over `count` frames; step must be 1.
FrameRange FramesOf(const py::object& frames, uint32_t count);

}  // namespace mocapdb::python
