// Motion files in and out from Python: mocapdb.read / mocapdb.write,
// Motion.export / MotionData.export, and world joint positions
// (Motion.positions / MotionData.positions), over include/mocapdb/motion_files.h
// and include/mocapdb/kinematics.h.
#pragma once

#include "python/binding.h"

namespace mocapdb::python {

// Adds the functions and methods above. REQUIRES: Motion and MotionData are
// already bound (BindBvh, BindMotion).
void BindInterchange(py::module_& m);

}  // namespace mocapdb::python
