#include "interchange/units.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "motion/kinematics.h"

namespace mocapdb::interchange {
namespace {

struct NamedUnit {
  std::string_view name;
  double metres;
};

// CMU's ASF lengths are inches times 0.45 (its `:units length 0.45`).
constexpr NamedUnit kUnits[] = {{"m", 1.0},     {"cm", 0.01},   {"mm", 0.001},
                                {"in", 0.0254}, {"ft", 0.3048}, {"cmu", 0.0254 / 0.45}};

// The unit a rest-pose height H implies, or nullptr: only ranges no other
// unit's human height falls into (spec/interchange.md 2).
const NamedUnit* DetectedUnit(double height) {
  if (height >= 0.5 && height <= 2.5) return &kUnits[0];
  if (height >= 50 && height <= 250) return &kUnits[1];
  if (height >= 500 && height <= 2500) return &kUnits[2];
  return nullptr;
}

std::string UnitNames() {
  std::string names;
  for (const NamedUnit& unit : kUnits) {
    if (!names.empty()) names += ", ";
    names += unit.name;
  }
  return names;
}

}  // namespace

Motion RestPose(const Motion& motion, uint32_t frame) {
  Motion rest;
  rest.skeleton = motion.skeleton;
  rest.frame_time = motion.frame_time;
  rest.frame_count = 1;
  rest.rotations.assign(motion.joint_count(), Quat::Identity());
  if (frame < motion.frame_count) {
    const auto first = motion.translations.begin() + size_t{frame} * motion.translated_count();
    rest.translations.assign(first, first + motion.translated_count());
  } else {
    rest.translations.assign(motion.translated_count(), Vec3{});
  }
  return rest;
}

double RestPoseHeight(const Motion& motion) {
  const Skeleton& skeleton = *motion.skeleton;
  const Motion rest = RestPose(motion, motion.frame_count);  // no such frame: channels 0
  std::vector<Vec3> positions(skeleton.joint_count()), sites(skeleton.end_sites().size());
  std::vector<Quat> rotations(skeleton.joint_count());
  GlobalPose(rest, 0, positions, rotations);
  EndSitePositions(skeleton, positions, rotations, sites);
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const std::vector<Vec3>* points : {&positions, &sites}) {
    for (const Vec3& p : *points) {
      low = std::min(low, double{p.y});
      high = std::max(high, double{p.y});
    }
  }
  return high - low;
}

Result<AppliedUnit> ResolveUnit(const Motion& motion, MotionFileFormat format,
                                const MotionFileOptions& options, std::string_view source) {
  const bool stated = options.scale != 0.0 || !options.unit.empty();
  if (format == MotionFileFormat::kBvh && stated) {
    return Status::InvalidArgument(std::string(source) +
                                   ": BVH is written in the source's units; --unit and --scale "
                                   "are for gltf, glb, npz and csv");
  }
  if (options.scale != 0.0 && !options.unit.empty()) {
    return Status::InvalidArgument("--unit and --scale exclude each other");
  }
  if (options.scale != 0.0) {
    if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
      return Status::InvalidArgument("--scale must be a positive finite number of metres per unit");
    }
    return AppliedUnit{options.scale, "scale", 1.0};
  }
  if (!options.unit.empty()) {
    for (const NamedUnit& unit : kUnits) {
      if (unit.name == options.unit) return AppliedUnit{unit.metres, std::string(unit.name), 1.0};
    }
    return Status::InvalidArgument("--unit '" + options.unit + "' is not one of " + UnitNames());
  }
  const double height = RestPoseHeight(motion);
  const NamedUnit* detected = DetectedUnit(height);
  if (format == MotionFileFormat::kGltf || format == MotionFileFormat::kGlb) {
    if (detected == nullptr) {
      return Status::InvalidArgument(
          std::string(source) + ": cannot tell the unit: the rest pose is " +
          std::to_string(height) +
          " units tall (detected: 0.5-2.5 m, 50-250 cm, 500-2500 mm); give --unit (" + UnitNames() +
          ") or --scale METRES_PER_UNIT");
    }
    return AppliedUnit{detected->metres, std::string(detected->name), 1.0};
  }
  if (detected == nullptr) {
    return AppliedUnit{1.0, "", std::numeric_limits<double>::quiet_NaN()};
  }
  return AppliedUnit{1.0, std::string(detected->name), detected->metres};
}

}  // namespace mocapdb::interchange
