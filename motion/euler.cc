#include "motion/euler.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "motion/eigen_conversions.h"

namespace mocapdb {
namespace {

constexpr double kDegreesToRadians = std::numbers::pi / 180.0;
constexpr double kRadiansToDegrees = 180.0 / std::numbers::pi;
// Below this cosine of the middle angle the 3-angle decomposition treats the
// rotation as gimbal-locked. Either branch errs by about max(t, 1e-16 / t)
// radians, so 1e-8 keeps both near 1e-8, far inside the 1e-5 round-trip budget.
constexpr double kGimbalLockCosine = 1e-8;

// +1 when (a, b, the third axis) is a cyclic permutation of (x, y, z), else -1.
double Parity(int a, int b) { return (b - a + 3) % 3 == 1 ? 1.0 : -1.0; }

double Component(const QuatD& q, int axis) { return axis == 0 ? q.x : axis == 1 ? q.y : q.z; }

// QuatToEulerD keeps this hand-written matrix rather than Eigen's toRotationMatrix:
// with Eigen it measured 4% slower (build/bench/kinematics_bench BM_QuatToEuler,
// 412 against 395 us per 4096 conversions, three alternating runs, load about 4).
using Matrix3 = std::array<std::array<double, 3>, 3>;

Matrix3 ToMatrix(const QuatD& q) {
  double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return Matrix3{{{1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)},
                  {2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)},
                  {2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)}}};
}

}  // namespace

RotationOrder RotationOrder::Of(std::span<const Channel> channels) {
  RotationOrder order;
  for (Channel channel : channels) {
    if (IsRotation(channel) && order.count < 3) {
      order.axes[order.count++] = static_cast<uint8_t>(AxisOf(channel));
    }
  }
  return order;
}

QuatD EulerToQuatD(const RotationOrder& order, const double* degrees) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < order.count; ++i) {
    q *= Eigen::Quaterniond(
        Eigen::AngleAxisd(degrees[i] * kDegreesToRadians, Eigen::Vector3d::Unit(order.axes[i])));
  }
  return FromEigen(q);
}

Quat EulerToQuat(const RotationOrder& order, const double* degrees) {
  QuatD q = EulerToQuatD(order, degrees);
  return Canonical(Quat{static_cast<float>(q.w), static_cast<float>(q.x), static_cast<float>(q.y),
                        static_cast<float>(q.z)});
}

Quat JointRotation(std::span<const Channel> channels, std::span<const double> values) {
  RotationOrder order;
  double degrees[3] = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < channels.size() && order.count < 3; ++i) {
    if (!IsRotation(channels[i])) continue;
    degrees[order.count] = values[i];
    order.axes[order.count++] = static_cast<uint8_t>(AxisOf(channels[i]));
  }
  return EulerToQuat(order, degrees);
}

void QuatToEuler(const Quat& q, const RotationOrder& order, double* degrees) {
  QuatToEulerD(ToQuatD(q), order, degrees);
}

void QuatToEulerD(const QuatD& input, const RotationOrder& order, double* degrees) {
  double norm =
      std::sqrt(input.w * input.w + input.x * input.x + input.y * input.y + input.z * input.z);
  QuatD q =
      norm > 0.0 ? QuatD{input.w / norm, input.x / norm, input.y / norm, input.z / norm} : QuatD{};
  if (q.w < 0.0) q = QuatD{-q.w, -q.x, -q.y, -q.z};
  if (order.count == 0) return;
  int a = order.axes[0];
  if (order.count == 1) {
    // The twist of q about the axis: exact for a rotation about that axis.
    degrees[0] = 2.0 * std::atan2(Component(q, a), q.w) * kRadiansToDegrees;
    return;
  }
  int b = order.axes[1];
  int c = 3 - a - b;
  double s = Parity(a, b);
  Matrix3 m = ToMatrix(q);
  if (order.count == 2) {
    // R = R_a(alpha) R_b(beta): R e_b = R_a(alpha) e_b and e_a^T R = e_a^T R_b(beta).
    degrees[0] = std::atan2(s * m[c][b], m[b][b]) * kRadiansToDegrees;
    degrees[1] = std::atan2(s * m[a][c], m[a][a]) * kRadiansToDegrees;
    return;
  }
  // R = R_a(alpha) R_b(beta) R_c(gamma); m[a][c] = s sin(beta). The middle
  // angle from atan2 rather than asin keeps its precision near +-90 degrees.
  double cos_beta = std::hypot(m[a][a], m[a][b]);
  degrees[1] = std::atan2(s * m[a][c], cos_beta) * kRadiansToDegrees;
  if (cos_beta > kGimbalLockCosine) {
    degrees[0] = std::atan2(-s * m[b][c], m[c][c]) * kRadiansToDegrees;
    degrees[2] = std::atan2(-s * m[a][b], m[a][a]) * kRadiansToDegrees;
  } else {
    // Locked: R_b(+-90) R_c(gamma) = R_a(+-gamma) R_b(+-90), so gamma = 0 and
    // alpha takes the rest, read as in the 2-channel case.
    degrees[0] = std::atan2(s * m[c][b], m[b][b]) * kRadiansToDegrees;
    degrees[2] = 0.0;
  }
}

std::array<double, 3> RotateD(const QuatD& q, const std::array<double, 3>& v) {
  const Eigen::Vector3d rotated = ToEigen(q) * Eigen::Vector3d(v[0], v[1], v[2]);
  return {rotated.x(), rotated.y(), rotated.z()};
}

}  // namespace mocapdb
