// A damaged or truncated file never crashes a reader and never yields wrong
// numbers: every byte flip and truncation either leaves the data readable and
// exact, or gives a clean Corruption (spec/format.md sections 6.4 and 11).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <random>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

using State = std::map<std::string, Motion>;

// A database written in two commits, so both superblock slots hold a state.
struct Fixture {
  std::string bytes;
  std::map<uint64_t, State> states;  // by generation
};

Fixture MakeFixture(const std::filesystem::path& path) {
  Fixture fixture;
  auto db = OpenWriter(path);
  State state;
  RandomMotionOptions options{2, 5, 1, 60, 0.3};
  const char* layouts[] = {"full", "frame:8", "joint", "joint-frame:5"};
  for (int i = 0; i < 4; ++i) {
    Motion motion = RandomMotion(500 + i, options);
    EXPECT_TRUE(db->Put(NumberedKey("m", i), motion, MakeLayout(layouts[i])).ok());
    state[NumberedKey("m", i)] = motion;
  }
  std::string section = "phase index bytes";
  EXPECT_TRUE(
      db->PutSection("phases", std::as_bytes(std::span<const char>(section.data(), section.size())))
          .ok());
  EXPECT_TRUE(db->Commit().ok());
  fixture.states[db->Stats().generation] = state;
  Motion replaced = RandomMotion(600, options);
  EXPECT_TRUE(db->Put("m1", replaced, MakeLayout("full", "zstd:3"), true).ok());
  state["m1"] = replaced;
  Motion added = RandomMotion(601, options);
  EXPECT_TRUE(db->Put("z", added, MakeLayout("frame:4", "zstd:1")).ok());
  state["z"] = added;
  EXPECT_TRUE(db->Commit().ok());
  fixture.states[db->Stats().generation] = state;
  db.reset();
  fixture.bytes = ReadFileOrDie(path);
  return fixture;
}

// Opens `path` and reads everything; fails the test on wrong numbers.
// Returns true if every motion read back intact.
bool ReadEverything(const std::filesystem::path& path, const Fixture& fixture,
                    const std::string& what) {
  auto db = Database::Open(path.string());
  if (!db.ok()) {
    EXPECT_FALSE(db.status().message().empty()) << what;
    return false;
  }
  uint64_t generation = (*db)->Stats().generation;
  auto state = fixture.states.find(generation);
  if (state == fixture.states.end()) {
    ADD_FAILURE() << what << ": opened an unknown generation " << generation;
    return false;
  }
  bool intact = true;
  for (const auto& [key, expected] : state->second) {
    auto ref = (*db)->Find(key);
    if (!ref.ok()) {
      EXPECT_TRUE(ref.status().IsCorruption() || ref.status().IsNotFound()) << what;
      intact = false;
      continue;
    }
    auto motion = (*db)->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
    if (!motion.ok()) {
      EXPECT_TRUE(motion.status().IsCorruption()) << what << ": " << motion.status().ToString();
      intact = false;
      continue;
    }
    // The one thing that must never happen: numbers from a damaged file.
    if (motion->frame_count != expected.frame_count) {
      ADD_FAILURE() << what << ": wrong frame count for " << key;
      return false;
    }
    EXPECT_TRUE(std::equal(motion->rotations.begin(), motion->rotations.end(),
                           expected.rotations.begin(), expected.rotations.end(),
                           [](const Quat& a, const Quat& b) { return SameBits(a, b); }))
        << what << ": wrong rotations for " << key;
    EXPECT_TRUE(std::equal(motion->translations.begin(), motion->translations.end(),
                           expected.translations.begin(), expected.translations.end(),
                           [](const Vec3& a, const Vec3& b) { return SameBits(a, b); }))
        << what << ": wrong translations for " << key;
    EXPECT_EQ(motion->frame_time, expected.frame_time) << what;
    // Views verify nothing but must stay inside the map.
    for (uint32_t j = 0; j < ref->joint_count(); ++j) {
      auto view = (*db)->Rotations(*ref, j, FrameRange{0, ref->frame_count()});
      if (!view.ok()) continue;
      float sum = 0;
      for (uint32_t f = 0; f < view->size(); ++f) sum += (*view)[f].w;
      EXPECT_FALSE(sum < -1e30f);
    }
  }
  (*db)->Keys();
  (*db)->Stats();
  (void)(*db)->Section("phases");
  std::vector<std::string> problems;
  Status check = (*db)->Check(&problems);
  if (!check.ok()) {
    EXPECT_FALSE(problems.empty()) << what;
    intact = false;
  }
  return intact;
}

