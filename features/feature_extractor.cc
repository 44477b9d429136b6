#include "mocapdb/feature_extractor.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mocapdb/sample.h"
#include "motion/eigen_conversions.h"
#include "motion/kinematics.h"

namespace mocapdb {
namespace {

// The joints the features need: every role's joint (and, in the chain, their ancestors).
std::vector<uint32_t> RoleJoints(const FeatureBinding& binding) {
  std::vector<uint32_t> joints;
  for (const auto& [role, joint] : binding.joints) joints.push_back(joint);
  return joints;
}

// World positions of the chain's joints for every frame: out[f * size + slot],
// by the shared forward kinematics (motion/kinematics.h).
void ChainPositions(const Motion& motion, const KinematicChain& chain,
                    std::vector<Eigen::Vector3f>* out) {
  const size_t size = chain.size();
  out->resize(size_t{motion.frame_count} * size);
  std::vector<Quat> local(size), rotations(size);
  std::vector<Vec3> positions(size);
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    for (size_t s = 0; s < size; ++s) local[s] = motion.rotation(f, chain.joints()[s]);
    const std::span<const Vec3> translations(
        motion.translations.data() + size_t{f} * motion.translated_count(),
        motion.translated_count());
    chain.Pose(local, translations, positions, rotations);
    for (size_t s = 0; s < size; ++s) (*out)[size_t{f} * size + s] = ToEigen(positions[s]);
  }
}

// The facing F of section 3 on the ground, as (x, z).
Eigen::Vector2f Facing(const Eigen::Vector3f& left_upleg, const Eigen::Vector3f& right_upleg) {
  Eigen::Vector3f a = left_upleg - right_upleg;
  Eigen::Vector2f forward(-a.z(), a.x());
  float length = forward.norm();
  if (length < 1e-6f) return {0.0f, 1.0f};
  return forward / length;
}

struct SampledFeature {
  FeatureQuantity quantity;
  int32_t slot;    // chain slot of the role's joint; -1 for a direction
  int64_t offset;  // frames
};

}  // namespace

Result<MotionFeatures> ExtractFeatures(const FeatureSchema& schema, const FeatureBinding& binding,
                                       const Motion& motion, std::string_view name) {
  if (!(motion.frame_time > 0.0) || !std::isfinite(motion.frame_time)) {
    return Status::InvalidArgument(std::string(name) + ": frame time " +
                                   std::to_string(motion.frame_time) +
                                   " s is not positive; features need time offsets in frames");
  }
  const Skeleton& skeleton = *motion.skeleton;
  const std::vector<uint32_t> role_joints = RoleJoints(binding);
  const KinematicChain chain(skeleton, role_joints);
  std::vector<Eigen::Vector3f> positions;
  ChainPositions(motion, chain, &positions);
  const size_t stride = chain.size();

  std::vector<SampledFeature> sampled;
  for (const FeatureSpec& spec : schema.features()) {
    double frames = std::round(spec.offset_seconds / NominalFrameTime(motion.frame_time));
    // Offsets beyond any motion's length make every frame incomplete.
    frames = std::clamp(frames, -double{1ll << 40}, double{1ll << 40});
    int32_t slot = spec.role.empty() ? -1 : chain.SlotOf(binding.joint(spec.role));
    sampled.push_back({spec.quantity, slot, static_cast<int64_t>(frames)});
  }
  const int32_t hips = chain.SlotOf(binding.joint(kHipsRole));
  const int32_t left = chain.SlotOf(binding.joint(kLeftUplegRole));
  const int32_t right = chain.SlotOf(binding.joint(kRightUplegRole));

  MotionFeatures out;
  out.dimensions = schema.dimensions();
  out.frame_count = motion.frame_count;
  out.frame_time = motion.frame_time;
  out.values.assign(size_t{out.frame_count} * out.dimensions,
                    std::numeric_limits<float>::quiet_NaN());
  out.flags.assign(out.frame_count, 0);
  out.stats.assign(out.dimensions, {});
  out.first_complete = out.frame_count;
  const int64_t n = motion.frame_count;
  const float inverse_dt = static_cast<float>(1.0 / motion.frame_time);
  auto at = [&](int64_t frame, int32_t slot) -> const Eigen::Vector3f& {
    return positions[static_cast<size_t>(frame) * stride + slot];
  };

  for (int64_t f = 0; f < n; ++f) {
    bool complete = true;
    for (const SampledFeature& s : sampled) {
      int64_t g = f + s.offset;
      if (g < 0 || g >= n || (s.quantity == FeatureQuantity::kVelocity && n < 2)) complete = false;
    }
    if (!complete) continue;
    const Eigen::Vector3f& root = at(f, hips);
    const Eigen::Vector2f forward = Facing(at(f, left), at(f, right));
    const Eigen::Vector2f leftward(forward.y(), -forward.x());
    // Ground (x, z) of a point or vector in f's frame: (dot with L, dot with F).
    auto ground = [&](float x, float z) {
      return Eigen::Vector2f(x * leftward.x() + z * leftward.y(),
                             x * forward.x() + z * forward.y());
    };
    float* row = out.values.data() + static_cast<size_t>(f) * out.dimensions;
    for (const SampledFeature& s : sampled) {
      int64_t g = f + s.offset;
      switch (s.quantity) {
        case FeatureQuantity::kPosition:
        case FeatureQuantity::kTrajectory: {
          const Eigen::Vector3f& p = at(g, s.slot);
          Eigen::Vector2f xz = ground(p.x() - root.x(), p.z() - root.z());
          *row++ = xz.x();
          if (s.quantity == FeatureQuantity::kPosition) *row++ = p.y();
          *row++ = xz.y();
          break;
        }
        case FeatureQuantity::kVelocity: {
          int64_t from = g == 0 ? 0 : g - 1;
          int64_t to = g == 0 ? 1 : g;
          Eigen::Vector3f v = (at(to, s.slot) - at(from, s.slot)) * inverse_dt;
          Eigen::Vector2f xz = ground(v.x(), v.z());
          *row++ = xz.x();
          *row++ = v.y();
          *row++ = xz.y();
          break;
        }
        case FeatureQuantity::kDirection: {
          Eigen::Vector2f d = Facing(at(g, left), at(g, right));
          Eigen::Vector2f xz = ground(d.x(), d.y());
          *row++ = xz.x();
          *row++ = xz.y();
          break;
        }
      }
    }
    out.flags[f] = 1;
    if (out.complete_count == 0) out.first_complete = static_cast<uint32_t>(f);
    ++out.complete_count;
    const float* values = out.values.data() + static_cast<size_t>(f) * out.dimensions;
    for (uint32_t d = 0; d < out.dimensions; ++d) {
      DimensionStats& st = out.stats[d];
      double delta = values[d] - st.mean;
      st.mean += delta / out.complete_count;
      st.m2 += delta * (values[d] - st.mean);
    }
  }
  return out;
}

Result<MotionFeatures> ExtractFeatures(const FeatureSchema& schema, const Motion& motion,
                                       std::string_view name) {
  MOCAPDB_ASSIGN_OR_RETURN(FeatureBinding binding, schema.Bind(*motion.skeleton, name));
  return ExtractFeatures(schema, binding, motion, name);
}

}  // namespace mocapdb
