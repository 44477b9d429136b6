// The central property: every layout returns exactly the numbers it was
// given, for every frame and joint, through ReadMotion, Get (both orders,
// joint subsets, frame ranges) and the zero-copy views.
#include <gtest/gtest.h>

#include <random>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

std::string Key(uint64_t i) { return NumberedKey("m", i); }

class AccessModes : public ::testing::TestWithParam<Layout> {};

TEST_P(AccessModes, ReadMotionReturnsTheSameNumbersForRandomMotions) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  ASSERT_NE(db, nullptr);
  std::vector<Motion> motions;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    motions.push_back(RandomMotion(seed * 977 + 5));
    ASSERT_TRUE(db->Put(Key(seed), motions.back(), GetParam()).ok());
  }
  ASSERT_TRUE(db->Commit().ok());
  auto reader = OpenReader(dir / "db.mocap");
  ASSERT_NE(reader, nullptr);
  for (size_t i = 0; i < motions.size(); ++i) {
    auto ref = reader->Find(Key(i));
    ASSERT_TRUE(ref.ok()) << ref.status().ToString();
    EXPECT_EQ(LayoutName(ref->layout()), LayoutName(GetParam()));
    auto motion = reader->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    ExpectSameFrames(motions[i], FrameRange{0, motions[i].frame_count}, *motion);
  }
  EXPECT_TRUE(reader->Check().ok());
}

TEST_P(AccessModes, GetOfRandomRangesAndJointSubsetsMatchesBothOrders) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  RandomMotionOptions options;
  options.min_frames = 1;
  Motion motion = RandomMotion(99, options);
  ASSERT_TRUE(db->Put("walk", motion, GetParam()).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("walk");
  ASSERT_TRUE(ref.ok());
  std::mt19937_64 rng(1);
  const uint32_t n = motion.frame_count;
  const uint32_t m = static_cast<uint32_t>(motion.joint_count());
  const uint32_t t = static_cast<uint32_t>(motion.translated_count());
  for (int trial = 0; trial < 40; ++trial) {
    uint32_t a = static_cast<uint32_t>(rng() % (n + 1));
    uint32_t b = static_cast<uint32_t>(rng() % (n + 1));
    FrameRange range{std::min(a, b), std::max(a, b)};
    std::vector<uint32_t> joints;
    uint32_t wanted = static_cast<uint32_t>(rng() % (m + 1));
    for (uint32_t i = 0; i < wanted; ++i) joints.push_back(static_cast<uint32_t>(rng() % m));
    size_t out_joints = joints.empty() ? m : joints.size();
    for (PoseOrder order : {PoseOrder::kFrameMajor, PoseOrder::kJointMajor}) {
      std::vector<Quat> rotations(range.size() * out_joints);
      std::vector<Vec3> root(range.size());
      std::vector<Vec3> translations(range.size() * t);
      GetRequest request;
      request.frames = range;
      request.joints = joints;
      request.order = order;
      request.verify_checksums = trial % 2 == 0;
      Status status = db->Get(*ref, request, PoseBuffer{rotations, root, translations});
      ASSERT_TRUE(status.ok()) << status.ToString();
      for (uint32_t f = 0; f < range.size(); ++f) {
        for (size_t i = 0; i < out_joints; ++i) {
          uint32_t joint = joints.empty() ? static_cast<uint32_t>(i) : joints[i];
          size_t at = order == PoseOrder::kFrameMajor ? f * out_joints + i : i * range.size() + f;
          ASSERT_TRUE(SameBits(rotations[at], motion.rotation(range.begin + f, joint)))
              << "frame " << range.begin + f << " joint " << joint;
        }
        ASSERT_TRUE(SameBits(root[f], motion.RootPosition(range.begin + f)));
        for (uint32_t s = 0; s < t; ++s) {
          ASSERT_TRUE(SameBits(translations[f * t + s], motion.translation(range.begin + f, s)));
        }
      }
    }
  }
}

