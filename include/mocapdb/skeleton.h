// Skeleton: the paper's bind pose. Joint names, parents, offsets, each joint's
// BVH channel layout, and the End Sites (kept for export). Immutable once built
// by SkeletonBuilder; shared (std::shared_ptr<const Skeleton>) by every motion
// that has it. Thread-safe to read from any number of threads.
//
// Joints are numbered in BVH declaration order (depth first across all roots of
// a forest); a parent always has a smaller index than its children. End Sites
// are not joints: they carry no channels and no rotation, and are listed apart.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/quaternion.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class Channel : uint8_t {
  kXposition = 0,
  kYposition = 1,
  kZposition = 2,
  kXrotation = 3,
  kYrotation = 4,
  kZrotation = 5,
};

std::string_view ChannelName(Channel channel);  // "Xposition", ...
inline bool IsPosition(Channel c) { return static_cast<uint8_t>(c) < 3; }
inline bool IsRotation(Channel c) { return static_cast<uint8_t>(c) >= 3; }
inline int AxisOf(Channel c) { return static_cast<uint8_t>(c) % 3; }  // 0 x, 1 y, 2 z

struct Joint {
  std::string name;
  int32_t parent = -1;            // index of the parent joint; -1 for a root
  Vec3 offset;                    // OFFSET, in the parent's frame
  std::vector<Channel> channels;  // CHANNELS in file order, 0 to 6 entries
  // Index of this joint among the joints with at least one position channel
  // (the "translated joints"), or -1 if it has none.
  int32_t translation_slot = -1;
};

struct EndSite {
  int32_t parent = 0;  // the joint it hangs from
  Vec3 offset;
  std::string name;  // the optional name after "End Site"; often empty
};

class Skeleton {
 public:
  size_t joint_count() const { return joints_.size(); }
  const Joint& joint(size_t index) const { return joints_[index]; }
  std::span<const Joint> joints() const { return joints_; }
  std::span<const EndSite> end_sites() const { return end_sites_; }

  // Joints with at least one position channel, in joint order; translation
  // slot i belongs to joint translated_joints()[i].
  std::span<const uint32_t> translated_joints() const { return translated_joints_; }
  // Total channel values per BVH frame line.
  size_t channel_count() const { return channel_count_; }

  // Index of the joint with this exact name, or -1.
  int32_t FindJoint(std::string_view name) const;

  // Structural equality (names, parents, offsets, channels, end sites): two
  // motions with equal skeletons share one stored skeleton.
  bool operator==(const Skeleton& other) const;

 private:
  friend class SkeletonBuilder;
  std::vector<Joint> joints_;
  std::vector<EndSite> end_sites_;
  std::vector<uint32_t> translated_joints_;
  size_t channel_count_ = 0;
};

// Builds a Skeleton joint by joint in declaration order.
class SkeletonBuilder {
 public:
  // Adds a joint; returns its index. REQUIRES: parent < index of the new joint.
  uint32_t AddJoint(std::string name, int32_t parent, Vec3 offset, std::vector<Channel> channels);
  void AddEndSite(int32_t parent, Vec3 offset, std::string name = {});
  size_t joint_count() const { return joints_.size(); }

  // Checks the structure (at least one joint, parents valid, joints in
  // depth-first declaration order, channels distinct and at most 6 per joint)
  // and returns the immutable skeleton.
  Result<std::shared_ptr<const Skeleton>> Build();

 private:
  std::vector<Joint> joints_;
  std::vector<EndSite> end_sites_;
};

}  // namespace mocapdb
