// The golden databases (tests/data/golden-v<N>.mocapdb): each must be read,
// with these exact numbers, by every future mocapdb. Never regenerate one for
// a later version; add golden-v<N+1> beside it. golden-v1 was written by
// version 1 of the writer, which no longer exists; golden-v2 adds motions long
// enough to carry several checksum stripes per chunk; golden-v3 adds warnings,
// golden-v4 lossy motions.
//
// To create the file of the latest version, once:
//   engine_tests --gtest_also_run_disabled_tests --gtest_filter='Golden.DISABLED_Write*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint32_t kFramesV1 = 25;
constexpr uint32_t kFramesV2 = 600;

// Values exact in binary32, so the expectation is bit-exact on any platform.
// Joint 2 is constant (stored once).
Quat GoldenRotation(uint32_t f, uint32_t j) {
  float g = j == 2 ? 0.0f : static_cast<float>(f);
  float jf = static_cast<float>(j);
  return Quat{1.0f - (g + jf) / 256.0f, (g * 3 + jf) / 1024.0f, -(g + 2 * jf) / 512.0f, jf / 8.0f};
}
Vec3 GoldenRoot(uint32_t f) {
  return Vec3{static_cast<float>(f) * 0.5f, 90.25f, -static_cast<float>(f) * 0.125f};
}

Motion GoldenMotion(uint32_t frames) {
  Motion motion;
  motion.skeleton = ThreeJointSkeleton();
  motion.frame_count = frames;
  motion.frame_time = 1.0 / 120;
  for (uint32_t f = 0; f < frames; ++f) {
    for (uint32_t j = 0; j < 3; ++j) motion.rotations.push_back(GoldenRotation(f, j));
    motion.translations.push_back(GoldenRoot(f));
  }
  return motion;
}

struct GoldenMotionSpec {
  const char* key;
  const char* mode;
  const char* compression;
};
constexpr GoldenMotionSpec kV1Motions[] = {{"golden-full", "full", "none"},
                                           {"golden-joint-frame", "joint-frame:4", "none"},
                                           {"golden-zstd", "frame:5", "zstd:3"}};
constexpr GoldenMotionSpec kV2Motions[] = {{"golden-full", "full", "none"},
                                           {"golden-frame", "frame:300", "none"},
                                           {"golden-joint", "joint", "none"},
                                           {"golden-joint-frame", "joint-frame:4", "none"},
                                           {"golden-zstd", "frame:5", "zstd:3"}};

std::string NotesOf(int version) {
  return "mocapdb golden database, format version " + std::to_string(version);
}

uint32_t FormatVersionOf(const std::filesystem::path& path) {
  std::string header = ReadFileOrDie(path).substr(4096, 12);
  uint32_t version = 0;
  std::memcpy(&version, header.data() + 8, 4);
  return version;
}

// Version 4's lossy motions, each stored beside its decoded numbers as they
// were when the file was written (KEY.decoded, uncompressed): a later decoder
// must give those numbers bit for bit.
constexpr GoldenMotionSpec kV4LossyMotions[] = {
    {"golden-lossy-full", "full", "lossy:0.0005u:0.5u"},
    {"golden-lossy-frame", "frame:5", "lossy:0.002u:0.5u"},
    {"golden-lossy-joint", "joint", "lossy:0.01u:2u"}};

// Reads every motion of a golden file and checks its exact numbers.
template <size_t kCount>
void ExpectGolden(const std::filesystem::path& path, const GoldenMotionSpec (&motions)[kCount],
                  uint32_t frames, int version, std::vector<std::string> other_keys = {}) {
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr) << "missing " << path;
  EXPECT_EQ(FormatVersionOf(path), static_cast<uint32_t>(version));
  EXPECT_TRUE(db->Check().ok());
  std::vector<std::string> keys = std::move(other_keys);
  for (const GoldenMotionSpec& spec : motions) keys.push_back(spec.key);
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(db->Keys(), keys);
  for (const GoldenMotionSpec& spec : motions) {
    auto ref = db->Find(spec.key);
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    EXPECT_EQ(LayoutName(ref->layout()), LayoutName(MakeLayout(spec.mode, spec.compression)));
    EXPECT_EQ(ref->frame_time(), 1.0 / 120);
    auto motion = db->ReadMotion(*ref, FrameRange{0, frames});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    ExpectSameFrames(GoldenMotion(frames), FrameRange{0, frames}, *motion);
    EXPECT_EQ(motion->skeleton->joint(2).name, "Head");
    // A verified read inside one part of the chunks (a stripe, in version 2).
    FrameRange some{frames / 2, frames / 2 + 3};
    auto part = db->ReadMotion(*ref, some);
    ASSERT_TRUE(part.ok()) << part.status().ToString();
    ExpectSameFrames(GoldenMotion(frames), some, *part);
  }
  auto notes = db->Section("notes");
  ASSERT_TRUE(notes.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(notes->data()), notes->size()),
            NotesOf(version));
}

