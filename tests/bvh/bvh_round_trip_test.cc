// Import -> export -> import is the identity within tolerance: rotations
// within 1e-5 rad (geodesic angle, in double), positions within 1e-4 units,
// the same skeleton, Frame Time and frame count. On every shared file, on
// generated motion, and on random skeletons with random channel layouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "motion/euler.h"
#include "tests/bvh/bvh_test_texts.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

constexpr double kRotationTolerance = 1e-5;
constexpr float kPositionTolerance = 1e-4f;

Motion RoundTrip(const Motion& motion, FrameRange range) {
  std::string text;
  Status written = WriteBvh(motion, range, &text);
  EXPECT_TRUE(written.ok()) << written.ToString();
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  if (!document.ok()) return Motion{};
  EXPECT_TRUE(document->warnings.empty());
  return document->motion;
}

// `back` equals frames [range.begin, range.end) of `original` within tolerance.
void ExpectSameWithinTolerance(const Motion& original, FrameRange range, const Motion& back) {
  ASSERT_TRUE(back.skeleton);
  EXPECT_TRUE(*back.skeleton == *original.skeleton);
  EXPECT_EQ(back.frame_time, original.frame_time);
  ASSERT_EQ(back.frame_count, range.size());
  double worst_rotation = 0.0;
  float worst_position = 0.0f;
  for (uint32_t f = 0; f < back.frame_count; ++f) {
    for (uint32_t j = 0; j < original.joint_count(); ++j) {
      double angle = GeodesicAngleD(ToQuatD(original.rotation(range.begin + f, j)),
                                    ToQuatD(back.rotation(f, j)));
      worst_rotation = std::max(worst_rotation, angle);
    }
    for (uint32_t s = 0; s < original.translated_count(); ++s) {
      const Vec3& a = original.translation(range.begin + f, s);
      const Vec3& b = back.translation(f, s);
      worst_position = std::max(
          {worst_position, std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
    }
  }
  EXPECT_LT(worst_rotation, kRotationTolerance);
  EXPECT_LE(worst_position, kPositionTolerance);
}

void ExpectRoundTrip(const Motion& motion) {
  FrameRange all{0, motion.frame_count};
  ExpectSameWithinTolerance(motion, all, RoundTrip(motion, all));
}

TEST(BvhRoundTrip, EverySharedFile) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const auto& path : testing::FilesUnder(data / "bvh", ".bvh")) {
    SCOPED_TRACE(path.string());
    auto document = ReadBvhFile(path.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    ExpectRoundTrip(document->motion);
  }
}

TEST(BvhRoundTrip, FrameRangeOfASharedFile) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto document = ReadBvhFile((data / "bvh/cmu-hahne/131_01.bvh").string());
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  FrameRange range{100, 250};
  ExpectSameWithinTolerance(document->motion, range, RoundTrip(document->motion, range));
}

TEST(BvhRoundTrip, GeneratedCmuLikeMotion) {
  Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 300, 11);
  ExpectRoundTrip(motion);
}

TEST(BvhRoundTrip, FrameTimeKeepsEveryDigit) {
  for (double frame_time : {0.0083333, 1.0 / 120, 0.0, 1.0, 0.033333333333333333, 1e-7}) {
    Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 2, 1, frame_time);
    EXPECT_EQ(RoundTrip(motion, FrameRange{0, 2}).frame_time, frame_time);
  }
}

TEST(BvhRoundTrip, EmptyRangeWritesZeroFrames) {
  Motion motion = ReadBvh(testing::kMinimalBvh)->motion;
  Motion back = RoundTrip(motion, FrameRange{1, 1});
  EXPECT_EQ(back.frame_count, 0u);
  EXPECT_TRUE(*back.skeleton == *motion.skeleton);
}

// A random forest: random parents (in declaration order), 0 to 6 channels in a random order on
// every joint, End Sites anywhere (also before a joint's children), random names.
std::shared_ptr<const Skeleton> RandomSkeleton(std::mt19937& random) {
  std::uniform_int_distribution<int> joint_count(1, 40);
  std::uniform_real_distribution<float> offset(-50.0f, 50.0f);
  SkeletonBuilder builder;
  int joints = joint_count(random);
  std::vector<int32_t> path;  // the previous joint and its ancestors, root first
  for (int j = 0; j < joints; ++j) {
    // Depth-first declaration order: the parent is on the current path.
    int32_t parent = -1;
    if (j > 0 && random() % 8 != 0) {
      path.resize(1 + random() % path.size());
      parent = path.back();
    } else {
      path.clear();
    }
    path.push_back(j);
    std::vector<Channel> all = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
    std::shuffle(all.begin(), all.end(), random);
    all.resize(random() % 7);
    builder.AddJoint("joint " + std::to_string(j) + (j % 3 ? ":x.y" : ""), parent,
                     Vec3{offset(random), offset(random), offset(random)}, all);
    if (random() % 3 == 0) {
      // In file order too: on a joint whose block is still open, closing the
      // blocks below it.
      path.resize(1 + random() % path.size());
      builder.AddEndSite(path.back(), Vec3{offset(random), offset(random), offset(random)},
                         j % 2 ? "site" + std::to_string(j) : "");
    }
  }
  return builder.Build().value();
}

