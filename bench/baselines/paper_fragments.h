// The paper's fragments of one motion in a plain serialization, as the
// baselines store them (Section 3.1.1 and Figure 3 of the paper).
//
// Entries per motion under its key K (n frames, m joints, block size p):
//   FullAccess          K            header, bind pose, then every pose
//   ByFrame:p           K            header and bind pose
//                       K#f<b>       poses of frames [b*p, (b+1)*p)
//   ByJoint             K            header and bind pose
//                       K#j<j>       joint j over every frame
//   ByJointAndFrame:p   K            header and bind pose
//                       K#j<j>f<b>   joint j over frames [b*p, (b+1)*p)
// A fragment holds, frame after frame, the root position (Vec3, only in the
// fragments that hold joint 0: "the first joint also contains the root
// position") and then one Quat (w x y z) per joint it covers. Every number is
// a float32 in host byte order (these files are benchmark scratch, not an
// interchange format); there is no padding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::bench {

inline constexpr uint32_t kFragmentMagic = 0x4752464d;  // "MFRG"

// The fixed start of the entry under K.
struct FragmentHeader {
  uint32_t magic = kFragmentMagic;
  uint8_t mode = 0;      // AccessMode
  uint8_t has_root = 0;  // 1 if joint 0 has position channels
  uint16_t reserved = 0;
  uint32_t frames_per_block = 0;  // p; 0 for FullAccess and ByJoint
  uint32_t frame_count = 0;
  uint32_t joint_count = 0;
  uint32_t bind_pose_bytes = 0;  // bytes of bind pose right after the header
  double frame_time = 0.0;
};
static_assert(sizeof(FragmentHeader) == 32);

// Which frames and joints one fragment covers.
struct FragmentExtent {
  FrameRange frames;
  uint32_t first_joint = 0;
  uint32_t joint_end = 0;  // one past the last joint
  bool root = false;       // carries the root position of each frame

  uint32_t joint_count() const { return joint_end - first_joint; }
  size_t record_bytes() const {
    return (root ? sizeof(Vec3) : 0) + size_t{joint_count()} * sizeof(Quat);
  }
  size_t bytes() const { return size_t{frames.size()} * record_bytes(); }
};

// The extent of fragment (joint_slot, block) of a motion: joint_slot is the
// joint for ByJoint and ByJointAndFrame and ignored otherwise; block is the
// frame block for ByFrame and ByJointAndFrame and ignored otherwise.
FragmentExtent ExtentOf(const FragmentHeader& header, uint32_t joint_slot, uint32_t block);

// Writes the key of fragment (joint_slot, block) of motion `key` into *out.
void FragmentKey(std::string_view key, AccessMode mode, uint32_t joint_slot, uint32_t block,
                 std::string* out);

// Appends the header and bind pose of `motion` stored in `layout` to *out.
void AppendHeaderAndBindPose(const Motion& motion, const Layout& layout,
                             std::vector<std::byte>* out);
// Appends the records of `extent` of `motion` to *out.
void AppendFragment(const Motion& motion, const FragmentExtent& extent,
                    std::vector<std::byte>* out);

// Reads and checks the header at the start of the entry under `key`.
Result<FragmentHeader> ParseHeader(std::span<const std::byte> entry, std::string_view key);

// Copies the part of a fragment that a request wants into `out`.
// `joints` are the requested joints (never empty: all of them spelled out),
// `frames` the requested range; records holds extent.bytes() bytes.
void DecodeFragment(std::span<const std::byte> records, const FragmentExtent& extent,
                    FrameRange frames, std::span<const uint32_t> joints, bool all_joints,
                    const PoseBuffer& out);

}  // namespace mocapdb::bench
