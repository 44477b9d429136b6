// NominalFrameTime (sample.h, spec/sampling.md section 1.1): the frame time a
// time axis uses, 1/N exactly for a file that wrote 1/N rounded to decimals.
#include <charconv>
#include <cmath>
#include <cstring>

#include "mocapdb/sample.h"

namespace mocapdb {
namespace {

// Half a unit of the last decimal `frame_time` is written with in its
// shortest round-trip form (0.016667: 5e-7), a little widened for the
// rounding of the double itself.
double DecimalRounding(double frame_time) {
  char text[64];
  const auto [end, error] =
      std::to_chars(text, text + sizeof text, frame_time, std::chars_format::fixed);
  if (error != std::errc()) return 0.0;
  const char* point = static_cast<const char*>(std::memchr(text, '.', end - text));
  const int decimals = point == nullptr ? 0 : static_cast<int>(end - point - 1);
  return 0.5 * std::pow(10.0, -decimals) * (1.0 + 1e-9);
}

// The period 1 / (rate_unit * k) for the one integer k whose period is within
// `rounding` of frame_time, or 0 when none or more than one is.
double UniquePeriod(double frame_time, double rounding, double rate_unit) {
  const double k = std::nearbyint(1.0 / (frame_time * rate_unit));
  double found = 0.0;
  int count = 0;
  for (const double candidate : {k - 1, k, k + 1}) {
    if (candidate < 1) continue;
    const double period = 1.0 / (rate_unit * candidate);
    if (std::fabs(period - frame_time) <= rounding) {
      found = period;
      ++count;
    }
  }
  return count == 1 ? found : 0.0;
}

double ComputeNominalFrameTime(double frame_time) {
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return frame_time;
  const double rounding = DecimalRounding(frame_time);
  if (const double integer_rate = UniquePeriod(frame_time, rounding, 1.0); integer_rate > 0) {
    return integer_rate;
  }
  // NTSC: k * 1000/1001 frames per second (23.976, 29.97, 59.94, ...).
  if (const double ntsc = UniquePeriod(frame_time, rounding, 1000.0 / 1001.0); ntsc > 0) {
    return ntsc;
  }
  return frame_time;
}

}  // namespace

double NominalFrameTime(double frame_time) {
  // One motion's frame time is asked for again and again (every sample): the
  // last answer of this thread is kept.
  thread_local double last_stored = 0.0;
  thread_local double last_nominal = 0.0;
  if (frame_time != last_stored) {
    last_nominal = ComputeNominalFrameTime(frame_time);
    last_stored = frame_time;
  }
  return last_nominal;
}

}  // namespace mocapdb
