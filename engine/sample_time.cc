// LocateSample (sample.h, spec/sampling.md section 2): time to frames.
#include <cmath>
#include <string>

#include "mocapdb/sample.h"

namespace mocapdb {
namespace {

// Times this close to a frame time (in frames) are that frame: t = i * dt
// computed in double may land a few ulps below i.
constexpr double kSnapFrames = 1e-6;

}  // namespace

Result<SamplePoint> LocateSample(uint32_t frame_count, double frame_time, double t,
                                 SampleRounding rounding, SampleLooping looping) {
  if (!std::isfinite(t)) {
    return Status::InvalidArgument("sample time " + std::to_string(t) +
                                   " s is not a finite number");
  }
  if (frame_count == 0) return Status::InvalidArgument("cannot sample a motion of no frames");
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) {
    return Status::InvalidArgument("cannot sample a motion whose frame time is " +
                                   std::to_string(frame_time) + " s");
  }
  double u = t / NominalFrameTime(frame_time);
  const double last = static_cast<double>(frame_count - 1);
  if (looping == SampleLooping::kWrap) {
    if (!std::isfinite(u)) {
      return Status::InvalidArgument("sample time " + std::to_string(t) +
                                     " s is too large to wrap at this frame time");
    }
    u = std::fmod(u, static_cast<double>(frame_count));
    if (u < 0.0) u += static_cast<double>(frame_count);
  }
  const double nearest_frame = std::nearbyint(u);
  if (std::fabs(u - nearest_frame) < kSnapFrames) u = nearest_frame;
  SamplePoint point;
  if (looping == SampleLooping::kClamp && !(u > 0.0)) return point;
  if (looping == SampleLooping::kClamp && u >= last) {
    point.frames[0] = point.frames[1] = frame_count - 1;
    return point;
  }
  if (u >= static_cast<double>(frame_count)) u = 0.0;  // wrap: fmod rounded up to the period
  const double floor_frame = std::floor(u);
  const uint32_t f0 = static_cast<uint32_t>(floor_frame);
  const uint32_t f1 = f0 + 1 == frame_count ? 0 : f0 + 1;  // clamp never gets f0 = last here
  const double alpha = u - floor_frame;
  switch (rounding) {
    case SampleRounding::kFloor:
      point.frames[0] = point.frames[1] = f0;
      break;
    case SampleRounding::kNearest:
      point.frames[0] = point.frames[1] = alpha >= 0.5 ? f1 : f0;
      break;
    case SampleRounding::kInterpolate:
      point.frames[0] = f0;
      point.frames[1] = alpha == 0.0 ? f0 : f1;
      point.alpha = alpha;
      break;
  }
  return point;
}

}  // namespace mocapdb
