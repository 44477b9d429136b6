// Bad BVH input: every case is a clean error naming line and column, never a
// crash, an assert or an allocation sized by a declared count.
#include <gtest/gtest.h>

#include "mocapdb/bvh_reader.h"
#include "tests/bvh/bvh_test_texts.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::kMinimalBvh;
using testing::Replace;
using testing::WithLineBreaks;

std::string ErrorOf(const std::string& text, const BvhReadOptions& options = {}) {
  auto document = ReadBvh(text, options);
  EXPECT_FALSE(document.ok()) << "parsed without error";
  if (document.ok()) return "";
  EXPECT_TRUE(document.status().IsInvalidArgument()) << document.status().ToString();
  return std::string(document.status().message());
}

// kMinimalBvh up to and excluding the first occurrence of `marker`.
std::string CutBefore(const std::string& marker) {
  std::string text = kMinimalBvh;
  return text.substr(0, text.find(marker));
}

TEST(BvhErrors, EmptyAndBlankInput) {
  EXPECT_EQ(ErrorOf(""), "<bvh>:1:1: empty input, expected HIERARCHY");
  EXPECT_EQ(ErrorOf("  \n\r\n"), "<bvh>:3:1: empty input, expected HIERARCHY");
}

TEST(BvhErrors, BinaryInputIsQuotedSafely) {
  std::string elf(
      "\x7f"
      "ELF\x02\x01\x01\0\0\0\0\0",
      12);
  EXPECT_EQ(
      ErrorOf(elf),
      "<bvh>:1:1: expected HIERARCHY, found '\\x7FELF\\x02\\x01\\x01\\x00\\x00\\x00\\x00\\x00'");
  std::string noise;
  for (int i = 0; i < 4096; ++i) noise += static_cast<char>((i * 7919) % 256);
  EXPECT_EQ(ErrorOf(noise).rfind("<bvh>:1:1: expected HIERARCHY, found '", 0), 0u);
}

TEST(BvhErrors, TruncatedInsideHierarchy) {
  EXPECT_EQ(ErrorOf(CutBefore(" 0\n    CHANNELS 3")),
            "<bvh>:8:16: expected 3 numbers after OFFSET, found the end of input");
  EXPECT_EQ(ErrorOf(CutBefore("    End Site")),
            "<bvh>:10:1: unexpected end of input inside joint 'Chest' (opened at line 6)");
  EXPECT_EQ(ErrorOf(CutBefore("MOTION")),
            "<bvh>:16:1: unexpected end of input, expected ROOT or MOTION");
}

TEST(BvhErrors, TruncatedInsideFrame) {
  EXPECT_EQ(ErrorOf(CutBefore("0 0 0 45\n")),
            "<bvh>:20:12: unexpected end of input in frame index 1: 5 of 9 values (truncated?)");
}

TEST(BvhErrors, GluedNumbers) {
  std::string text = Replace(kMinimalBvh, "0 90 0 0 0 45", "0 90 0.0-7.5 0 0 45");
  const std::string expected = "<bvh>:20:12: malformed number '0.0-7.5' (numbers glued together?)";
  EXPECT_EQ(ErrorOf(text), expected);
  EXPECT_EQ(ErrorOf(WithLineBreaks(text, "\r\n")), expected);
  EXPECT_EQ(ErrorOf(WithLineBreaks(text, "\r")), expected);
}

TEST(BvhErrors, NonNumericAndNonFiniteValues) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "4 5 6", "4 abc 6")),
            "<bvh>:20:3: expected a finite number, found 'abc'");
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e400", "-1e999", "0x10"}) {
    std::string message = ErrorOf(Replace(kMinimalBvh, "4 5 6 0", std::string("4 5 6 ") + bad));
    EXPECT_EQ(message.rfind("<bvh>:20:7: ", 0), 0u) << bad << ": " << message;
  }
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "4 5 ", std::string("4 5 \0 ", 6))),
            "<bvh>:20:5: expected a finite number, found '\\x00'");
}

// Finite as a double, infinite as the float32 they are stored as: refused
// where they stand instead of becoming inf (and "OFFSET inf" on export).
TEST(BvhErrors, ValuesBeyondTheFloat32RangeAreRefused) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "4 5 6", "4 1e39 6")),
            "<bvh>:20:3: value '1e39' is outside the float32 range (values are stored as finite "
            "float32)");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "0 90 0 0 0 45", "0 90 0 0 0 -1e308")),
            "<bvh>:20:18: value '-1e308' is outside the float32 range (values are stored as "
            "finite float32)");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "OFFSET 0 10 0", "OFFSET 0 1e308 0")),
            "<bvh>:8:14: OFFSET value '1e308' is outside the float32 range (values are stored "
            "as finite float32)");
  // The largest float32 itself is a value like any other.
  EXPECT_TRUE(ReadBvh(Replace(kMinimalBvh, "4 5 6", "4 3.4028234e38 6")).ok());
}

TEST(BvhErrors, DuplicateJointNamesAreRefused) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "JOINT Chest", "JOINT Hips")),
            "<bvh>:6:9: duplicate joint name 'Hips' (first declared at line 2)");
  // Case matters, and End Site names are not joint names.
  EXPECT_TRUE(ReadBvh(Replace(kMinimalBvh, "JOINT Chest", "JOINT hips")).ok());
  EXPECT_TRUE(ReadBvh(Replace(kMinimalBvh, "End Site", "End Site Hips")).ok());
}

