#include "scene_import/scene_motion.h"

#include <algorithm>
#include <cmath>

#include "scene_import/animation_tracks.h"

namespace mocapdb::scene_internal {
namespace {

// Assimp's own default when a file gives no ticks per second.
constexpr double kDefaultTicksPerSecond = 25.0;

struct Pose {
  Eigen::Vector3d position;
  Eigen::Quaterniond rotation;
};

// The animation's tracks by node index (an empty track for a node without a channel).
struct Channels {
  std::vector<NodeTrack> tracks;
  std::vector<bool> animated;
};

Result<Channels> ReadChannels(const SceneContext& context, const aiAnimation& animation,
                              const std::string& label, std::vector<std::string>* warnings) {
  Channels channels;
  channels.tracks.resize(context.nodes.nodes.size());
  channels.animated.assign(context.nodes.nodes.size(), false);
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim* channel = animation.mChannels[c];
    if (channel == nullptr) continue;
    const int32_t node = context.nodes.Find(channel->mNodeName);
    if (node < 0) {
      warnings->push_back(label + ": a channel names node '" + channel->mNodeName.C_Str() +
                          "', which the scene does not have; ignored");
      continue;
    }
    MOCAPDB_ASSIGN_OR_RETURN(channels.tracks[static_cast<size_t>(node)],
                             ReadTrack(*channel, label));
    channels.animated[static_cast<size_t>(node)] = true;
  }
  return channels;
}

// Section 2: the skin's joints, or the animated nodes and what hangs below them, with a
// constant single root peeled off.
std::vector<int32_t> ChooseJoints(const SceneContext& context, const Channels& channels) {
  const size_t count = context.nodes.nodes.size();
  std::vector<bool> marked(count, false);
  if (!context.skin.empty()) {
    for (int32_t node : context.skin) marked[static_cast<size_t>(node)] = true;
    return JointsBetween(context.nodes, marked);
  }
  marked = channels.animated;
  for (;;) {
    std::vector<int32_t> joints = JointsBelow(context.nodes, marked);
    if (joints.empty()) return joints;
    const auto top = static_cast<size_t>(joints.front());
    // Every joint hangs below the first unless a later one is a root too.
    std::vector<bool> is_joint(count, false);
    for (int32_t j : joints) is_joint[static_cast<size_t>(j)] = true;
    bool single_root = true;
    for (size_t k = 1; k < joints.size() && single_root; ++k) {
      const int32_t parent = context.nodes.nodes[static_cast<size_t>(joints[k])].parent;
      single_root = parent >= 0 && is_joint[static_cast<size_t>(parent)];
    }
    const bool another_animated = std::any_of(joints.begin() + 1, joints.end(), [&](int32_t j) {
      return marked[static_cast<size_t>(j)];
    });
    if (!single_root || !another_animated || !channels.tracks[top].HoldsOneValue()) {
      return joints;
    }
    marked[top] = false;
  }
}

// The rotation of a world transform with its scale divided out; false for a mirror or a
// singular matrix. *sheared when the scale is not uniform (beyond float32 noise).
bool RotationOf(const Eigen::Matrix3d& linear, Eigen::Quaterniond* rotation, bool* sheared) {
  const double determinant = linear.determinant();
  if (!(determinant > 0) || !std::isfinite(determinant)) return false;
  const double scale = std::cbrt(determinant);
  const Eigen::Matrix3d gram = linear.transpose() * linear / (scale * scale);
  const double deviation = (gram - Eigen::Matrix3d::Identity()).norm();
  if (deviation <= 1e-6) {
    *rotation = Eigen::Quaterniond(linear / scale);
  } else {
    Eigen::Matrix3d polar, scaling;
    Eigen::Affine3d(linear).computeRotationScaling(&polar, &scaling);
    *rotation = Eigen::Quaterniond(polar);
    if (deviation > 1e-4) *sheared = true;
  }
  rotation->normalize();
  return true;
}

class WorldResolver {
 public:
  WorldResolver(const SceneContext& context, const Channels& channels,
                const std::vector<int32_t>& joints)
      : context_(context), channels_(channels), world_(context.nodes.nodes.size()) {
    // Only the joints and their ancestors are ever needed.
    needed_.assign(context.nodes.nodes.size(), false);
    for (int32_t j : joints) {
      for (int32_t n = j; n >= 0 && !needed_[static_cast<size_t>(n)];
           n = context.nodes.nodes[static_cast<size_t>(n)].parent) {
        needed_[static_cast<size_t>(n)] = true;
      }
    }
    rest_.reserve(context.nodes.nodes.size());
    for (const SceneNode& node : context.nodes.nodes) {
      rest_.push_back(MakeRest(node.node->mTransformation));
    }
  }

