#include "mocapdb/ground_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/number.h"

namespace mocapdb {
namespace {

constexpr double kMergeDistance = 1e-9;

double GroundDistance(GroundPoint a, GroundPoint b) { return std::hypot(b.x - a.x, b.z - a.z); }

// The parameter in [0, 1] of the point of segment ab nearest to p.
double NearestOnSegment(GroundPoint a, GroundPoint b, GroundPoint p) {
  const double dx = b.x - a.x, dz = b.z - a.z;
  const double squared = dx * dx + dz * dz;
  if (squared == 0.0) return 0.0;
  return std::clamp(((p.x - a.x) * dx + (p.z - a.z) * dz) / squared, 0.0, 1.0);
}

bool IsPathSeparator(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace

Result<GroundPath> GroundPath::FromPoints(std::vector<GroundPoint> points,
                                          std::string_view source) {
  GroundPath path;
  for (size_t i = 0; i < points.size(); ++i) {
    const GroundPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.z)) {
      return Status::InvalidArgument(std::string(source) + ": point " + std::to_string(i + 1) +
                                     " is not finite");
    }
    if (std::abs(p.x) > kMaxGroundCoordinate || std::abs(p.z) > kMaxGroundCoordinate) {
      return Status::InvalidArgument(std::string(source) + ": point " + std::to_string(i + 1) +
                                     " is farther than 1e9 units from the origin on an axis");
    }
    if (!path.points_.empty() && GroundDistance(path.points_.back(), p) < kMergeDistance) continue;
    path.points_.push_back(p);
  }
  if (path.points_.size() < 2) {
    return Status::InvalidArgument(std::string(source) +
                                   ": a path needs at least two distinct points (got " +
                                   std::to_string(path.points_.size()) + ")");
  }
  path.cumulative_.push_back(0.0);
  for (size_t i = 1; i < path.points_.size(); ++i) {
    path.cumulative_.push_back(path.cumulative_.back() +
                               GroundDistance(path.points_[i - 1], path.points_[i]));
  }
  return path;
}

Result<GroundPath> GroundPath::Parse(std::string_view text, std::string_view source) {
  std::vector<GroundPoint> points;
  size_t at = 0;
  while (true) {
    while (at < text.size() && IsPathSeparator(text[at])) ++at;
    if (at == text.size()) break;
    size_t end = at;
    while (end < text.size() && !IsPathSeparator(text[end])) ++end;
    const std::string_view token = text.substr(at, end - at);
    const char* first = token.data();
    const char* last = first + token.size();
    GroundPoint p;
    const char* comma = ParseNumber(first, last, &p.x);
    const char* stop = comma != nullptr && comma != last && *comma == ','
                           ? ParseNumber(comma + 1, last, &p.z)
                           : nullptr;
    if (stop != last) {
      return Status::InvalidArgument(std::string(source) + ": point " +
                                     std::to_string(points.size() + 1) + " '" + std::string(token) +
                                     "': expected two numbers x,z");
    }
    points.push_back(p);
    at = end;
  }
  return FromPoints(std::move(points), source);
}

Result<GroundPath> GroundPath::FromRoot(const Motion& motion, std::string_view source) {
  if (motion.skeleton->joint(0).translation_slot < 0) {
    return Status::InvalidArgument(std::string(source) +
                                   ": the root joint has no position channels, so no ground path");
  }
  std::vector<GroundPoint> points;
  points.reserve(motion.frame_count);
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    Vec3 p = motion.RootPosition(f);
    points.push_back({p.x, p.z});
  }
  auto path = FromPoints(std::move(points), source);
  if (!path.ok()) {
    return Status::InvalidArgument(std::string(source) +
                                   ": the root does not move on the ground, so no path");
  }
  return path;
}

size_t GroundPath::SegmentAt(double s) const {
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  size_t segment = it == cumulative_.begin() ? 0 : size_t(it - cumulative_.begin()) - 1;
  return std::min(segment, points_.size() - 2);
}

GroundPoint GroundPath::PointAt(double s) const {
  s = std::clamp(s, 0.0, length());
  const size_t i = SegmentAt(s);
  const double span = cumulative_[i + 1] - cumulative_[i];
  const double t = span > 0.0 ? (s - cumulative_[i]) / span : 0.0;
  const GroundPoint a = points_[i], b = points_[i + 1];
  return {a.x + t * (b.x - a.x), a.z + t * (b.z - a.z)};
}

GroundPoint GroundPath::TangentAt(double s) const {
  const size_t i = SegmentAt(std::clamp(s, 0.0, length()));
  const GroundPoint a = points_[i], b = points_[i + 1];
  const double span = GroundDistance(a, b);
  return {(b.x - a.x) / span, (b.z - a.z) / span};
}

double GroundPath::Project(GroundPoint p, double from, double to) const {
  from = std::clamp(from, 0.0, length());
  to = std::clamp(to, from, length());
  double best_s = from;
  double best = GroundDistance(PointAt(from), p);
  for (size_t i = SegmentAt(from); i + 1 < points_.size() && cumulative_[i] <= to; ++i) {
    const double t = NearestOnSegment(points_[i], points_[i + 1], p);
    const double s =
        std::clamp(cumulative_[i] + t * (cumulative_[i + 1] - cumulative_[i]), from, to);
    const double d = GroundDistance(PointAt(s), p);
    if (d < best) {
      best = d;
      best_s = s;
    }
  }
  return best_s;
}

double GroundPath::DistanceTo(GroundPoint p) const {
  double best = GroundDistance(points_[0], p);
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const double t = NearestOnSegment(points_[i], points_[i + 1], p);
    const GroundPoint a = points_[i], b = points_[i + 1];
    best = std::min(best, GroundDistance({a.x + t * (b.x - a.x), a.z + t * (b.z - a.z)}, p));
  }
  return best;
}

PathError MeasurePathError(const Motion& motion, const GroundPath& path) {
  const std::vector<GroundPoint>& points = path.points();
  auto distance_to = [&](size_t segment, GroundPoint p) {
    const GroundPoint a = points[segment], b = points[segment + 1];
    const double t = NearestOnSegment(a, b, p);
    return GroundDistance({a.x + t * (b.x - a.x), a.z + t * (b.z - a.z)}, p);
  };
  // The segment of the motion's progress only moves forward, so the frames and
  // the segments are each walked once: O(frames + points). (The nearest point of
  // the whole path per frame was O(frames x points): minutes for a hostile path.)
  PathError error;
  size_t segment = 0;
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    const Vec3 root = motion.RootPosition(f);
    const GroundPoint p{root.x, root.z};
    double here = distance_to(segment, p);
    while (segment + 2 < points.size()) {
      const GroundPoint a = points[segment], b = points[segment + 1];
      const double along = (p.x - a.x) * (b.x - a.x) + (p.z - a.z) * (b.z - a.z);
      const double squared = (b.x - a.x) * (b.x - a.x) + (b.z - a.z) * (b.z - a.z);
      const double next = distance_to(segment + 1, p);
      if (along < squared && next > here) break;  // not past this segment, the next is farther
      ++segment;
      here = next;
    }
    error.mean += here;
    error.max = std::max(error.max, here);
  }
  error.mean /= motion.frame_count;
  const Vec3 last = motion.RootPosition(motion.frame_count - 1);
  error.end = GroundDistance({last.x, last.z}, points.back());
  return error;
}

}  // namespace mocapdb
