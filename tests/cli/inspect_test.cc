// `mocapdb inspect` and `mocapdb rewrite`, end to end through the real binary.
#include <gtest/gtest.h>

#include <charconv>

#include "mocapdb/bvh_reader.h"
#include "motion/euler.h"
#include "tests/bvh/bvh_test_texts.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::kMinimalBvh;
using testing::Replace;
using testing::RunMocapdb;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class InspectTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    std::string path = (dir_ / name).string();
    testing::WriteFileOrDie(path, text);
    return path;
  }
  testing::TempDir dir_;
};

TEST_F(InspectTest, HelpDescribesTheCommands) {
  auto inspect = RunMocapdb({"inspect", "--help"});
  EXPECT_EQ(inspect.exit_code, 0);
  EXPECT_TRUE(Contains(inspect.out, "usage: mocapdb inspect FILE [--frames A:B] [--json]"));
  auto rewrite = RunMocapdb({"rewrite", "--help"});
  EXPECT_EQ(rewrite.exit_code, 0);
  EXPECT_TRUE(Contains(rewrite.out, "usage: mocapdb rewrite IN.bvh OUT.bvh"));
  auto top = RunMocapdb({"--help"});
  EXPECT_TRUE(Contains(top.out, "inspect"));
  EXPECT_TRUE(Contains(top.out, "rewrite"));
}

TEST_F(InspectTest, TextListsSkeletonFramesFrameTimeAndChannelOrders) {
  auto result = RunMocapdb({"inspect", Write("minimal.bvh", kMinimalBvh)});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(Contains(result.out, "frames: 2\n"));
  EXPECT_TRUE(Contains(result.out, "frame time: 0.0083333 s (120.0005 fps)"));
  EXPECT_TRUE(Contains(result.out, "joints: 2, End Sites: 1, channels per frame: 9"));
  EXPECT_TRUE(Contains(result.out, "rotation orders:  Z Y X x2"));
  EXPECT_TRUE(Contains(result.out, "Hips  (0, 0, 0)  Xposition Yposition Zposition Zrotation"));
  EXPECT_TRUE(Contains(result.out, "Chest  (0, 10, 0)  Zrotation Yrotation Xrotation"));
  EXPECT_TRUE(Contains(result.out, "warnings: 0"));
}

TEST_F(InspectTest, TextShowsWarnings) {
  auto result =
      RunMocapdb({"inspect", Write("short.bvh", Replace(kMinimalBvh, "Frames: 2", "Frames: 7"))});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(Contains(result.out, "warnings: 1"));
  EXPECT_TRUE(Contains(result.out, "short.bvh:17:9: Frames: declares 7 frames but the data has 2"));
}

