// The nominal frame rate rule (spec/sampling.md 1.1): a frame time written
// rounded to decimals is 1/N exactly on the time axis, at the rates files use.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "mocapdb/sample.h"

namespace mocapdb {
namespace {

struct WrittenRate {
  const char* written;  // the Frame Time: text of a BVH file
  double rate;          // frames per second it stands for
};

// Six and seven decimals: what Blender, MotionBuilder and CMU's converters write.
constexpr WrittenRate kWritten[] = {{"0.041667", 24},  {"0.0416667", 24},  {"0.033333", 30},
                                    {"0.0333333", 30}, {"0.016667", 60},   {"0.0166667", 60},
                                    {"0.008333", 120}, {"0.0083333", 120}, {"0.004167", 240},
                                    {"0.0041667", 240}};

TEST(NominalFrameTime, AWrittenRoundedFrameTimeIsOneOverNExactly) {
  for (const WrittenRate& rate : kWritten) {
    EXPECT_EQ(NominalFrameTime(std::stod(rate.written)), 1.0 / rate.rate) << rate.written;
  }
}

TEST(NominalFrameTime, NtscRatesAreNominalToo) {
  EXPECT_EQ(NominalFrameTime(0.033367), 1001.0 / 30000.0);
  EXPECT_EQ(NominalFrameTime(0.041708), 1001.0 / 24000.0);
  EXPECT_EQ(NominalFrameTime(0.016683), 1001.0 / 60000.0);
}

TEST(NominalFrameTime, AFrameTimeNearNoRateOrTooShortToTellIsKept) {
  EXPECT_EQ(NominalFrameTime(0.01725), 0.01725);  // 57.97 fps: 1/58 is 0.0172414
  EXPECT_EQ(NominalFrameTime(0.03), 0.03);        // 1/32, 1/33 and 1/34 all round to it
  EXPECT_EQ(NominalFrameTime(1.0 / 60), 1.0 / 60);
  EXPECT_EQ(NominalFrameTime(0.0), 0.0);
  EXPECT_TRUE(std::isnan(NominalFrameTime(std::nan(""))));
}

TEST(NominalFrameTime, SamplingAWrittenFrameTimeFindsEveryWholeSecond) {
  for (const WrittenRate& rate : kWritten) {
    const double frame_time = std::stod(rate.written);
    const auto frames = static_cast<uint32_t>(10 * rate.rate + 1);
    for (int second = 1; second <= 10; ++second) {
      Result<SamplePoint> point =
          LocateSample(frames, frame_time, second, SampleRounding::kFloor, SampleLooping::kClamp);
      ASSERT_TRUE(point.ok()) << point.status().ToString();
      EXPECT_EQ(point->frames[0], static_cast<uint32_t>(second * rate.rate))
          << rate.written << " at " << second << " s";
    }
  }
}

}  // namespace
}  // namespace mocapdb