// Rotations a joint's channels can express (from random Euler angles, some at
// gimbal lock), random translations.
Motion RandomMotion(std::shared_ptr<const Skeleton> skeleton, uint32_t frames,
                    std::mt19937& random) {
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::uniform_real_distribution<float> position(-1000.0f, 1000.0f);
  Motion motion;
  motion.skeleton = skeleton;
  motion.frame_time = 1.0 / (1 + random() % 240);
  motion.frame_count = frames;
  for (uint32_t f = 0; f < frames; ++f) {
    for (const Joint& joint : skeleton->joints()) {
      RotationOrder order = RotationOrder::Of(joint.channels);
      double degrees[3] = {angle(random), angle(random), angle(random)};
      if (random() % 10 == 0) degrees[1] = random() % 2 ? 90.0 : -90.0;
      motion.rotations.push_back(EulerToQuat(order, degrees));
    }
    for (uint32_t j : skeleton->translated_joints()) {
      float xyz[3] = {0.0f, 0.0f, 0.0f};  // axes without a channel are 0
      for (Channel channel : skeleton->joint(j).channels) {
        if (IsPosition(channel)) xyz[AxisOf(channel)] = position(random);
      }
      motion.translations.push_back(Vec3{xyz[0], xyz[1], xyz[2]});
    }
  }
  return motion;
}

TEST(BvhRoundTrip, RandomSkeletonsAndChannelLayouts) {
  std::mt19937 random(2024);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto skeleton = RandomSkeleton(random);
    ExpectRoundTrip(RandomMotion(skeleton, 1 + random() % 20, random));
  }
}

TEST(BvhRoundTrip, ArbitraryQuaternionsOnThreeChannelJoints) {
  std::mt19937 random(99);
  std::normal_distribution<float> normal;
  Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 50, 3);
  for (Quat& q : motion.rotations) {
    q = Canonical(Normalized(Quat{normal(random), normal(random), normal(random), normal(random)}));
  }
  ExpectRoundTrip(motion);
}

TEST(BvhRoundTrip, DeepChainWritesWithoutRecursion) {
  SkeletonBuilder builder;
  constexpr int kDepth = 20000;
  for (int j = 0; j < kDepth; ++j) {
    std::string name = "J";  // not "J" + to_string: GCC 12 misreports -Wrestrict there
    name += std::to_string(j);
    builder.AddJoint(name, j - 1, Vec3{0, 1, 0}, {Channel::kZrotation});
  }
  builder.AddEndSite(kDepth - 1, Vec3{0, 1, 0});
  std::mt19937 random(5);
  Motion motion = RandomMotion(builder.Build().value(), 2, random);
  std::string text;
  ASSERT_TRUE(WriteBvh(motion, FrameRange{0, 2}, &text).ok());
  EXPECT_LT(text.size(), 20u * 1024 * 1024);
  BvhReadOptions options;
  options.max_depth = kDepth + 1;  // the End Site is one level more
  auto back = ReadBvh(text, options);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameWithinTolerance(motion, FrameRange{0, 2}, back->motion);
}

TEST(BvhRoundTrip, WriterRefusesWhatCannotBeReadBack) {
  SkeletonBuilder builder;
  builder.AddJoint("two\nlines", -1, Vec3{}, {});
  Motion motion;
  motion.skeleton = builder.Build().value();
  std::string text;
  EXPECT_TRUE(WriteBvh(motion, FrameRange{0, 0}, &text).IsInvalidArgument());

  Motion bad = ReadBvh(testing::kMinimalBvh)->motion;
  bad.translations[0].x = std::nanf("");
  EXPECT_TRUE(WriteBvh(bad, FrameRange{0, 2}, &text).IsInvalidArgument());
  EXPECT_TRUE(WriteBvh(bad, FrameRange{1, 3}, &text).IsInvalidArgument());
}

TEST(BvhRoundTrip, WriteBvhFileReplacesAnExistingFileOnlyWhenAsked) {
  testing::TempDir dir;
  std::string path = (dir / "out.bvh").string();
  testing::WriteFileOrDie(path, "old contents");
  Motion motion = ReadBvh(testing::kMinimalBvh)->motion;
  EXPECT_TRUE(WriteBvhFile(motion, path).IsInvalidArgument());
  EXPECT_EQ(testing::ReadFileOrDie(path), "old contents");
  ASSERT_TRUE(WriteBvhFile(motion, path, {.overwrite = true, .protected_files = {}}).ok());
  auto back = ReadBvhFile(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameWithinTolerance(motion, FrameRange{0, 2}, back->motion);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
  EXPECT_TRUE(WriteBvhFile(motion, (dir / "no/such/dir.bvh").string()).IsIOError());
}

}  // namespace
}  // namespace mocapdb