TEST(Damage, ByteFlipsAnywhereGiveErrorsOrExactDataNeverWrongNumbers) {
  TempDir dir;
  Fixture fixture = MakeFixture(dir / "good.mocap");
  ASSERT_TRUE(ReadEverything(dir / "good.mocap", fixture, "undamaged"));
  std::mt19937_64 rng(77);
  int detected = 0;
  int flips = 0;
  // Every 64-byte line gets a flip at a random position; the superblocks and
  // metadata (at the start and the end) every few bytes.
  std::vector<size_t> offsets;
  for (size_t line = 0; line < fixture.bytes.size(); line += 64)
    offsets.push_back(line + rng() % 64);
  for (size_t i = 0; i < 256; i += 3) offsets.push_back(i);
  for (size_t i = 4096; i < 4096 + 256; i += 3) offsets.push_back(i);
  for (size_t i = fixture.bytes.size() > 1024 ? fixture.bytes.size() - 1024 : 0;
       i < fixture.bytes.size(); i += 5) {
    offsets.push_back(i);
  }
  for (size_t offset : offsets) {
    if (offset >= fixture.bytes.size()) continue;
    std::string bytes = fixture.bytes;
    bytes[offset] = static_cast<char>(bytes[offset] ^ (1 + rng() % 255));
    // A fresh name each time: rewriting a truncated file makes ext4 flush it on close.
    std::filesystem::path damaged = dir / NumberedKey("damaged-", offset);
    WriteFileOrDie(damaged, bytes);
    ++flips;
    if (!ReadEverything(damaged, fixture, "flip at " + std::to_string(offset))) ++detected;
    std::filesystem::remove(damaged);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(detected, flips / 4) << "most flips land in checked bytes";
}

TEST(Damage, TruncationsGiveErrorsOrAnOlderCommittedState) {
  TempDir dir;
  Fixture fixture = MakeFixture(dir / "good.mocap");
  std::mt19937_64 rng(5);
  std::vector<size_t> lengths = {0, 1, 100, 4095, 4096, 4097, 8191, 8192, 8193};
  for (int i = 0; i < 60; ++i) lengths.push_back(rng() % fixture.bytes.size());
  for (size_t length : lengths) {
    std::filesystem::path truncated = dir / NumberedKey("truncated-", length);
    WriteFileOrDie(truncated, fixture.bytes.substr(0, length));
    ReadEverything(truncated, fixture, "truncated to " + std::to_string(length));
    std::filesystem::remove(truncated);
    if (::testing::Test::HasFailure()) break;
  }
  std::filesystem::path truncated = dir / "truncated.mocap";
  WriteFileOrDie(truncated, fixture.bytes.substr(0, fixture.bytes.size() - 64));
  auto db = Database::Open(truncated.string());
  if (db.ok()) {
    EXPECT_LT((*db)->Stats().generation, fixture.states.rbegin()->first);
  } else {
    EXPECT_NE(db.status().message().find("truncated"), std::string_view::npos)
        << db.status().ToString();
  }
}

TEST(Damage, DamageInOneMotionLeavesTheOthersReadableAndNamesThePlace) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion a = RandomMotion(1, RandomMotionOptions{4, 4, 1000, 1000, 0.0});
  Motion b = RandomMotion(2, RandomMotionOptions{4, 4, 1000, 1000, 0.0});
  ASSERT_TRUE(db->Put("a", a, MakeLayout("frame:100")).ok());
  ASSERT_TRUE(db->Put("b", b, MakeLayout("frame:100")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("a");
  ASSERT_TRUE(ref.ok());
  auto view = db->Rotations(*ref, 2, FrameRange{450, 451});
  ASSERT_TRUE(view.ok());
  db.reset();
  // Damage one rotation of motion a, joint 2, frame 450 (block 4), found via its view offset.
  std::string bytes = ReadFileOrDie(dir / "db.mocap");
  auto reader = OpenReader(dir / "db.mocap");
  auto again = reader->Find("a");
  auto map_view = reader->Rotations(*again, 2, FrameRange{0, 1000});
  auto first = reader->Rotations(*again, 0, FrameRange{0, 1});
  ASSERT_TRUE(map_view.ok() && first.ok());
  // Offsets inside one mapping: relative distance from joint 0 frame 0 is stable.
  auto distance = reinterpret_cast<const char*>(map_view->Pointer(450)) -
                  reinterpret_cast<const char*>(first->Pointer(0));
  auto sb_free = ReadFileOrDie(dir / "db.mocap");
  size_t base = sb_free.find(std::string(reinterpret_cast<const char*>(&a.rotation(0, 0)), 16));
  ASSERT_NE(base, std::string::npos);
  reader.reset();
  bytes[base + distance] ^= 0x40;
  WriteFileOrDie(dir / "db.mocap", bytes);
  auto damaged = OpenReader(dir / "db.mocap");
  auto damaged_a = damaged->Find("a");
  ASSERT_TRUE(damaged_a.ok());
  std::vector<Quat> rotations(10 * 4);
  GetRequest request;
  request.frames = FrameRange{440, 450};  // same block 4: its chunk is verified whole
  Status status = damaged->Get(*damaged_a, request, PoseBuffer{rotations, {}, {}});
  ASSERT_TRUE(status.IsCorruption()) << status.ToString();
  EXPECT_NE(status.message().find("motion 'a'"), std::string_view::npos) << status.ToString();
  EXPECT_NE(status.message().find("column 2 block 4"), std::string_view::npos) << status.ToString();
  EXPECT_NE(status.message().find("offset "), std::string_view::npos);
  EXPECT_TRUE(std::isnan(rotations[0].w)) << "a failed get leaves no numbers behind";
  // Other blocks and joints of a, and all of b, read fine.
  request.frames = FrameRange{0, 400};
  rotations.resize(400 * 4);
  EXPECT_TRUE(damaged->Get(*damaged_a, request, PoseBuffer{rotations, {}, {}}).ok());
  std::vector<uint32_t> joints = {0, 1, 3};
  request.frames = FrameRange{400, 500};
  request.joints = joints;
  rotations.resize(100 * 3);
  EXPECT_TRUE(damaged->Get(*damaged_a, request, PoseBuffer{rotations, {}, {}}).ok());
  auto damaged_b = damaged->Find("b");
  ASSERT_TRUE(damaged_b.ok());
  auto motion_b = damaged->ReadMotion(*damaged_b, FrameRange{0, 1000});
  ASSERT_TRUE(motion_b.ok());
  ExpectSameFrames(b, FrameRange{0, 1000}, *motion_b);
  std::vector<std::string> problems;
  EXPECT_TRUE(damaged->Check(&problems).IsCorruption());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("column 2 block 4"), std::string::npos);
}

TEST(Damage, AVerifyingRangeReadChecksOnlyTheStripesThatHoldIt) {
  // FullAccess keeps one 1,000-frame chunk per column; version 2 checksums it
  // in stripes of 256 frames, so damage at frame 600 (stripe 2) spoils only
  // the reads that need frames 512-767.
  TempDir dir;
  Motion a = RandomMotion(3, RandomMotionOptions{3, 3, 1000, 1000, 0.0});
  {
    auto db = OpenWriter(dir / "db.mocap");
    ASSERT_TRUE(db->Put("a", a, MakeLayout("full")).ok());
    ASSERT_TRUE(db->Commit().ok());
  }
  std::string bytes = ReadFileOrDie(dir / "db.mocap");
  const std::string quat(reinterpret_cast<const char*>(&a.rotation(600, 1)), sizeof(Quat));
  size_t at = bytes.find(quat);
  ASSERT_NE(at, std::string::npos);
  bytes[at] ^= 0x01;
  WriteFileOrDie(dir / "db.mocap", bytes);

  auto db = OpenReader(dir / "db.mocap");
  auto ref = db->Find("a");
  ASSERT_TRUE(ref.ok());
  auto read = [&](FrameRange frames, std::vector<Quat>* rotations) {
    rotations->assign(size_t{frames.size()} * 3, Quat{});
    GetRequest request;
    request.frames = frames;
    return db->Get(*ref, request, PoseBuffer{*rotations, {}, {}});
  };
  std::vector<Quat> rotations;
  for (FrameRange good : {FrameRange{0, 512}, FrameRange{768, 1000}, FrameRange{300, 500}}) {
    ASSERT_TRUE(read(good, &rotations).ok()) << good.begin;
    for (uint32_t f = good.begin; f < good.end; ++f) {
      for (uint32_t j = 0; j < 3; ++j) {
        ASSERT_TRUE(SameBits(rotations[(f - good.begin) * 3 + j], a.rotation(f, j))) << f;
      }
    }
  }
  for (FrameRange bad : {FrameRange{600, 601}, FrameRange{500, 520}, FrameRange{0, 1000}}) {
    Status status = read(bad, &rotations);
    ASSERT_TRUE(status.IsCorruption()) << bad.begin << ": " << status.ToString();
    EXPECT_NE(status.message().find("column 1 block 0 frames 512:768"), std::string_view::npos)
        << status.ToString();
  }
  std::vector<std::string> problems;
  EXPECT_TRUE(db->Check(&problems).IsCorruption());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("frames 512:768"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace mocapdb::testing
