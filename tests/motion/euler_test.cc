#include "motion/euler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mocapdb {
namespace {

constexpr double kPi = 3.14159265358979323846;

RotationOrder Order(std::initializer_list<uint8_t> axes) {
  RotationOrder order;
  for (uint8_t axis : axes) order.axes[order.count++] = axis;
  return order;
}

std::vector<RotationOrder> AllOrders() {
  std::vector<RotationOrder> orders = {Order({})};
  for (uint8_t a = 0; a < 3; ++a) {
    orders.push_back(Order({a}));
    for (uint8_t b = 0; b < 3; ++b) {
      if (b == a) continue;
      orders.push_back(Order({a, b}));
      orders.push_back(Order({a, b, static_cast<uint8_t>(3 - a - b)}));
    }
  }
  return orders;
}

// The FIELD-NOTES check: Z=30, X=45, Y=60 in "Zrotation Xrotation Yrotation"
// order is R = Rz(30) Rx(45) Ry(60) applied to a column vector.
TEST(Euler, FieldNotesZxyCheckRotatesVectorAsRzRxRy) {
  const double degrees[3] = {30.0, 45.0, 60.0};
  auto v = RotateD(EulerToQuatD(Order({2, 0, 1}), degrees), {1.0, 2.0, 3.0});
  EXPECT_NEAR(v[0], 2.20005, 1e-5);
  EXPECT_NEAR(v[1], 2.385554, 1e-6);
  EXPECT_NEAR(v[2], 1.862501, 1e-6);
}

TEST(Euler, FieldNotesReversedOrderCheckRotatesVectorAsRyRxRz) {
  const double degrees[3] = {60.0, 45.0, 30.0};
  auto v = RotateD(EulerToQuatD(Order({1, 0, 2}), degrees), {1.0, 2.0, 3.0});
  EXPECT_NEAR(v[0], 3.136976, 1e-6);
  EXPECT_NEAR(v[1], -0.543022, 1e-6);
  EXPECT_NEAR(v[2], 1.965835, 1e-6);
}

TEST(Euler, JointRotationSkipsInterleavedPositionChannels) {
  const Channel channels[] = {Channel::kZrotation, Channel::kXposition, Channel::kXrotation,
                              Channel::kYposition, Channel::kYrotation, Channel::kZposition};
  const double values[] = {30.0, 100.0, 45.0, 200.0, 60.0, 300.0};
  Quat q = JointRotation(channels, values);
  Vec3 v = Rotate(q, Vec3{1.0f, 2.0f, 3.0f});
  EXPECT_NEAR(v.x, 2.20005, 1e-5);
  EXPECT_NEAR(v.y, 2.385554, 1e-5);
  EXPECT_NEAR(v.z, 1.862501, 1e-5);
}

TEST(Euler, EulerToQuatIsCanonical) {
  const double degrees[1] = {350.0};  // half angle 175 degrees: w < 0 before canonicalising
  Quat q = EulerToQuat(Order({0}), degrees);
  EXPECT_GE(q.w, 0.0f);
  EXPECT_NEAR(GeodesicAngleD(ToQuatD(q), EulerToQuatD(Order({0}), degrees)), 0.0, 1e-6);
}

TEST(Euler, NoRotationChannelsIsIdentity) {
  EXPECT_EQ(EulerToQuat(Order({}), nullptr), Quat::Identity());
}

TEST(Euler, OrderOfChannelsMatters) {
  const double degrees[3] = {30.0, 45.0, 60.0};
  QuatD zyx = EulerToQuatD(Order({2, 1, 0}), degrees);
  QuatD xyz = EulerToQuatD(Order({0, 1, 2}), degrees);
  EXPECT_GT(GeodesicAngleD(zyx, xyz), 0.1);
}

// QuatToEuler inverts EulerToQuat for every order and channel count: the
// composed rotation matches within 1e-9 rad even where the angles differ.
TEST(Euler, QuatToEulerRoundTripsEveryOrderAndCount) {
  std::mt19937 random(42);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (const RotationOrder& order : AllOrders()) {
    for (int trial = 0; trial < 2000; ++trial) {
      double in[3] = {angle(random), angle(random), angle(random)};
      QuatD q = EulerToQuatD(order, in);
      double out[3] = {0, 0, 0};
      QuatToEulerD(q, order, out);
      ASSERT_LT(GeodesicAngleD(q, EulerToQuatD(order, out)), 1e-9)
          << "order count " << int{order.count} << " axes " << int{order.axes[0]}
          << int{order.axes[1]} << int{order.axes[2]} << " in " << in[0] << " " << in[1] << " "
          << in[2];
    }
  }
}

TEST(Euler, QuatToEulerRecoversAnglesInsideTheCanonicalRanges) {
  const double in[3] = {-120.0, 35.0, 170.0};
  for (const RotationOrder& order : AllOrders()) {
    if (order.count != 3) continue;
    double out[3];
    QuatToEulerD(EulerToQuatD(order, in), order, out);
    EXPECT_NEAR(out[0], in[0], 1e-9);
    EXPECT_NEAR(out[1], in[1], 1e-9);
    EXPECT_NEAR(out[2], in[2], 1e-9);
  }
}

TEST(Euler, QuatToEulerIsExactNearGimbalLock) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  const double middles[] = {90.0, -90.0, 90.0 - 1e-7, -90.0 + 1e-6, 89.9999, 90.0 + 1e-9};
  for (const RotationOrder& order : AllOrders()) {
    if (order.count != 3) continue;
    for (double middle : middles) {
      for (int trial = 0; trial < 200; ++trial) {
        double in[3] = {angle(random), middle, angle(random)};
        QuatD q = EulerToQuatD(order, in);
        double out[3];
        QuatToEulerD(q, order, out);
        ASSERT_LT(GeodesicAngleD(q, EulerToQuatD(order, out)), 1e-7) << "middle " << middle;
      }
    }
  }
}

// Through float storage: the budget of the BVH round trip.
TEST(Euler, FloatQuatToEulerAndBackStaysWithin1e6Radians) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  RotationOrder zyx = Order({2, 1, 0});
  for (int trial = 0; trial < 5000; ++trial) {
    double in[3] = {angle(random), angle(random) / 2, angle(random)};
    Quat q = EulerToQuat(zyx, in);
    double out[3];
    QuatToEuler(q, zyx, out);
    Quat back = EulerToQuat(zyx, out);
    ASSERT_LT(GeodesicAngleD(ToQuatD(q), ToQuatD(back)), 1e-6);
  }
}

TEST(Euler, GeodesicAngleDResolvesMicroradians) {
  const double a[1] = {0.0};
  const double b[1] = {1e-5 * 180.0 / kPi};
  EXPECT_NEAR(GeodesicAngleD(EulerToQuatD(Order({1}), a), EulerToQuatD(Order({1}), b)), 1e-5,
              1e-12);
}

TEST(Euler, RotationOrderOfSkipsPositions) {
  const Channel channels[] = {Channel::kXposition, Channel::kZrotation, Channel::kYposition,
                              Channel::kXrotation};
  RotationOrder order = RotationOrder::Of(channels);
  ASSERT_EQ(order.count, 2);
  EXPECT_EQ(order.axes[0], 2);
  EXPECT_EQ(order.axes[1], 0);
}

}  // namespace
}  // namespace mocapdb