  // World transforms of every needed node at `time` (the rest pose without animation).
  void Resolve(const double* time) {
    for (size_t i = 0; i < world_.size(); ++i) {
      if (!needed_[i]) continue;
      const Eigen::Affine3d local = time == nullptr
                                        ? rest_[i].matrix
                                        : LocalTransformAt(rest_[i], channels_.tracks[i], *time);
      const int32_t parent = context_.nodes.nodes[i].parent;
      world_[i] = (parent < 0 ? context_.to_mocapdb : world_[static_cast<size_t>(parent)]) * local;
    }
  }

  // The pose of node `n` in the last Resolve; false with *error for a mirror or singular one.
  bool PoseOf(int32_t n, Pose* pose, bool* sheared) const {
    const Eigen::Affine3d& world = world_[static_cast<size_t>(n)];
    pose->position = world.translation();
    return pose->position.allFinite() && RotationOf(world.linear(), &pose->rotation, sheared);
  }

 private:
  const SceneContext& context_;
  const Channels& channels_;
  std::vector<RestTransform> rest_;
  std::vector<bool> needed_;
  std::vector<Eigen::Affine3d> world_;
};

Quat ToQuat(const Eigen::Quaterniond& q) {
  return Canonical(Quat{static_cast<float>(q.w()), static_cast<float>(q.x()),
                        static_cast<float>(q.y()), static_cast<float>(q.z())});
}

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return Vec3{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

Result<SceneMotion> BuildMotion(const SceneContext& context, const aiAnimation& animation,
                                const std::string& label) {
  const SceneReadOptions& options = *context.options;
  SceneMotion out;
  out.name = animation.mName.C_Str();
  MOCAPDB_ASSIGN_OR_RETURN(Channels channels,
                           ReadChannels(context, animation, label, &out.warnings));
  std::vector<const NodeTrack*> keyed;
  for (const NodeTrack& track : channels.tracks) {
    if (!track.positions.empty() || !track.rotations.empty() || !track.scales.empty()) {
      keyed.push_back(&track);
    }
  }
  if (keyed.empty()) return Status::InvalidArgument(label + ": the animation has no node channel");

  const std::vector<int32_t> joints = ChooseJoints(context, channels);
  if (joints.empty()) return Status::InvalidArgument(label + ": the animation moves no joint");
  if (joints.size() > options.max_joints) {
    return Status::InvalidArgument(label + ": " + std::to_string(joints.size()) +
                                   " joints, above the limit of " +
                                   std::to_string(options.max_joints));
  }
  const FrameGrid grid = GridOf(keyed);
  if (grid.count > options.max_frames || grid.count > options.max_rotations / joints.size()) {
    return Status::InvalidArgument(label + ": sampling at the keys' dominant interval gives " +
                                   std::to_string(grid.count) + " frames of " +
                                   std::to_string(joints.size()) + " joints, above the limit of " +
                                   std::to_string(options.max_frames) + " frames and " +
                                   std::to_string(options.max_rotations) + " rotations");
  }
  const double ticks_per_second =
      animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : kDefaultTicksPerSecond;
  if (!(animation.mTicksPerSecond > 0)) {
    out.warnings.push_back(label + ": the file gives no ticks per second; taken as 25 (Assimp's)");
  }
  if (grid.off_grid > 0) {
    out.warnings.push_back(label + ": keys are not uniform (" + std::to_string(grid.off_grid) +
                           " of " + std::to_string(grid.key_times) + " key times off the " +
                           std::to_string(grid.interval / ticks_per_second) +
                           " s grid); resampled at the dominant interval");
  }

  // Joint parents: the nearest ancestor that is a joint.
  std::vector<int32_t> joint_of(context.nodes.nodes.size(), -1);
  std::vector<int32_t> parents(joints.size(), -1);
  for (size_t j = 0; j < joints.size(); ++j) {
    joint_of[static_cast<size_t>(joints[j])] = static_cast<int32_t>(j);
    for (int32_t up = context.nodes.nodes[static_cast<size_t>(joints[j])].parent; up >= 0;
         up = context.nodes.nodes[static_cast<size_t>(up)].parent) {
      if (joint_of[static_cast<size_t>(up)] >= 0) {
        parents[j] = joint_of[static_cast<size_t>(up)];
        break;
      }
    }
  }

  WorldResolver resolver(context, channels, joints);
  std::vector<Pose> poses(joints.size());
  bool sheared = false;
  // Local rotation and translation of every joint from the last resolved poses.
  auto locals = [&](std::vector<Eigen::Quaterniond>* rotations,
                    std::vector<Eigen::Vector3d>* translations, const std::string& when) {
    for (size_t j = 0; j < joints.size(); ++j) {
      if (!resolver.PoseOf(joints[j], &poses[j], &sheared)) {
        return Status::InvalidArgument(
            label + ": node '" +
            context.nodes.nodes[static_cast<size_t>(joints[j])].node->mName.C_Str() +
            "' has a world transform that is not finite, singular or a mirror " + when);
      }
      const int32_t p = parents[j];
      if (p < 0) {
        (*rotations)[j] = poses[j].rotation;
        (*translations)[j] = poses[j].position;
      } else {
        const Eigen::Quaterniond inverse = poses[static_cast<size_t>(p)].rotation.conjugate();
        (*rotations)[j] = inverse * poses[j].rotation;
        (*translations)[j] = inverse * (poses[j].position - poses[static_cast<size_t>(p)].position);
      }
    }
    return Status::Ok();
  };

  std::vector<Eigen::Quaterniond> rotations(joints.size());
  std::vector<Eigen::Vector3d> offsets(joints.size());
  resolver.Resolve(nullptr);
  MOCAPDB_RETURN_IF_ERROR(locals(&rotations, &offsets, "in the rest pose"));
  double extent = 1e-9;
  for (const Pose& pose : poses)
    extent = std::max(extent, (pose.position - poses[0].position).norm());
  const double tolerance = 1e-6 * extent;

  Motion& motion = out.motion;
  motion.frame_count = static_cast<uint32_t>(grid.count);
  motion.frame_time = grid.interval / ticks_per_second;
  motion.rotations.resize(grid.count * joints.size());
  std::vector<Vec3> local_translations(grid.count * joints.size());
  std::vector<bool> moves(joints.size(), false);
  std::vector<Eigen::Vector3d> translations(joints.size());
  for (uint64_t f = 0; f < grid.count; ++f) {
    const double time = grid.Time(f);
    resolver.Resolve(&time);
    MOCAPDB_RETURN_IF_ERROR(
        locals(&rotations, &translations, "at frame index " + std::to_string(f)));
    for (size_t j = 0; j < joints.size(); ++j) {
      motion.rotations[f * joints.size() + j] = ToQuat(rotations[j]);
      const Vec3 translation = ToVec3(translations[j]);
      if (!std::isfinite(translation.x) || !std::isfinite(translation.y) ||
          !std::isfinite(translation.z)) {
        return Status::InvalidArgument(
            label + ": node '" +
            context.nodes.nodes[static_cast<size_t>(joints[j])].node->mName.C_Str() +
            "' is beyond float32 range at frame index " + std::to_string(f));
      }
      local_translations[f * joints.size() + j] = translation;
      if (parents[j] < 0 || (translations[j] - offsets[j]).norm() > tolerance) moves[j] = true;
    }
  }
  if (sheared) {
    out.warnings.push_back(label +
                           ": a non-uniform scale above a joint; its rotation part is kept");
  }

  using enum Channel;
  SkeletonBuilder builder;
  std::vector<uint32_t> slots;
  for (size_t j = 0; j < joints.size(); ++j) {
    const bool root = parents[j] < 0;
    std::vector<Channel> channel_list;
    if (moves[j]) channel_list = {kXposition, kYposition, kZposition};
    channel_list.insert(channel_list.end(), {kZrotation, kYrotation, kXrotation});
    if (moves[j]) slots.push_back(static_cast<uint32_t>(j));
    builder.AddJoint(context.nodes.nodes[static_cast<size_t>(joints[j])].node->mName.C_Str(),
                     parents[j], root ? Vec3{} : ToVec3(offsets[j]), std::move(channel_list));
  }
  auto skeleton = builder.Build();
  if (!skeleton.ok()) {
    return Status::InvalidArgument(label + ": " + std::string(skeleton.status().message()));
  }
  motion.skeleton = std::move(*skeleton);
  motion.translations.resize(grid.count * slots.size());
  for (uint64_t f = 0; f < grid.count; ++f) {
    for (size_t s = 0; s < slots.size(); ++s) {
      motion.translations[f * slots.size() + s] = local_translations[f * joints.size() + slots[s]];
    }
  }
  return out;
}

}  // namespace mocapdb::scene_internal