TEST(Golden, DISABLED_WriteGoldenV2) {
  const std::filesystem::path path = TestDataDir() / "golden-v2.mocapdb";
  std::filesystem::remove(path);
  auto db = OpenWriter(path);
  ASSERT_NE(db, nullptr);
  Motion motion = GoldenMotion(kFramesV2);
  for (const GoldenMotionSpec& spec : kV2Motions) {
    ASSERT_TRUE(db->Put(spec.key, motion, MakeLayout(spec.mode, spec.compression)).ok());
  }
  std::string notes = NotesOf(2);
  ASSERT_TRUE(
      db->PutSection("notes", std::as_bytes(std::span<const char>(notes.data(), notes.size())))
          .ok());
  ASSERT_TRUE(db->Commit().ok());
}

// Version 3 adds the warnings record (spec/format.md 3.4.1): the version 2
// motions again, each with these warnings.
const std::vector<std::string> kV3Warnings = {
    "golden.bvh:14:9: Frames: declares 601 frames but the data has 600; using 600",
    "a second warning, with UTF-8: \xc3\xa9"};

TEST(Golden, DISABLED_WriteGoldenV3) {
  const std::filesystem::path path = TestDataDir() / "golden-v3.mocapdb";
  std::filesystem::remove(path);
  auto db = OpenWriter(path);
  ASSERT_NE(db, nullptr);
  Motion motion = GoldenMotion(kFramesV2);
  for (const GoldenMotionSpec& spec : kV2Motions) {
    ASSERT_TRUE(
        db->Put(spec.key, motion, MakeLayout(spec.mode, spec.compression), false, kV3Warnings)
            .ok());
  }
  std::string notes = NotesOf(3);
  ASSERT_TRUE(
      db->PutSection("notes", std::as_bytes(std::span<const char>(notes.data(), notes.size())))
          .ok());
  ASSERT_TRUE(db->Commit().ok());
}

TEST(Golden, DISABLED_WriteGoldenV4) {
  const std::filesystem::path path = TestDataDir() / "golden-v4.mocapdb";
  std::filesystem::remove(path);
  auto db = OpenWriter(path);
  ASSERT_NE(db, nullptr);
  Motion motion = GoldenMotion(kFramesV2);
  for (const GoldenMotionSpec& spec : kV2Motions) {
    ASSERT_TRUE(
        db->Put(spec.key, motion, MakeLayout(spec.mode, spec.compression), false, kV3Warnings)
            .ok());
  }
  for (const GoldenMotionSpec& spec : kV4LossyMotions) {
    ASSERT_TRUE(db->Put(spec.key, motion, MakeLayout(spec.mode, spec.compression)).ok());
  }
  std::string notes = NotesOf(4);
  ASSERT_TRUE(
      db->PutSection("notes", std::as_bytes(std::span<const char>(notes.data(), notes.size())))
          .ok());
  ASSERT_TRUE(db->Commit().ok());
  for (const GoldenMotionSpec& spec : kV4LossyMotions) {
    auto decoded = db->ReadMotion(*db->Find(spec.key), FrameRange{0, kFramesV2});
    ASSERT_TRUE(decoded.ok());
    ASSERT_TRUE(db->Put(std::string(spec.key) + ".decoded", *decoded, MakeLayout("full")).ok());
  }
  ASSERT_TRUE(db->Commit().ok());
}

