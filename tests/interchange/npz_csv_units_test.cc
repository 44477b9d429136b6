// The npz container (zip + npy), the CSV layout and the unit rule
// (spec/interchange.md sections 2, 4, 5).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "interchange/csv_writer.h"
#include "interchange/npz_writer.h"
#include "interchange/units.h"
#include "interchange/zip_writer.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

Motion RigOfHeight(double height, int frames = 2) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT Head\n  {\n    OFFSET 0 " +
      std::to_string(height) +
      " 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    End Site\n    {\n      OFFSET 0 0 0\n    }\n  }\n}\n"
      "MOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: 0.5\n";
  for (int f = 0; f < frames; ++f) text += std::to_string(f) + " 1 2 0 0 0 30 0 0\n";
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  return document.ok() ? document->motion : Motion{};
}

TEST(Zip, Crc32IsTheIeeeCheckValue) {
  EXPECT_EQ(interchange::Crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(interchange::Crc32(""), 0u);
}

TEST(Zip, AStoredArchiveHasItsEntriesAndEndRecord) {
  interchange::ZipWriter zip;
  zip.Add("a.npy", "hello");
  zip.Add("b.npy", "");
  auto archive = zip.Finish();
  ASSERT_TRUE(archive.ok());
  EXPECT_EQ(archive->substr(0, 4), std::string("PK\3\4", 4));
  EXPECT_EQ(archive->substr(30, 5), "a.npy");
  EXPECT_EQ(archive->substr(35, 5), "hello");
  EXPECT_EQ(archive->substr(archive->size() - 22, 4), std::string("PK\5\6", 4));
}

TEST(Npy, HeaderIsPaddedTo64BytesAndSpellsTheShape) {
  const std::string scalar = interchange::NpyArray("<f8", {}, std::string(8, '\0'));
  EXPECT_EQ(scalar.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ((scalar.size() - 8) % 64, 0u);
  EXPECT_NE(scalar.find("'shape': ()"), std::string::npos);
  EXPECT_EQ(scalar[scalar.size() - 9], '\n') << "the header ends in a newline";
  EXPECT_NE(interchange::NpyArray("<i4", {3}, std::string(12, '\0')).find("'shape': (3,)"),
            std::string::npos);
  EXPECT_NE(interchange::NpyArray("<f4", {2, 5, 4}, std::string(160, '\0')).find("(2, 5, 4)"),
            std::string::npos);
}

TEST(Units, TheRestPoseHeightPicksMetresCentimetresOrMillimetres) {
  const auto glb = MotionFileFormat::kGlb;
  EXPECT_EQ(interchange::ResolveUnit(RigOfHeight(1.7), glb, {}, "a")->scale, 1.0);
  EXPECT_EQ(interchange::ResolveUnit(RigOfHeight(170), glb, {}, "a")->scale, 0.01);
  EXPECT_EQ(interchange::ResolveUnit(RigOfHeight(1700), glb, {}, "a")->name, "mm");
  auto unknown = interchange::ResolveUnit(RigOfHeight(30), glb, {}, "walk.bvh");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("walk.bvh"), std::string::npos);
  EXPECT_NE(unknown.status().message().find("30.0"), std::string::npos);
  EXPECT_NE(unknown.status().message().find("--unit"), std::string::npos);
}

TEST(Units, StatedUnitsWinAndBvhRefusesThem) {
  const Motion motion = RigOfHeight(30);
  MotionFileOptions options;
  options.unit = "cmu";
  EXPECT_NEAR(interchange::ResolveUnit(motion, MotionFileFormat::kGltf, options, "a")->scale,
              0.0254 / 0.45, 1e-15);
  EXPECT_FALSE(interchange::ResolveUnit(motion, MotionFileFormat::kBvh, options, "a").ok());
  options.unit = "furlong";
  EXPECT_FALSE(interchange::ResolveUnit(motion, MotionFileFormat::kGltf, options, "a").ok());
  options.unit.clear();
  options.scale = 0.25;
  EXPECT_EQ(interchange::ResolveUnit(motion, MotionFileFormat::kCsv, options, "a")->scale, 0.25);
  // npz/CSV without a rule keep the source's units and say what they are, if known.
  auto npz = interchange::ResolveUnit(motion, MotionFileFormat::kNpz, {}, "a");
  EXPECT_EQ(npz->scale, 1.0);
  EXPECT_TRUE(std::isnan(npz->metres_per_unit));
  EXPECT_EQ(
      interchange::ResolveUnit(RigOfHeight(170), MotionFileFormat::kNpz, {}, "a")->metres_per_unit,
      0.01);
}

TEST(Csv, PositionsHaveANamedColumnPerAxisAndEqualTheForwardKinematics) {
  const Motion motion = RigOfHeight(2);
  auto csv = interchange::EncodeCsv(motion, {}, {1.0, "m", 1.0});
  ASSERT_TRUE(csv.ok());
  std::vector<Vec3> world(4);
  ASSERT_TRUE(ComputeWorldPoses(motion, {{0, 2}, {}}, {world, {}}).ok());
  char expected_row[256];
  std::snprintf(expected_row, sizeof expected_row, "1,0.5,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                world[2].x, world[2].y, world[2].z, world[3].x, world[3].y, world[3].z);
  const size_t header_end = csv->find('\n') + 1;
  EXPECT_EQ(csv->substr(0, header_end), "frame,time,Hips.x,Hips.y,Hips.z,Head.x,Head.y,Head.z\n");
  const size_t row_1 = csv->find('\n', header_end) + 1;
  EXPECT_EQ(csv->substr(row_1), expected_row);
}

TEST(Csv, RotationsListQuaternionsThenTranslationsAndQuoteOddNames) {
  auto document = ReadBvh(
      "HIERARCHY\nROOT \"a,b\"\n{\n OFFSET 0 0 0\n CHANNELS 4 Xposition Yposition Zposition "
      "Zrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n"
      "1 2 3 0\n");
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  MotionFileOptions options;
  options.csv = CsvContent::kRotations;
  auto csv = interchange::EncodeCsv(document->motion, options, {2.0, "scale", 1.0});
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(*csv,
            "frame,time,\"\"\"a,b\"\".w\",\"\"\"a,b\"\".x\",\"\"\"a,b\"\".y\",\"\"\"a,b\"\".z\","
            "\"\"\"a,b\"\".tx\",\"\"\"a,b\"\".ty\",\"\"\"a,b\"\".tz\"\n"
            "0,0,1,0,0,0,2,4,6\n");
}

}  // namespace
}  // namespace mocapdb::testing
