// GroundPath: a polyline on the ground plane (x, z; BVH's Y is up), in the
// motions' own units, with arc-length queries: the contract of
// spec/path-synthesis.md section 1. A value; pure and thread-safe.
#pragma once

#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct GroundPoint {
  double x = 0.0;
  double z = 0.0;
};

// The largest |x| or |z| of a path point: 10,000 km in centimetres. Distances
// and their sums over any number of frames then stay finite (a point at 1e308
// gave a mean path error of inf).
inline constexpr double kMaxGroundCoordinate = 1e9;

class GroundPath {
 public:
  // Consecutive points closer than 1e-9 are merged. InvalidArgument when a
  // value is not finite or beyond kMaxGroundCoordinate, or fewer than two
  // distinct points remain; `source`
  // names the path in errors ("--path", a motion key).
  static Result<GroundPath> FromPoints(std::vector<GroundPoint> points, std::string_view source);
  // The text form "x,z x,z ...": points separated by white space.
  static Result<GroundPath> Parse(std::string_view text, std::string_view source);
  // The ground path of the root joint of `motion`, one point per frame.
  // InvalidArgument when the root has no position channels or does not move.
  static Result<GroundPath> FromRoot(const Motion& motion, std::string_view source);

  const std::vector<GroundPoint>& points() const { return points_; }
  double length() const { return cumulative_.back(); }
  // The point and the unit direction of the path at arc length s, clamped to
  // [0, length()].
  GroundPoint PointAt(double s) const;
  GroundPoint TangentAt(double s) const;
  // The arc length of the point nearest to p among the path's points with arc
  // length in [from, to] (clamped to the path).
  double Project(GroundPoint p, double from, double to) const;
  // The ground distance from p to the nearest point of the whole path.
  double DistanceTo(GroundPoint p) const;

 private:
  size_t SegmentAt(double s) const;
  std::vector<GroundPoint> points_;
  std::vector<double> cumulative_;  // arc length at each point
};

// The path error of spec/path-synthesis.md section 1: per frame, the ground
// distance of the root joint to the path at the motion's progress along it
// (a segment index that only moves forward). O(frames + points).
struct PathError {
  double mean = 0.0;
  double max = 0.0;
  double end = 0.0;  // last frame's root to the path's last point
};
// REQUIRES: motion.frame_count >= 1.
PathError MeasurePathError(const Motion& motion, const GroundPath& path);

}  // namespace mocapdb
