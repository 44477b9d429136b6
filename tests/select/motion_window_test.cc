// MotionWindow: filling from views (blocked and constant columns), from a
// joint-major buffer and from a Motion gives the same window.
#include "mocapdb/motion_window.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb {
namespace {

TEST(MotionWindow, ResetIsIdentityAndPadsJointsToWholeVectors) {
  MotionWindow window;
  window.Reset(3, 5);
  EXPECT_EQ(window.frames(), 3u);
  EXPECT_EQ(window.joints(), 5u);
  EXPECT_EQ(window.stride(), MotionWindow::kLanes);
  for (uint32_t f = 0; f < 3; ++f) {
    for (uint32_t j = 0; j < window.stride(); ++j) EXPECT_EQ(window.Get(j, f), Quat::Identity());
  }
}

TEST(MotionWindow, ViewsInBlocksAndConstantColumnsFillLikeTheMotion) {
  Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 40, 3);
  const uint32_t kJoints[] = {2, 7, 21};  // 21 (LeftFingerBase) never moves
  auto metric = FrameMetric::Subset(
      std::vector<JointWeight>{{kJoints[0], 1}, {kJoints[1], 1}, {kJoints[2], 1}}, 31);
  ASSERT_TRUE(metric.ok());

  // Joints 2 and 7 stored in blocks of 6 frames with a gap after each block;
  // joint 21 stored once.
  constexpr uint32_t kBlock = 6;
  constexpr size_t kBlockStride = kBlock * sizeof(Quat) + 48;
  std::vector<std::vector<std::byte>> storage;
  std::vector<RotationView> views;
  for (int c = 0; c < 2; ++c) {
    std::vector<std::byte> bytes((40 / kBlock + 1) * kBlockStride, std::byte{0xEE});
    for (uint32_t f = 0; f < 40; ++f) {
      std::memcpy(bytes.data() + (f / kBlock) * kBlockStride + (f % kBlock) * sizeof(Quat),
                  &motion.rotation(f, kJoints[c]), sizeof(Quat));
    }
    storage.push_back(std::move(bytes));
  }
  storage.emplace_back(sizeof(Quat));
  std::memcpy(storage[2].data(), &motion.rotation(0, kJoints[2]), sizeof(Quat));
  for (int c = 0; c < 2; ++c) {
    views.emplace_back(storage[c].data(), 0, 40, kBlock, kBlockStride, sizeof(Quat));
  }
  views.emplace_back(storage[2].data(), 0, 40, 40, 0, 0);

  MotionWindow from_views, from_motion, from_buffer;
  from_views.Fill(views, FrameRange{11, 21});
  from_motion.Fill(motion, FrameRange{11, 21}, *metric);
  std::vector<Quat> joint_major;
  for (uint32_t joint : kJoints) {
    for (uint32_t f = 11; f < 21; ++f) joint_major.push_back(motion.rotation(f, joint));
  }
  from_buffer.FillJointMajor(joint_major, 10, 3);
  for (uint32_t f = 0; f < 10; ++f) {
    for (uint32_t j = 0; j < 3; ++j) {
      EXPECT_EQ(from_views.Get(j, f), motion.rotation(11 + f, kJoints[j])) << f << " " << j;
      EXPECT_EQ(from_motion.Get(j, f), motion.rotation(11 + f, kJoints[j]));
      EXPECT_EQ(from_buffer.Get(j, f), motion.rotation(11 + f, kJoints[j]));
    }
    for (uint32_t j = 3; j < from_views.stride(); ++j)
      EXPECT_EQ(from_views.Get(j, f), Quat::Identity());
  }
}

TEST(MotionWindow, RefillingASmallerWindowLeavesNoStaleJoints) {
  Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 20, 4);
  MotionWindow window;
  window.Fill(motion, FrameRange{0, 10}, FrameMetric::AllJoints(31));
  auto two = FrameMetric::Subset(std::vector<JointWeight>{{3, 1}, {4, 1}}, 31);
  ASSERT_TRUE(two.ok());
  window.Fill(motion, FrameRange{5, 8}, *two);
  EXPECT_EQ(window.frames(), 3u);
  EXPECT_EQ(window.stride(), MotionWindow::kLanes);
  for (uint32_t f = 0; f < 3; ++f) {
    EXPECT_EQ(window.Get(1, f), motion.rotation(5 + f, 4));
    for (uint32_t j = 2; j < window.stride(); ++j) EXPECT_EQ(window.Get(j, f), Quat::Identity());
  }
}

}  // namespace
}  // namespace mocapdb
