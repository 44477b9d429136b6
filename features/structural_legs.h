// Binding by the skeleton's structure (spec/features.md section 2.1.2): the
// hips, the two legs' uplegs and feet of a rig whose names say nothing, read
// from the bind pose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "mocapdb/skeleton.h"

namespace mocapdb {

struct StructuralLegs {
  std::optional<uint32_t> left_upleg, right_upleg, left_foot, right_foot;
  std::string failure;  // why the legs are unbound; empty when they are bound
};

// The hips by structure: down the first root's only-child chain to the first
// joint with two or more children; nullopt for an empty skeleton.
std::optional<uint32_t> StructuralHips(const Skeleton& skeleton);

// The legs below `hips`.
StructuralLegs FindStructuralLegs(const Skeleton& skeleton, uint32_t hips);

}  // namespace mocapdb