TEST_F(InspectTest, JsonHasTheDocumentedKeys) {
  auto result = RunMocapdb({"inspect", Write("minimal.bvh", kMinimalBvh), "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out,
            "{\"frame_time\":0.0083333,\"frame_count\":2,\"joints\":["
            "{\"name\":\"Hips\",\"parent\":-1,\"offset\":[0,0,0],\"channels\":[\"Xposition\","
            "\"Yposition\",\"Zposition\",\"Zrotation\",\"Yrotation\",\"Xrotation\"]},"
            "{\"name\":\"Chest\",\"parent\":0,\"offset\":[0,10,0],\"channels\":[\"Zrotation\","
            "\"Yrotation\",\"Xrotation\"]}]}\n");
}

TEST_F(InspectTest, JsonFramesHoldRotationsAndTranslations) {
  auto result =
      RunMocapdb({"inspect", Write("minimal.bvh", kMinimalBvh), "--json", "--frames", "1:2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Frame 1: Hips Yrotation 90 -> (cos 45, 0, sin 45, 0); Chest Xrotation 45.
  const double hips_degrees[3] = {0, 90, 0};
  const double chest_degrees[3] = {0, 0, 45};
  RotationOrder zyx;
  zyx.axes = {2, 1, 0};
  zyx.count = 3;
  auto json_quat = [](const Quat& q) {
    std::string out = "[";
    for (float v : {q.w, q.x, q.y, q.z}) {
      char buf[32];
      out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
      out += ',';
    }
    out.back() = ']';
    return out;
  };
  std::string expected_frames =
      "\"frames\":[{\"index\":1,\"rotations\":[" + json_quat(EulerToQuat(zyx, hips_degrees)) + "," +
      json_quat(EulerToQuat(zyx, chest_degrees)) + "],\"translations\":{\"Hips\":[4,5,6]}}]}\n";
  EXPECT_TRUE(Contains(result.out, expected_frames)) << result.out << "\n" << expected_frames;
}

TEST_F(InspectTest, BadFileExitsOneWithFileLineColumn) {
  std::string path =
      Write("glued.bvh", Replace(kMinimalBvh, "0 90 0 0 0 45", "0 90 0.0-7.5 0 0 45"));
  for (bool json : {false, true}) {
    std::vector<std::string> args = {"inspect", path};
    if (json) args.push_back("--json");
    auto result = RunMocapdb(args);
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(result.err, "mocapdb inspect: " + path +
                              ":20:12: malformed number '0.0-7.5' (numbers glued together?)\n");
    EXPECT_EQ(result.out, "");
  }
  auto missing = RunMocapdb({"inspect", (dir_ / "none.bvh").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(Contains(missing.err, "none.bvh"));
  auto binary = RunMocapdb({"inspect", Write("binary.bvh", std::string("\x7f"
                                                                       "ELF\0\0",
                                                                       6))});
  EXPECT_EQ(binary.exit_code, 1);
  EXPECT_TRUE(Contains(binary.err, "binary.bvh:1:1: expected HIERARCHY"));
}

TEST_F(InspectTest, UsageErrorsExitTwo) {
  std::string path = Write("minimal.bvh", kMinimalBvh);
  EXPECT_EQ(RunMocapdb({"inspect"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"inspect", path, path}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"inspect", path, "--bogus"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"inspect", path, "--frames", "x"}).exit_code, 2);
  auto out_of_range = RunMocapdb({"inspect", path, "--frames", "0:3"});
  EXPECT_EQ(out_of_range.exit_code, 2);
  EXPECT_TRUE(Contains(out_of_range.err, "out of range for a motion of 2 frames"));
  EXPECT_EQ(RunMocapdb({"rewrite", path}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"rewrite", path, path, "--frames", "5:"}).exit_code, 2);
}

TEST_F(InspectTest, RewriteRoundTripsThroughTheModel) {
  std::string in = Write("in.bvh", testing::WithLineBreaks(kMinimalBvh, "\r\n"));
  std::string out = (dir_ / "out.bvh").string();
  auto result = RunMocapdb({"rewrite", in, out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "wrote " + out + ": 2 frames, 2 joints\n");
  auto a = ReadBvhFile(in);
  auto b = ReadBvhFile(out);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a->motion.skeleton == *b->motion.skeleton);
  EXPECT_EQ(a->motion.frame_time, b->motion.frame_time);
  ASSERT_EQ(b->motion.frame_count, 2u);
  for (size_t i = 0; i < a->motion.rotations.size(); ++i) {
    EXPECT_LT(GeodesicAngleD(ToQuatD(a->motion.rotations[i]), ToQuatD(b->motion.rotations[i])),
              1e-5);
  }
  EXPECT_EQ(a->motion.translations, b->motion.translations);

  auto refused = RunMocapdb({"rewrite", in, out, "--frames", "1:"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_TRUE(Contains(refused.err, "exists; refusing to replace it (--force replaces it)"));
  auto slice = RunMocapdb({"rewrite", in, out, "--frames", "1:", "--force"});
  ASSERT_EQ(slice.exit_code, 0) << slice.err;
  auto c = ReadBvhFile(out);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->motion.frame_count, 1u);
  EXPECT_EQ(c->motion.RootPosition(0), (Vec3{4, 5, 6}));
}

TEST_F(InspectTest, RewriteOfBadInputWritesNothing) {
  std::string in = Write("bad.bvh", Replace(kMinimalBvh, "CHANNELS 3", "CHANNELS 7"));
  std::string out = (dir_ / "out.bvh").string();
  auto result = RunMocapdb({"rewrite", in, out});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.err, "bad.bvh:9:14: CHANNELS 7"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(InspectTest, SharedCmuFile) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto result = RunMocapdb({"inspect", (data / "bvh/cmu-hahne/02_01.bvh").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(Contains(result.out, "frames: 343\n"));
  EXPECT_TRUE(Contains(result.out, "joints: 31, End Sites: 7, channels per frame: 96"));
  EXPECT_TRUE(Contains(result.out, "rotation orders:  Z Y X x31"));
}

}  // namespace
}  // namespace mocapdb