TEST_P(AccessModes, ViewsEqualTheSourceForEveryJointAndFrame) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  if (GetParam().compression != Compression::kNone) {
    // Compressed bytes cannot be viewed in place: views are refused, never garbage.
    Motion motion = RandomMotion(1000);
    ASSERT_TRUE(db->Put("m", motion, GetParam()).ok());
    ASSERT_TRUE(db->Commit().ok());
    auto ref = db->Find("m");
    ASSERT_TRUE(ref.ok());
    EXPECT_TRUE(
        db->Rotations(*ref, 0, FrameRange{0, ref->frame_count()}).status().IsNotSupported());
    EXPECT_TRUE(
        db->Translations(*ref, 0, FrameRange{0, ref->frame_count()}).status().IsNotSupported());
    return;
  }
  for (uint64_t seed = 0; seed < 6; ++seed) {
    Motion motion = RandomMotion(seed + 1000);
    ASSERT_TRUE(db->Put("m", motion, GetParam(), /*replace=*/true).ok());
    ASSERT_TRUE(db->Commit().ok());
    auto ref = db->Find("m");
    ASSERT_TRUE(ref.ok());
    const uint32_t n = motion.frame_count;
    for (uint32_t j = 0; j < motion.joint_count(); ++j) {
      uint32_t first = n / 3;
      auto view = db->Rotations(*ref, j, FrameRange{first, n});
      ASSERT_TRUE(view.ok()) << view.status().ToString();
      ASSERT_EQ(view->size(), n - first);
      for (uint32_t i = 0; i < view->size(); ++i) {
        ASSERT_TRUE(SameBits((*view)[i], motion.rotation(first + i, j))) << "joint " << j;
        ASSERT_EQ(reinterpret_cast<uintptr_t>(view->Pointer(i)) % alignof(Quat), 0u);
      }
      for (uint32_t i = 0; i < view->size(); i += view->ContiguousFrom(i)) {
        uint32_t run = view->ContiguousFrom(i);
        ASSERT_GT(run, 0u);
        for (uint32_t k = 0; k < run; ++k) {
          const auto* p = reinterpret_cast<const std::byte*>(view->Pointer(i)) +
                          size_t{k} * view->element_stride();
          ASSERT_EQ(reinterpret_cast<const Quat*>(p), view->Pointer(i + k));
        }
      }
    }
    for (uint32_t s = 0; s < motion.translated_count(); ++s) {
      auto view = db->Translations(*ref, s, FrameRange{0, n});
      ASSERT_TRUE(view.ok());
      for (uint32_t i = 0; i < n; ++i) ASSERT_TRUE(SameBits((*view)[i], motion.translation(i, s)));
    }
  }
}

std::string Name(const ::testing::TestParamInfo<Layout>& info) {
  std::string name = LayoutName(info.param);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryLayout, AccessModes, ::testing::ValuesIn(AllLayouts()), Name);

TEST(AccessModesCompared, ByJointAndFullAccessGiveTheSameOneJointColumns) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(5, RandomMotionOptions{8, 8, 500, 500, 0.2});
  ASSERT_TRUE(db->Put("full", motion, MakeLayout("full")).ok());
  ASSERT_TRUE(db->Put("joint", motion, MakeLayout("joint")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto full = db->Find("full");
  auto joint = db->Find("joint");
  ASSERT_TRUE(full.ok() && joint.ok());
  for (uint32_t j = 0; j < 8; ++j) {
    auto a = db->Rotations(*full, j, FrameRange{0, 500});
    auto b = db->Rotations(*joint, j, FrameRange{0, 500});
    ASSERT_TRUE(a.ok() && b.ok());
    for (uint32_t f = 0; f < 500; ++f) ASSERT_TRUE(SameBits((*a)[f], (*b)[f]));
  }
}

TEST(AccessModesCompared, ConstantColumnsAreStoredOnceWithStrideZero) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(6, RandomMotionOptions{6, 6, 400, 400, 1.0});
  ASSERT_TRUE(db->Put("still", motion, MakeLayout("frame:10")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("still");
  ASSERT_TRUE(ref.ok());
  for (uint32_t j = 0; j < 6; ++j) {
    auto view = db->Rotations(*ref, j, FrameRange{0, 400});
    ASSERT_TRUE(view.ok());
    EXPECT_TRUE(view->constant());
    EXPECT_EQ(view->Pointer(0), view->Pointer(399));
  }
  // 400 frames x 6 joints would be 38 KB; stored once it is a few hundred bytes.
  EXPECT_LT(db->Stats().file_bytes, 8192u + 4096u);
}

}  // namespace
}  // namespace mocapdb::testing
