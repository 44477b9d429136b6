// Dynamic time warping between the end of the current motion and the start of
// a candidate (the paper's selection distance), exact and fast.
//
// For a query window Q of n frames and a candidate window C of m frames, with
// c(i, k) = d(Q_i, C_k) the frame distance of select/frame_distance.h (the sum
// of weighted per-joint distances; the geodesic angle by default, or another
// JointDistance):
//   D(0, 0) = c(0, 0)
//   D(i, k) = c(i, k) + min(D(i-1, k), D(i, k-1), D(i-1, k-1))
//   distance = D(n-1, m-1)
// the sum of costs along the cheapest monotone path from the first cells to
// the last (not normalised by path length). An optional Sakoe-Chiba band keeps
// only the cells near the diagonal:
//   |i * (m-1) - k * (n-1)| <= radius * max(n-1, m-1)
// (|i - k| <= radius when n == m); cells outside are unreachable, and if no
// path remains the distance is +infinity.
//
// Speed without approximation (spec/selection.md):
// - a lower bound first: every path holds (0, 0) and (n-1, m-1), so
//   LB = c(0, 0) + c(n-1, m-1) (one cell when n = m = 1);
// - the cost matrix is computed a row at a time (only the band's cells) by a
//   kernel that runs over the joints as whole float vectors;
// - early abandoning: after each row i < n-1, every path still has to reach the
//   last cell, so min_k D(i, k) + c(n-1, m-1) bounds the distance from below;
//   when a bound exceeds `abandon_above` the computation stops.
// Costs are float sums over joints; the recurrence is in double. The distance
// equals ReferenceDtw's to 1e-5 relative for unit quaternions.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "mocapdb/motion_window.h"
#include "mocapdb/quaternion.h"

namespace mocapdb {

// The distance between two joint rotations that the cell cost sums (with the
// joints' weights). Each is a metric on rotations (q and -q are one rotation).
enum class JointDistance : uint8_t {
  // The geodesic angle in radians, in [0, pi]: the paper's metric (default).
  kGeodesicAngle,
  // The chordal distance min(|a - b|, |a + b|) = sqrt(2 - 2 |a . b|), in
  // [0, sqrt(2)]: monotone in the angle (2 sin(theta / 4)), cheaper to compute.
  kQuaternionChord,
};

struct DtwOptions {
  // Sakoe-Chiba band radius in frames; nullopt: every cell.
  std::optional<uint32_t> band_radius;
  JointDistance joint_distance = JointDistance::kGeodesicAngle;
};

// One joint's distance by `metric`, in double: the reference the kernels are held to.
double ReferenceJointDistance(JointDistance metric, const Quat& a, const Quat& b);

struct DtwResult {
  // The DTW distance; when abandoned, a lower bound of it that is > abandon_above.
  // +infinity when no warping path exists or the windows hold non-finite data.
  double distance = std::numeric_limits<double>::infinity();
  // True when the computation stopped early because the distance was proven
  // to exceed abandon_above. False means `distance` is the exact distance.
  bool abandoned = false;
};

// Computes DTW distances; keeps its working rows between calls so that
// nothing is allocated per candidate. Not thread-safe; one per thread.
class DtwComputer {
 public:
  // REQUIRES: query.joints() == candidate.joints() == weights.size().
  // Empty windows give +infinity.
  DtwResult Run(const MotionWindow& query, const MotionWindow& candidate,
                std::span<const float> weights, const DtwOptions& options = {},
                double abandon_above = std::numeric_limits<double>::infinity());

 private:
  std::vector<float> weights_;  // padded to the window stride with zeros
  std::vector<float> costs_;
  std::vector<double> previous_;
  std::vector<double> current_;
};

// The textbook algorithm in double precision over the whole matrix, with
// ReferenceGeodesicAngle and no shortcut: what tests and the benchmark compare
// DtwComputer with.
double ReferenceDtw(const MotionWindow& query, const MotionWindow& candidate,
                    std::span<const float> weights, const DtwOptions& options = {});

}  // namespace mocapdb
