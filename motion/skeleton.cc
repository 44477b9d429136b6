#include "mocapdb/skeleton.h"

#include <array>

namespace mocapdb {

std::string_view ChannelName(Channel channel) {
  static constexpr std::array<std::string_view, 6> kNames = {"Xposition", "Yposition", "Zposition",
                                                             "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<size_t>(channel) % kNames.size()];
}

int32_t Skeleton::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int32_t>(i);
  }
  return -1;
}

bool Skeleton::operator==(const Skeleton& other) const {
  if (joints_.size() != other.joints_.size() || end_sites_.size() != other.end_sites_.size()) {
    return false;
  }
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& a = joints_[i];
    const Joint& b = other.joints_[i];
    if (a.name != b.name || a.parent != b.parent || !(a.offset == b.offset) ||
        a.channels != b.channels) {
      return false;
    }
  }
  for (size_t i = 0; i < end_sites_.size(); ++i) {
    const EndSite& a = end_sites_[i];
    const EndSite& b = other.end_sites_[i];
    if (a.parent != b.parent || !(a.offset == b.offset) || a.name != b.name) return false;
  }
  return true;
}

uint32_t SkeletonBuilder::AddJoint(std::string name, int32_t parent, Vec3 offset,
                                   std::vector<Channel> channels) {
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = std::move(channels);
  joints_.push_back(std::move(joint));
  return static_cast<uint32_t>(joints_.size() - 1);
}

void SkeletonBuilder::AddEndSite(int32_t parent, Vec3 offset, std::string name) {
  end_sites_.push_back(EndSite{parent, offset, std::move(name)});
}

Result<std::shared_ptr<const Skeleton>> SkeletonBuilder::Build() {
  if (joints_.empty()) return Status::InvalidArgument("a skeleton needs at least one joint");
  auto skeleton = std::make_shared<Skeleton>();
  size_t channel_count = 0;
  for (size_t i = 0; i < joints_.size(); ++i) {
    Joint& joint = joints_[i];
    if (joint.parent < -1 || joint.parent >= static_cast<int32_t>(i)) {
      return Status::InvalidArgument("joint '" + joint.name + "' has an invalid parent index " +
                                     std::to_string(joint.parent));
    }
    // Declaration (depth-first) order: the parent is the previous joint or one
    // of its ancestors, or the joint starts a new root. BVH frame values follow
    // this order, so a writer relies on it.
    int32_t ancestor = static_cast<int32_t>(i) - 1;
    while (ancestor >= 0 && ancestor != joint.parent) ancestor = joints_[ancestor].parent;
    if (ancestor != joint.parent) {
      return Status::InvalidArgument("joint '" + joint.name +
                                     "' is not in depth-first declaration order");
    }
    if (joint.channels.size() > 6) {
      return Status::InvalidArgument("joint '" + joint.name + "' has more than 6 channels");
    }
    uint8_t seen = 0;
    bool has_position = false;
    for (Channel channel : joint.channels) {
      uint8_t bit = static_cast<uint8_t>(1u << static_cast<uint8_t>(channel));
      if (static_cast<uint8_t>(channel) > 5 || (seen & bit)) {
        return Status::InvalidArgument("joint '" + joint.name + "' repeats channel " +
                                       std::string(ChannelName(channel)));
      }
      seen |= bit;
      has_position = has_position || IsPosition(channel);
    }
    channel_count += joint.channels.size();
    joint.translation_slot = -1;
    if (has_position) {
      joint.translation_slot = static_cast<int32_t>(skeleton->translated_joints_.size());
      skeleton->translated_joints_.push_back(static_cast<uint32_t>(i));
    }
  }
  for (const EndSite& site : end_sites_) {
    if (site.parent < 0 || site.parent >= static_cast<int32_t>(joints_.size())) {
      return Status::InvalidArgument("an End Site has an invalid parent index");
    }
  }
  skeleton->joints_ = std::move(joints_);
  skeleton->end_sites_ = std::move(end_sites_);
  skeleton->channel_count_ = channel_count;
  joints_.clear();
  end_sites_.clear();
  return std::shared_ptr<const Skeleton>(std::move(skeleton));
}

}  // namespace mocapdb
