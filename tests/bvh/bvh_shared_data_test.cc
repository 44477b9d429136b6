// Every BVH file under ../shared/data/bvh parses, and what the reader reports
// agrees with counts taken from the file's own text by a separate, naive scan.
#include <gtest/gtest.h>

#include <sstream>

#include "mocapdb/bvh_reader.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

struct TextCounts {
  size_t joints = 0;
  size_t end_sites = 0;
  size_t channels = 0;
  uint64_t declared_frames = 0;
  size_t data_lines = 0;
};

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Line by line with std::istringstream: nothing shared with the reader.
TextCounts CountFromText(const std::string& bytes) {
  std::string text = bytes;
  for (char& c : text) {
    if (c == '\r') c = '\n';  // CRLF becomes a blank line, which the count skips
  }
  TextCounts counts;
  std::istringstream lines(text);
  std::string line;
  bool in_data = false;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (in_data) {
      ++counts.data_lines;
      continue;
    }
    first = Lower(first);
    if (first == "root" || first == "joint") ++counts.joints;
    if (first == "end") ++counts.end_sites;
    if (first == "channels") {
      size_t n = 0;
      words >> n;
      counts.channels += n;
    }
    if (first == "frames:") words >> counts.declared_frames;
    if (first == "frame") in_data = true;
  }
  return counts;
}

TEST(BvhSharedData, EveryFileParsesWithItsOwnCounts) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  std::vector<std::filesystem::path> files = testing::FilesUnder(data / "bvh", ".bvh");
  ASSERT_GE(files.size(), 60u) << "expected the 64 shared BVH files";
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    auto document = ReadBvhFile(path.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    TextCounts counts = CountFromText(testing::ReadFileOrDie(path));
    const Motion& motion = document->motion;
    EXPECT_EQ(motion.skeleton->joint_count(), counts.joints);
    EXPECT_EQ(motion.skeleton->end_sites().size(), counts.end_sites);
    EXPECT_EQ(motion.skeleton->channel_count(), counts.channels);
    EXPECT_EQ(motion.frame_count, counts.declared_frames);
    EXPECT_EQ(motion.frame_count, counts.data_lines);
    EXPECT_EQ(motion.rotations.size(), size_t{motion.frame_count} * counts.joints);
    EXPECT_GT(motion.frame_time, 0.0);
    EXPECT_TRUE(document->warnings.empty());
    for (const Quat& q : motion.rotations) {
      ASSERT_GE(q.w, 0.0f);
      ASSERT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0f, 1e-5f);
    }
  }
}

TEST(BvhSharedData, CmuClassicConversionHas31JointsAnd7EndSites) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto document = ReadBvhFile((data / "bvh/cmu-hahne/131_01.bvh").string());
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  const Skeleton& skeleton = *document->motion.skeleton;
  EXPECT_EQ(skeleton.joint_count(), 31u);
  EXPECT_EQ(skeleton.end_sites().size(), 7u);                // 38 nodes: the paper's "38 joints"
  EXPECT_DOUBLE_EQ(document->motion.frame_time, 0.0083333);  // ".0083333" in the file
  // Not Z Y X everywhere: this edit of the conversion has 12 arm joints in
  // Z X Y order, so every joint's own order must be honoured.
  const std::vector<Channel> zyx = {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
  const std::vector<Channel> zxy = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  auto channels_of = [&](const char* name) {
    int32_t index = skeleton.FindJoint(name);
    EXPECT_GE(index, 0) << name;
    return index < 0 ? std::vector<Channel>{} : skeleton.joint(index).channels;
  };
  EXPECT_EQ(channels_of("LeftKnee"), zyx);
  EXPECT_EQ(channels_of("LeftShoulder"), zxy);
  EXPECT_EQ(channels_of("LeftElbow"), zxy);
  size_t zxy_joints = 0;
  for (const Joint& joint : skeleton.joints()) zxy_joints += joint.channels == zxy;
  EXPECT_EQ(zxy_joints, 12u);
}

TEST(BvhSharedData, DialectsKeepTheirChannelOrders) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto pymo = ReadBvhFile((data / "bvh/dialects/pymo_walk.bvh").string());
  ASSERT_TRUE(pymo.ok()) << pymo.status().ToString();
  EXPECT_EQ(pymo->motion.frame_count, 1064u);
  EXPECT_EQ(pymo->motion.skeleton->joint(1).channels[0], Channel::kXrotation);
  // pymo's root OFFSET is not zero, so the position-channel rule matters there.
  EXPECT_NE(pymo->motion.skeleton->joint(0).offset, (Vec3{0, 0, 0}));

  auto crlf = ReadBvhFile((data / "bvh/dialects/mocapbank_crlf_tabs.bvh").string());
  ASSERT_TRUE(crlf.ok()) << crlf.status().ToString();
  EXPECT_EQ(crlf->motion.frame_count, 455u);
  EXPECT_EQ(crlf->motion.skeleton->joint(1).channels[1], Channel::kXrotation);
}

}  // namespace
}  // namespace mocapdb