TEST(Golden, VersionFourLossyMotionsDecodeToTheirNumbersBitForBit) {
  const std::filesystem::path path = TestDataDir() / "golden-v4.mocapdb";
  std::vector<std::string> lossy_keys;
  for (const GoldenMotionSpec& spec : kV4LossyMotions) {
    lossy_keys.push_back(spec.key);
    lossy_keys.push_back(std::string(spec.key) + ".decoded");
  }
  ExpectGolden(path, kV2Motions, kFramesV2, 4, lossy_keys);
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr);
  for (const GoldenMotionSpec& spec : kV4LossyMotions) {
    auto ref = db->Find(spec.key);
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    EXPECT_EQ(LayoutName(ref->layout()), LayoutName(MakeLayout(spec.mode, spec.compression)));
    auto expected =
        db->ReadMotion(*db->Find(std::string(spec.key) + ".decoded"), FrameRange{0, kFramesV2});
    ASSERT_TRUE(expected.ok());
    auto motion = db->ReadMotion(*ref, FrameRange{0, kFramesV2});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    ExpectSameFrames(*expected, FrameRange{0, kFramesV2}, *motion);
    FrameRange some{kFramesV2 / 2, kFramesV2 / 2 + 3};
    auto part = db->ReadMotion(*ref, some);
    ASSERT_TRUE(part.ok()) << part.status().ToString();
    ExpectSameFrames(*expected, some, *part);
    auto info = db->LossyError(*ref);
    ASSERT_TRUE(info.ok() && info->has_value()) << spec.key;
    EXPECT_LE((*info)->max_error, (*info)->bound);
    EXPECT_FALSE((*info)->inherited);
  }
}

TEST(Golden, VersionThreeDatabaseReadsWithItsExactNumbersAndWarnings) {
  const std::filesystem::path path = TestDataDir() / "golden-v3.mocapdb";
  ExpectGolden(path, kV2Motions, kFramesV2, 3);
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr);
  for (const GoldenMotionSpec& spec : kV2Motions) {
    auto warnings = db->Warnings(*db->Find(spec.key));
    ASSERT_TRUE(warnings.ok()) << warnings.status().ToString();
    EXPECT_EQ(*warnings, kV3Warnings) << spec.key;
  }
}

TEST(Golden, OlderVersionsHaveNoLossyMotions) {
  for (const char* name : {"golden-v1.mocapdb", "golden-v2.mocapdb", "golden-v3.mocapdb"}) {
    auto db = OpenReader(TestDataDir() / name);
    ASSERT_NE(db, nullptr);
    for (const std::string& key : db->Keys()) {
      auto info = db->LossyError(*db->Find(key));
      ASSERT_TRUE(info.ok()) << info.status().ToString();
      EXPECT_FALSE(info->has_value()) << name << " " << key;
    }
  }
}

TEST(Golden, OlderVersionsHaveNoWarnings) {
  for (const char* name : {"golden-v1.mocapdb", "golden-v2.mocapdb"}) {
    auto db = OpenReader(TestDataDir() / name);
    ASSERT_NE(db, nullptr);
    for (const std::string& key : db->Keys()) {
      auto warnings = db->Warnings(*db->Find(key));
      ASSERT_TRUE(warnings.ok()) << warnings.status().ToString();
      EXPECT_TRUE(warnings->empty()) << name << " " << key;
    }
  }
}

TEST(Golden, VersionOneDatabaseReadsWithItsExactNumbers) {
  ExpectGolden(TestDataDir() / "golden-v1.mocapdb", kV1Motions, kFramesV1, 1);
}

TEST(Golden, VersionTwoDatabaseReadsWithItsExactNumbers) {
  ExpectGolden(TestDataDir() / "golden-v2.mocapdb", kV2Motions, kFramesV2, 2);
}

TEST(Golden, AWriterUpgradesAVersionOneFileAndKeepsItsMotions) {
  TempDir dir;
  const std::filesystem::path path = dir / "upgraded.mocapdb";
  std::filesystem::copy_file(TestDataDir() / "golden-v1.mocapdb", path);
  {
    auto db = OpenWriter(path);
    ASSERT_NE(db, nullptr);
    ASSERT_TRUE(db->Put("long", GoldenMotion(kFramesV2), MakeLayout("full")).ok());
    ASSERT_TRUE(db->Commit().ok());
  }
  EXPECT_EQ(FormatVersionOf(path), static_cast<uint32_t>(file_format::kLatest));
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr);
  EXPECT_TRUE(db->Check().ok());
  for (const GoldenMotionSpec& spec : kV1Motions) {
    auto ref = db->Find(spec.key);
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    auto motion = db->ReadMotion(*ref, FrameRange{0, kFramesV1});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    ExpectSameFrames(GoldenMotion(kFramesV1), FrameRange{0, kFramesV1}, *motion);
  }
  auto ref = db->Find("long");
  ASSERT_TRUE(ref.ok());
  auto motion = db->ReadMotion(*ref, FrameRange{500, 520});
  ASSERT_TRUE(motion.ok()) << motion.status().ToString();
  ExpectSameFrames(GoldenMotion(kFramesV2), FrameRange{500, 520}, *motion);
}

}  // namespace
}  // namespace mocapdb::testing
