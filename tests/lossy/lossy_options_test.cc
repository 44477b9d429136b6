// The lossy option (spec/format.md 5.3.1): its spelling, and the bound
// converted to the skeleton's units by the unit rule of spec/interchange.md 2.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "mocapdb/database.h"
#include "tests/lossy/lossy_test_support.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(LossyOptions, ParsesTheBoundAndTheShellWithTheirUnits) {
  Layout layout;
  ASSERT_TRUE(ParseCompression("lossy", &layout).ok());
  EXPECT_EQ(layout.compression, Compression::kLossy);
  EXPECT_EQ(layout.lossy.error, (Length{0.01, 0.01}));
  EXPECT_EQ(layout.lossy.shell, (Length{3.0, 0.01}));
  ASSERT_TRUE(ParseCompression("lossy:0.5mm", &layout).ok());
  EXPECT_EQ(layout.lossy.error, (Length{0.5, 0.001}));
  ASSERT_TRUE(ParseCompression("LOSSY:0.002u:2in", &layout).ok());
  EXPECT_EQ(layout.lossy.error, (Length{0.002, 0.0}));
  EXPECT_EQ(layout.lossy.shell, (Length{2.0, 0.0254}));
  EXPECT_EQ(LayoutName(layout), "full+lossy");
  for (const char* bad : {"lossy:", "lossy:0.01", "lossy:-1cm", "lossy:0cm", "lossy:1parsec",
                          "lossy:1cm:", "lossyy", "lossy:nancm"}) {
    Status status = ParseCompression(bad, &layout);
    EXPECT_TRUE(status.IsInvalidArgument()) << bad;
  }
}

// The branchy test rig with every length scaled so that its rest pose is
// `height` units tall.
Motion ScaledTo(double height) {
  Motion motion = LossyShapeMotion(LossyShape::kConstantJoints, 20, 1);
  SkeletonBuilder builder;
  const Skeleton& skeleton = *motion.skeleton;
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const float y = j == 0 ? 0.0f : static_cast<float>(height / (skeleton.joint_count() - 1));
    builder.AddJoint(joint.name, joint.parent, Vec3{0, y, 0}, joint.channels);
  }
  motion.skeleton = *builder.Build();
  return motion;
}

Result<LossyErrorInfo> PutLossy(const Motion& motion, const std::string& compression,
                                double skeleton_metres_per_unit = 0.0) {
  TempDir dir;
  auto db = OpenWriter(dir / "units.mocapdb");
  Layout layout = MakeLayout("full");
  layout.lossy.skeleton_metres_per_unit = skeleton_metres_per_unit;
  MOCAPDB_RETURN_IF_ERROR(ParseCompression(compression, &layout));
  MOCAPDB_RETURN_IF_ERROR(db->Put("tall", motion, layout));
  MOCAPDB_RETURN_IF_ERROR(db->Commit());
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef ref, db->Find("tall"));
  MOCAPDB_ASSIGN_OR_RETURN(std::optional<LossyErrorInfo> info, db->LossyError(ref));
  return *info;
}

TEST(LossyOptions, AMetricBoundIsConvertedByTheDetectedUnit) {
  auto centimetres = PutLossy(ScaledTo(170), "lossy:0.01cm:3cm");
  ASSERT_TRUE(centimetres.ok()) << centimetres.status().ToString();
  EXPECT_FLOAT_EQ(centimetres->bound, 0.01f);
  EXPECT_FLOAT_EQ(centimetres->shell, 3.0f);
  EXPECT_DOUBLE_EQ(centimetres->metres_per_unit, 0.01);
  auto metres = PutLossy(ScaledTo(1.7), "lossy:0.01cm:3cm");
  ASSERT_TRUE(metres.ok()) << metres.status().ToString();
  EXPECT_FLOAT_EQ(metres->bound, 0.0001f);
  EXPECT_FLOAT_EQ(metres->shell, 0.03f);
}

TEST(LossyOptions, AnUndetectedUnitIsAnErrorUnlessGivenOrInSkeletonUnits) {
  auto undetected = PutLossy(ScaledTo(32), "lossy:0.01cm");
  ASSERT_FALSE(undetected.ok());
  EXPECT_TRUE(undetected.status().IsInvalidArgument());
  EXPECT_NE(undetected.status().message().find("'tall'"), std::string::npos);
  // 32 less the one segment whose Y the mid-chain joint's position channel replaces.
  EXPECT_NE(undetected.status().message().find("29.09"), std::string::npos)
      << undetected.status().ToString();
  auto given = PutLossy(ScaledTo(32), "lossy:0.01cm", 0.0254 / 0.45);
  ASSERT_TRUE(given.ok()) << given.status().ToString();
  EXPECT_FLOAT_EQ(given->bound, static_cast<float>(0.0001 / (0.0254 / 0.45)));
  auto units = PutLossy(ScaledTo(32), "lossy:0.004u:0.5u");
  ASSERT_TRUE(units.ok()) << units.status().ToString();
  EXPECT_FLOAT_EQ(units->bound, 0.004f);
  EXPECT_TRUE(std::isnan(units->metres_per_unit));
}

}  // namespace
}  // namespace mocapdb::testing
