// mocapdb.Skeleton: a read-only Python view of a shared, immutable Skeleton.
#pragma once

#include <memory>

#include "mocapdb/skeleton.h"
#include "python/binding.h"

namespace mocapdb::python {

struct PySkeleton {
  std::shared_ptr<const Skeleton> skeleton;
};

// The joint indices named by `joints` (ints or joint names, in that order);
// None means every joint. IndexError / NotFoundError for a bad one.
std::vector<uint32_t> JointIndices(const Skeleton& skeleton, const py::object& joints);

}  // namespace mocapdb::python
