// The golden database of format version 1 (tests/data/golden-v1.mocapdb): it
// must be read, with these exact numbers, by every future mocapdb. Never
// regenerate it for a new version; add golden-v2 beside it.
//
// To (re)create it, once, for version 1 only:
//   engine_tests --gtest_also_run_disabled_tests --gtest_filter='Golden.DISABLED_Write*'
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/database.h"
#include "format/file_format.h"
#include "tests/engine/engine_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr uint32_t kFrames = 25;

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

Motion GoldenMotion() {
  Motion motion;
  motion.skeleton = ThreeJointSkeleton();
  motion.frame_count = kFrames;
  motion.frame_time = 1.0 / 120;
  for (uint32_t f = 0; f < kFrames; ++f) {
    for (uint32_t j = 0; j < 3; ++j) motion.rotations.push_back(GoldenRotation(f, j));
    motion.translations.push_back(GoldenRoot(f));
  }
  return motion;
}

const char* const kKeys[] = {"golden-full", "golden-joint-frame", "golden-zstd"};
const char* const kModes[] = {"full", "joint-frame:4", "frame:5"};
const char* const kCompression[] = {"none", "none", "zstd:3"};

std::filesystem::path GoldenPath() { return TestDataDir() / "golden-v1.mocapdb"; }

TEST(Golden, DISABLED_WriteGoldenV1) {
  std::filesystem::remove(GoldenPath());
  auto db = OpenWriter(GoldenPath());
  ASSERT_NE(db, nullptr);
  Motion motion = GoldenMotion();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(db->Put(kKeys[i], motion, MakeLayout(kModes[i], kCompression[i])).ok());
  }
  std::string notes = "mocapdb golden database, format version 1";
  ASSERT_TRUE(db->PutSection("notes", std::as_bytes(std::span<const char>(notes.data(), notes.size()))).ok());
  ASSERT_TRUE(db->Commit().ok());
}

TEST(Golden, VersionOneDatabaseReadsWithItsExactNumbers) {
  auto db = OpenReader(GoldenPath());
  ASSERT_NE(db, nullptr) << "missing " << GoldenPath();
  std::string header = ReadFileOrDie(GoldenPath()).substr(4096, 12);
  uint32_t version = 0;
  std::memcpy(&version, header.data() + 8, 4);
  EXPECT_EQ(version, static_cast<uint32_t>(file_format::FormatVersion::kV1));
  EXPECT_TRUE(db->Check().ok());
  EXPECT_EQ(db->Keys(), (std::vector<std::string>{"golden-full", "golden-joint-frame", "golden-zstd"}));
  for (int i = 0; i < 3; ++i) {
    auto ref = db->Find(kKeys[i]);
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    EXPECT_EQ(LayoutName(ref->layout), LayoutName(MakeLayout(kModes[i], kCompression[i])));
    EXPECT_EQ(ref->frame_time, 1.0 / 120);
    auto motion = db->ReadMotion(*ref, FrameRange{0, kFrames});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    ExpectSameFrames(GoldenMotion(), FrameRange{0, kFrames}, *motion);
    EXPECT_EQ(motion->skeleton->joint(2).name, "Head");
  }
  auto notes = db->Section("notes");
  ASSERT_TRUE(notes.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(notes->data()), notes->size()),
            "mocapdb golden database, format version 1");
}

}  // namespace
}  // namespace mocapdb::testing
