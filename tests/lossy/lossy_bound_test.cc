// The law of the lossy encoding (spec/format.md 5.3.1): on every shape of
// motion and in every layout, every joint's virtual-vertex error in every
// frame is within the bound, by a forward kinematics of the test's own; and
// the record says what was measured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mocapdb/database.h"
#include "tests/lossy/lossy_test_support.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

constexpr LossyShape kShapes[] = {LossyShape::kDeepChain, LossyShape::kLongOffsets,
                                  LossyShape::kFastSpins, LossyShape::kConstantJoints,
                                  LossyShape::kBranchy};

Layout LossyLayout(const std::string& mode, const std::string& compression) {
  Layout layout = MakeLayout(mode);
  EXPECT_TRUE(ParseCompression(compression, &layout).ok()) << compression;
  return layout;
}

// Stores `motion` lossy and checks the law on what Get returns.
void ExpectWithinBound(const Motion& motion, const std::string& mode, double bound, double shell,
                       const std::string& what) {
  TempDir dir;
  auto db = OpenWriter(dir / "lossy.mocapdb");
  ASSERT_NE(db, nullptr);
  const std::string compression =
      "lossy:" + std::to_string(bound) + "u:" + std::to_string(shell) + "u";
  Status put = db->Put("m", motion, LossyLayout(mode, compression));
  ASSERT_TRUE(put.ok()) << what << ": " << put.ToString();
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("m");
  ASSERT_TRUE(ref.ok());
  EXPECT_EQ(ref->layout().compression, Compression::kLossy);
  auto decoded = db->ReadMotion(*ref, FrameRange{0, motion.frame_count});
  ASSERT_TRUE(decoded.ok()) << what << ": " << decoded.status().ToString();
  auto info = db->LossyError(*ref);
  ASSERT_TRUE(info.ok() && info->has_value()) << what;
  const LossyErrorInfo& stored = **info;
  EXPECT_FLOAT_EQ(stored.bound, bound);
  EXPECT_FLOAT_EQ(stored.shell, shell);
  EXPECT_FALSE(stored.inherited);

  const std::vector<double> errors = VirtualVertexErrors(motion, *decoded, shell);
  ASSERT_EQ(errors.size(), size_t{motion.frame_count} * motion.joint_count());
  // The encoder's binary64 and the test's differ by rounding only.
  const double slack = 1e-9 * (1.0 + bound);
  double worst = 0.0;
  for (size_t i = 0; i < errors.size(); ++i) {
    ASSERT_LE(errors[i], stored.bound + slack)
        << what << ": frame " << i / motion.joint_count() << ", joint " << i % motion.joint_count();
    worst = std::max(worst, errors[i]);
  }
  EXPECT_NEAR(stored.max_error, worst, 1e-6 * bound + 1e-9) << what;
  EXPECT_LE(stored.p99_error, stored.max_error) << what;
}

TEST(LossyBound, EveryJointOfEveryShapeWithinTheBoundInEveryFrame) {
  for (LossyShape shape : kShapes) {
    const Motion motion = LossyShapeMotion(shape, 101, 7);
    for (double bound : {0.001, 0.05}) {
      ExpectWithinBound(motion, "full", bound, 3.0,
                        ShapeName(shape) + " bound " + std::to_string(bound));
    }
  }
}

TEST(LossyBound, EveryLayoutKeepsTheBound) {
  const Motion motion = LossyShapeMotion(LossyShape::kBranchy, 77, 11);
  for (const char* mode :
       {"full", "frame:1", "frame:10", "frame:40", "joint", "joint-frame:1", "joint-frame:7"}) {
    ExpectWithinBound(motion, mode, 0.01, 3.0, mode);
  }
}

TEST(LossyBound, RandomMotionsWithConstantAndTranslatedColumnsKeepTheBound) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Motion motion =
        RandomMotion(seed, {.min_joints = 1, .max_joints = 14, .min_frames = 1, .max_frames = 90});
    ExpectWithinBound(motion, seed % 2 == 0 ? "joint" : "frame:20", 0.02, 1.5,
                      "random seed " + std::to_string(seed));
  }
}

TEST(LossyBound, ALargeShellAndATightBoundStillHold) {
  const Motion motion = LossyShapeMotion(LossyShape::kLongOffsets, 48, 3);
  ExpectWithinBound(motion, "full", 1e-4, 50.0, "long offsets, tight");
}

TEST(LossyBound, ALooseBoundStoresFewerBytesThanATightOne) {
  const Motion motion = LossyShapeMotion(LossyShape::kDeepChain, 480, 5);
  auto size_at = [&](const std::string& compression) {
    TempDir dir;
    auto db = OpenWriter(dir / "size.mocapdb");
    EXPECT_TRUE(db->Put("m", motion, LossyLayout("full", compression)).ok());
    EXPECT_TRUE(db->Commit().ok());
    return db->Stats().file_bytes;
  };
  const uint64_t lossless = [&] {
    TempDir dir;
    auto db = OpenWriter(dir / "size.mocapdb");
    EXPECT_TRUE(db->Put("m", motion, MakeLayout("full", "zstd:3")).ok());
    EXPECT_TRUE(db->Commit().ok());
    return db->Stats().file_bytes;
  }();
  const uint64_t tight = size_at("lossy:0.0001u:3u");
  const uint64_t loose = size_at("lossy:0.1u:3u");
  EXPECT_LT(loose, tight);
  EXPECT_LT(loose, lossless);
}

}  // namespace
}  // namespace mocapdb::testing
