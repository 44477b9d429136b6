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

// InvalidArgument when the joints or the frames sampled pass the options' limits.
Status CheckSize(const std::vector<int32_t>& joints, const FrameGrid& grid,
                 const SceneReadOptions& options, const std::string& label) {
  if (joints.empty()) return Status::InvalidArgument(label + ": the animation moves no joint");
  if (joints.size() > options.max_joints) {
    return Status::InvalidArgument(label + ": " + std::to_string(joints.size()) +
                                   " joints, above the limit of " +
                                   std::to_string(options.max_joints));
  }
  if (grid.count > options.max_frames || grid.count > options.max_rotations / joints.size()) {
    return Status::InvalidArgument(label + ": sampling at the keys' dominant interval gives " +
                                   std::to_string(grid.count) + " frames of " +
                                   std::to_string(joints.size()) + " joints, above the limit of " +
                                   std::to_string(options.max_frames) + " frames and " +
                                   std::to_string(options.max_rotations) + " rotations");
  }
  return Status::Ok();
}

// Each joint's parent: the nearest ancestor node that is a joint (-1: a root).
std::vector<int32_t> JointParents(const SceneContext& context, const std::vector<int32_t>& joints) {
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
  return parents;
}

// The joints' local rotations and translations, relative to their parent
// joints, in the rest pose or at a time.
class LocalPoses {
 public:
  LocalPoses(const SceneContext& context, const Channels& channels,
             const std::vector<int32_t>& joints, const std::string& label)
      : context_(context),
        joints_(joints),
        label_(label),
        parents_(JointParents(context, joints)),
        resolver_(context, channels, joints),
        poses_(joints.size()),
        rotations_(joints.size()),
        translations_(joints.size()) {}

  // Resolves the pose at `time` (the rest pose without one); `when` names it in an error.
  Status Resolve(const double* time, const std::string& when) {
    resolver_.Resolve(time);
    for (size_t j = 0; j < joints_.size(); ++j) {
      if (!resolver_.PoseOf(joints_[j], &poses_[j], &sheared_)) {
        return Status::InvalidArgument(label_ + ": node '" + NodeName(j) +
                                       "' has a world transform that is not finite, singular or "
                                       "a mirror " +
                                       when);
      }
      const int32_t p = parents_[j];
      if (p < 0) {
        rotations_[j] = poses_[j].rotation;
        translations_[j] = poses_[j].position;
      } else {
        const Eigen::Quaterniond inverse = poses_[static_cast<size_t>(p)].rotation.conjugate();
        rotations_[j] = inverse * poses_[j].rotation;
        translations_[j] = inverse * (poses_[j].position - poses_[static_cast<size_t>(p)].position);
      }
    }
    return Status::Ok();
  }

  // The largest distance of a joint from the first in the last pose (at least 1e-9).
  double Extent() const {
    double extent = 1e-9;
    for (const Pose& pose : poses_) {
      extent = std::max(extent, (pose.position - poses_[0].position).norm());
    }
    return extent;
  }

  std::string NodeName(size_t joint) const {
    return context_.nodes.nodes[static_cast<size_t>(joints_[joint])].node->mName.C_Str();
  }
  const std::vector<int32_t>& parents() const { return parents_; }
  const std::vector<Eigen::Quaterniond>& rotations() const { return rotations_; }
  const std::vector<Eigen::Vector3d>& translations() const { return translations_; }
  bool sheared() const { return sheared_; }

 private:
  const SceneContext& context_;
  const std::vector<int32_t>& joints_;
  const std::string& label_;
  std::vector<int32_t> parents_;
  WorldResolver resolver_;
  std::vector<Pose> poses_;
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<Eigen::Vector3d> translations_;
  bool sheared_ = false;
};

// A joint's channels: positions when it moves away from its rest offset,
// then the rotation.
std::vector<Channel> ChannelsOf(bool moves) {
  using enum Channel;
  std::vector<Channel> channels;
  if (moves) channels = {kXposition, kYposition, kZposition};
  channels.insert(channels.end(), {kZrotation, kYrotation, kXrotation});
  return channels;
}

}  // namespace

Result<SceneMotion> BuildMotion(const SceneContext& context, const aiAnimation& animation,
                                const std::string& label) {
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
  const FrameGrid grid = joints.empty() ? FrameGrid{} : GridOf(keyed);
  MOCAPDB_RETURN_IF_ERROR(CheckSize(joints, grid, *context.options, label));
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

  LocalPoses locals(context, channels, joints, label);
  MOCAPDB_RETURN_IF_ERROR(locals.Resolve(nullptr, "in the rest pose"));
  const std::vector<Eigen::Vector3d> offsets = locals.translations();
  const double tolerance = 1e-6 * locals.Extent();
  const std::vector<int32_t>& parents = locals.parents();

  Motion& motion = out.motion;
  motion.frame_count = static_cast<uint32_t>(grid.count);
  motion.frame_time = grid.interval / ticks_per_second;
  motion.rotations.resize(grid.count * joints.size());
  std::vector<Vec3> local_translations(grid.count * joints.size());
  std::vector<bool> moves(joints.size(), false);
  for (uint64_t f = 0; f < grid.count; ++f) {
    const double time = grid.Time(f);
    MOCAPDB_RETURN_IF_ERROR(locals.Resolve(&time, "at frame index " + std::to_string(f)));
    for (size_t j = 0; j < joints.size(); ++j) {
      motion.rotations[f * joints.size() + j] = ToQuat(locals.rotations()[j]);
      const Vec3 translation = ToVec3(locals.translations()[j]);
      if (!std::isfinite(translation.x) || !std::isfinite(translation.y) ||
          !std::isfinite(translation.z)) {
        return Status::InvalidArgument(label + ": node '" + locals.NodeName(j) +
                                       "' is beyond float32 range at frame index " +
                                       std::to_string(f));
      }
      local_translations[f * joints.size() + j] = translation;
      if (parents[j] < 0 || (locals.translations()[j] - offsets[j]).norm() > tolerance) {
        moves[j] = true;
      }
    }
  }
  if (locals.sheared()) {
    out.warnings.push_back(label +
                           ": a non-uniform scale above a joint; its rotation part is kept");
  }

  SkeletonBuilder builder;
  std::vector<uint32_t> slots;
  for (size_t j = 0; j < joints.size(); ++j) {
    if (moves[j]) slots.push_back(static_cast<uint32_t>(j));
    builder.AddJoint(locals.NodeName(j), parents[j], parents[j] < 0 ? Vec3{} : ToVec3(offsets[j]),
                     ChannelsOf(moves[j]));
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