TEST(BvhErrors, WrongValueCountPerFrame) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "0 0 0 45", "0 0 0 45 1")),
            "<bvh>:20:21: frame index 1 has more than 9 values");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "1 2 3 30 0 0 0 0 0", "1 2 3 30 0 0 0 0")),
            "<bvh>:19:17: frame index 0 has 8 of 9 values");
}

TEST(BvhErrors, ChannelsOutOfRangeUnknownOrRepeated) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "CHANNELS 3", "CHANNELS 7")),
            "<bvh>:9:14: CHANNELS 7: a joint has 0 to 6 channels");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "CHANNELS 3", "CHANNELS -3")),
            "<bvh>:9:14: expected a channel count after CHANNELS, found '-3'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "3 Zrotation", "3 Zrot")),
            "<bvh>:9:16: expected 3 channel names after CHANNELS, found 'Zrot'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "3 Zrotation Yrotation Xrotation",
                            "3 Zrotation Yrotation Zrotation")),
            "<bvh>:9:36: channel Zrotation repeated");
}

TEST(BvhErrors, HugeDeclaredFrameCountWithoutData) {
  std::string text = CutBefore("1 2 3 30");
  text = Replace(text, "Frames: 2", "Frames: 99999999999");
  EXPECT_EQ(ErrorOf(text),
            "<bvh>:17:9: Frames: declares 99999999999 frames but no frame data follows "
            "(truncated?)");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "Frames: 2", "Frames: 999999999999999999999999")),
            "<bvh>:17:9: expected a frame count after Frames:, found '999999999999999999999999'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "Frames: 2", "Frames: abc")),
            "<bvh>:17:9: expected a frame count after Frames:, found 'abc'");
}

TEST(BvhErrors, HierarchyDeeperThanTheLimit) {
  constexpr int kDepth = 20000;
  std::string text = "HIERARCHY\n";
  for (int j = 0; j < kDepth; ++j) {
    text += (j == 0 ? "ROOT J" : "JOINT J") + std::to_string(j) +
            "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  }
  for (int j = 0; j < kDepth; ++j) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int j = 0; j < kDepth; ++j) text += "1 ";
  EXPECT_EQ(ErrorOf(text), "<bvh>:4002:1: hierarchy deeper than 1000 levels");
}

TEST(BvhErrors, MoreJointsThanTheLimit) {
  BvhReadOptions options;
  options.max_joints = 1;
  EXPECT_EQ(ErrorOf(kMinimalBvh, options), "<bvh>:6:3: more than 1 joints");
}

TEST(BvhErrors, BrokenStructure) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "  {\n    OFFSET 0 10 0", "    OFFSET 0 10 0")),
            "<bvh>:7:5: expected '{', found 'OFFSET'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "JOINT Chest", "BONE Chest")),
            "<bvh>:6:3: expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint 'Hips', "
            "found 'BONE'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "JOINT Chest", "JOINT")), "<bvh>:6:8: JOINT needs a name");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "      OFFSET 0 5 0\n", "")),
            "<bvh>:12:5: the End Site of joint 'Chest' has no OFFSET");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "OFFSET 0 10 0", "OFFSET 0 10 0 OFFSET 1 1 1")),
            "<bvh>:8:19: joint 'Chest' has a second OFFSET");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "OFFSET 0 10 0", "OFFSET 0 1x 0")),
            "<bvh>:8:14: expected 3 numbers after OFFSET, found '1x'");
  EXPECT_EQ(ErrorOf("HIERARCHY\nMOTION\n"), "<bvh>:2:1: no ROOT before MOTION");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "End Site", "End Sight")),
            "<bvh>:10:9: expected 'Site' after 'End'");
}

TEST(BvhErrors, BadMotionHeader) {
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "Frame Time: 0.0083333", "Frame Time: -1")),
            "<bvh>:18:13: expected a non-negative frame time, found '-1'");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "0.0083333", "0.0083333 x")),
            "<bvh>:18:23: unexpected 'x' after the frame time");
  EXPECT_EQ(ErrorOf(Replace(kMinimalBvh, "Frames: 2", "Frams: 2")),
            "<bvh>:17:1: expected 'Frames:', found 'Frams:'");
}

TEST(BvhErrors, FileErrorsNameThePath) {
  testing::TempDir dir;
  auto missing = ReadBvhFile((dir / "missing.bvh").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(missing.status().IsNotFound());  // base/input_file: ENOENT is NotFound
  EXPECT_NE(missing.status().message().find("missing.bvh"), std::string_view::npos);

  std::string path = (dir / "glued.bvh").string();
  testing::WriteFileOrDie(path, Replace(kMinimalBvh, "0 90 0 0 0 45", "0 90 0.0-7.5 0 0 45"));
  auto glued = ReadBvhFile(path);
  ASSERT_FALSE(glued.ok());
  EXPECT_EQ(glued.status().message(),
            path + ":20:12: malformed number '0.0-7.5' (numbers glued together?)");
}

// Every prefix of a valid file is either a valid file (cut at a frame line
// end) or a clean error: never a crash.
TEST(BvhErrors, EveryTruncationIsCleanErrorOrShorterMotion) {
  const std::string full = kMinimalBvh;
  for (size_t size = 0; size < full.size(); ++size) {
    auto document = ReadBvh(full.substr(0, size));
    if (document.ok()) {
      EXPECT_LE(document->motion.frame_count, 2u);
      EXPECT_GE(document->motion.frame_count, 1u);
    } else {
      EXPECT_EQ(document.status().message().rfind("<bvh>:", 0), 0u);
    }
  }
}

}  // namespace
}  // namespace mocapdb
