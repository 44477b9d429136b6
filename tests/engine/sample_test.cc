// Sampling (engine/sample.h, spec/sampling.md): poses at any time, in every
// layout, against a double-precision reference computed here from the motion
// that was stored (its own time arithmetic, acos/sin slerp in double).
#include "mocapdb/sample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "motion/rotation.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

struct Quat64 {
  double w, x, y, z;
};

Quat64 ReferenceSlerp(const Quat& a, const Quat& b_in, double t) {
  double dot =
      double{a.w} * b_in.w + double{a.x} * b_in.x + double{a.y} * b_in.y + double{a.z} * b_in.z;
  double s = dot < 0 ? -1.0 : 1.0;
  Quat64 b{s * b_in.w, s * b_in.x, s * b_in.y, s * b_in.z};
  // The angle between the two unit 4-vectors, robust near 0: 2 atan2(|a-b|, |a+b|).
  double dw = a.w - b.w, dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  double pw = a.w + b.w, px = a.x + b.x, py = a.y + b.y, pz = a.z + b.z;
  double theta = 2.0 * std::atan2(std::sqrt(dw * dw + dx * dx + dy * dy + dz * dz),
                                  std::sqrt(pw * pw + px * px + py * py + pz * pz));
  double u = 1.0 - t, v = t;
  if (theta > 1e-12) {
    u = std::sin((1.0 - t) * theta) / std::sin(theta);
    v = std::sin(t * theta) / std::sin(theta);
  }
  return Quat64{u * a.w + v * b.w, u * a.x + v * b.x, u * a.y + v * b.y, u * a.z + v * b.z};
}

void ExpectNear(const Quat& got, const Quat64& want, double tolerance) {
  EXPECT_NEAR(got.w, want.w, tolerance);
  EXPECT_NEAR(got.x, want.x, tolerance);
  EXPECT_NEAR(got.y, want.y, tolerance);
  EXPECT_NEAR(got.z, want.z, tolerance);
}

// The reference's time arithmetic, written apart from LocateSample.
struct ReferencePoint {
  uint32_t f0 = 0, f1 = 0;
  double alpha = 0;
};
ReferencePoint ReferenceLocate(uint32_t n, double dt, double t, SampleRounding rounding,
                               SampleLooping looping) {
  // The time axis is the nominal one (spec/sampling.md 1.1; its own test is
  // nominal_frame_time_test.cc).
  double u = t / NominalFrameTime(dt);
  if (looping == SampleLooping::kWrap) {
    u -= std::floor(u / n) * n;
  } else {
    u = std::clamp(u, 0.0, double(n - 1));
  }
  if (std::fabs(u - std::round(u)) < 1e-6) u = std::round(u);
  if (u >= n) u -= n;
  ReferencePoint p;
  p.f0 = static_cast<uint32_t>(std::floor(u));
  double frac = u - p.f0;
  p.f1 = p.f0 + 1 < n ? p.f0 + 1 : (looping == SampleLooping::kWrap ? 0 : p.f0);
  if (rounding == SampleRounding::kFloor) return {p.f0, p.f0, 0};
  if (rounding == SampleRounding::kNearest) {
    uint32_t f = frac >= 0.5 ? p.f1 : p.f0;
    return {f, f, 0};
  }
  p.alpha = frac;
  return p;
}

// The pose of `motion` at t, checked against what `out` holds.
void ExpectReferencePose(const Motion& motion, double t, const SampleOptions& options,
                         const std::vector<Quat>& rotations, const Vec3& root,
                         const std::vector<Vec3>& translations) {
  ReferencePoint p =
      ReferenceLocate(motion.frame_count, motion.frame_time, t, options.rounding, options.looping);
  SCOPED_TRACE("t = " + std::to_string(t) + " frames " + std::to_string(p.f0) + "," +
               std::to_string(p.f1) + " alpha " + std::to_string(p.alpha));
  for (size_t i = 0; i < rotations.size(); ++i) {
    uint32_t joint = options.joints.empty() ? static_cast<uint32_t>(i) : options.joints[i];
    ExpectNear(rotations[i],
               ReferenceSlerp(motion.rotation(p.f0, joint), motion.rotation(p.f1, joint), p.alpha),
               3e-6);
  }
  auto lerp = [&](const Vec3& a, const Vec3& b, Vec3 got) {
    double scale = 1e-6 * (1.0 + std::fabs(a.x) + std::fabs(a.y) + std::fabs(a.z) + std::fabs(b.x) +
                           std::fabs(b.y) + std::fabs(b.z));
    EXPECT_NEAR(got.x, a.x + p.alpha * (double{b.x} - a.x), scale);
    EXPECT_NEAR(got.y, a.y + p.alpha * (double{b.y} - a.y), scale);
    EXPECT_NEAR(got.z, a.z + p.alpha * (double{b.z} - a.z), scale);
  };
  for (uint32_t slot = 0; slot < translations.size(); ++slot) {
    lerp(motion.translation(p.f0, slot), motion.translation(p.f1, slot), translations[slot]);
  }
  lerp(motion.RootPosition(p.f0), motion.RootPosition(p.f1), root);
}

// Times that cover every case: frame times, between, before 0, past the end,
// the loop seam, then random ones in random order.
std::vector<double> TimesFor(const Motion& motion, uint64_t seed) {
  const double dt = NominalFrameTime(motion.frame_time);
  const uint32_t n = motion.frame_count;
  std::vector<double> times = {0.0,
                               dt,
                               2 * dt,
                               (n - 1) * dt,
                               0.5 * dt,
                               1.25 * dt,
                               (n - 1.5) * dt,
                               -dt,
                               -0.3 * dt,
                               -1000.0,
                               n * dt,
                               (n - 0.5) * dt,
                               (n - 0.01) * dt,
                               (n + 0.25) * dt,
                               3.5 * n * dt,
                               1e6};
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> any(-0.5 * n * dt, 1.5 * n * dt);
  for (int i = 0; i < 40; ++i) times.push_back(any(random));
  return times;
}

void CheckEveryTime(const Database& db, const MotionRef& ref, const Motion& motion,
                    std::span<const uint32_t> joints, uint64_t seed) {
  auto sampler = Sampler::Create(db, ref);
  ASSERT_TRUE(sampler.ok()) << sampler.status().ToString();
  const size_t width = joints.empty() ? motion.joint_count() : joints.size();
  std::vector<Quat> rotations(width);
  std::vector<Vec3> translations(motion.translated_count());
  Vec3 root;
  for (SampleLooping looping : {SampleLooping::kClamp, SampleLooping::kWrap}) {
    for (SampleRounding rounding :
         {SampleRounding::kFloor, SampleRounding::kNearest, SampleRounding::kInterpolate}) {
      SampleOptions options;
      options.looping = looping;
      options.rounding = rounding;
      options.joints = joints;
      for (double t : TimesFor(motion, seed)) {
        PoseBuffer out{rotations, {&root, 1}, translations};
        ASSERT_TRUE(sampler->Sample(t, options, out).ok());
        ExpectReferencePose(motion, t, options, rotations, root, translations);
        std::vector<Quat> again(width);
        ASSERT_TRUE(db.Sample(ref, t, options, PoseBuffer{again, {}, {}}).ok());
        for (size_t i = 0; i < width; ++i) ASSERT_TRUE(SameBits(again[i], rotations[i]));
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

TEST(Slerp, MatchesTheDoubleReferenceAtEveryAngleAndWeight) {
  std::mt19937_64 random(7);
  std::normal_distribution<float> normal;
  for (int pair = 0; pair < 4000; ++pair) {
    Quat a = Normalized(Quat{normal(random), normal(random), normal(random), normal(random)});
    // Angles from 0 to pi between the two, both signs of the dot product.
    Quat axis = Normalized(Quat{0, normal(random), normal(random), normal(random)});
    float half = static_cast<float>(pair % 1000) * 1.5707963f / 1000.0f;
    Quat step{std::cos(half), std::sin(half) * axis.x, std::sin(half) * axis.y,
              std::sin(half) * axis.z};
    Quat b = Multiply(a, step);
    if (pair % 2 == 1) b = Quat{-b.w, -b.x, -b.y, -b.z};
    for (float t : {0.0f, 0.001f, 0.25f, 0.5f, 0.7f, 0.999f, 1.0f}) {
      Quat got = internal::Slerp(a, b, t);
      ExpectNear(got, ReferenceSlerp(a, b, t), 2e-6);
      EXPECT_NEAR(std::sqrt(got.w * got.w + got.x * got.x + got.y * got.y + got.z * got.z), 1.0,
                  2e-6);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(LocateSample, FrameTimesBetweenBeforeAfterAndTheSeam) {
  // Frame i is at i * the nominal frame time (spec/sampling.md 1.1): 1/120 here.
  const double stored = 0.0083333;
  const double dt = NominalFrameTime(stored);
  auto at = [&](double t, SampleRounding r, SampleLooping l) {
    auto point = LocateSample(10, stored, t, r, l);
    EXPECT_TRUE(point.ok()) << point.status().ToString();
    return point.ok() ? *point : SamplePoint{};
  };
  const auto kI = SampleRounding::kInterpolate, kF = SampleRounding::kFloor,
             kN = SampleRounding::kNearest;
  const auto kC = SampleLooping::kClamp, kW = SampleLooping::kWrap;
  for (uint32_t i = 0; i < 10; ++i) {
    SamplePoint p = at(i * dt, kF, kC);
    EXPECT_EQ(p.frames[0], i) << "frame time " << i << " is frame " << i;
  }
  SamplePoint between = at(3.25 * dt, kI, kC);
  EXPECT_EQ(between.frames[0], 3u);
  EXPECT_EQ(between.frames[1], 4u);
  EXPECT_NEAR(between.alpha, 0.25, 1e-9);
  EXPECT_EQ(at(3.5 * dt, kN, kC).frames[0], 4u);
  EXPECT_EQ(at(3.49 * dt, kN, kC).frames[0], 3u);
  EXPECT_EQ(at(-5.0, kI, kC).frames[0], 0u);
  EXPECT_EQ(at(-5.0, kI, kC).alpha, 0.0);
  EXPECT_EQ(at(9.5 * dt, kI, kC).frames[0], 9u);
  EXPECT_EQ(at(9.5 * dt, kI, kC).alpha, 0.0);
  SamplePoint seam = at(9.5 * dt, kI, kW);
  EXPECT_EQ(seam.frames[0], 9u);
  EXPECT_EQ(seam.frames[1], 0u);
  EXPECT_NEAR(seam.alpha, 0.5, 1e-9);
  EXPECT_EQ(at(10 * dt, kI, kW).frames[0], 0u);
  EXPECT_EQ(at(9.7 * dt, kN, kW).frames[0], 0u);
  SamplePoint behind = at(-0.25 * dt, kI, kW);
  EXPECT_EQ(behind.frames[0], 9u);
  EXPECT_EQ(behind.frames[1], 0u);
  EXPECT_NEAR(behind.alpha, 0.75, 1e-9);
  EXPECT_EQ(at(1234 * 10 * dt + 2 * dt, kF, kW).frames[0], 2u);
}

TEST(LocateSample, NanInfiniteAndUnmappableTimesAreClearErrors) {
  for (double t :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    auto point = LocateSample(10, 0.01, t, SampleRounding::kInterpolate, SampleLooping::kClamp);
    ASSERT_FALSE(point.ok());
    EXPECT_TRUE(point.status().IsInvalidArgument());
    EXPECT_NE(point.status().message().find("not a finite number"), std::string::npos)
        << point.status().ToString();
  }
  auto no_frames = LocateSample(0, 0.01, 0.0, SampleRounding::kFloor, SampleLooping::kClamp);
  EXPECT_NE(no_frames.status().message().find("no frames"), std::string::npos);
  auto zero_dt = LocateSample(5, 0.0, 0.0, SampleRounding::kFloor, SampleLooping::kClamp);
  EXPECT_NE(zero_dt.status().message().find("frame time is 0"), std::string::npos)
      << zero_dt.status().ToString();
  auto huge = LocateSample(5, 1e-300, 1e300, SampleRounding::kFloor, SampleLooping::kWrap);
  EXPECT_TRUE(huge.status().IsInvalidArgument());
  auto clamped = LocateSample(5, 1e-300, 1e300, SampleRounding::kFloor, SampleLooping::kClamp);
  ASSERT_TRUE(clamped.ok());
  EXPECT_EQ(clamped->frames[0], 4u);
}

TEST(Sample, EveryLayoutMatchesTheReferenceOnGeneratedMotions) {
  TempDir dir;
  RandomMotionOptions random;
  random.min_frames = 1;
  random.max_frames = 260;
  std::vector<Motion> motions;
  for (uint64_t seed = 1; seed <= 4; ++seed) motions.push_back(RandomMotion(seed, random));
  for (const Layout& layout : AllLayouts()) {
    SCOPED_TRACE(LayoutName(layout));
    std::filesystem::path path = dir / (LayoutName(layout) + ".mocap");
    auto db = OpenWriter(path);
    for (size_t i = 0; i < motions.size(); ++i) {
      ASSERT_TRUE(db->Put(NumberedKey("m", i), motions[i], layout).ok());
    }
    ASSERT_TRUE(db->Commit().ok());
    auto reader = OpenReader(path);
    for (size_t i = 0; i < motions.size(); ++i) {
      auto ref = reader->Find(NumberedKey("m", i));
      ASSERT_TRUE(ref.ok());
      CheckEveryTime(*reader, *ref, motions[i], {}, i);
      std::vector<uint32_t> subset = {ref->joint_count() - 1, 0};
      CheckEveryTime(*reader, *ref, motions[i], subset, i + 100);
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(Sample, SharedCmuMotionsMatchTheReferenceUncompressedAndCompressed) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto files = FilesUnder(data / "bvh", ".bvh");
  ASSERT_GE(files.size(), 3u);
  std::vector<Motion> motions;
  for (size_t i = 0; i < 3; ++i) {
    auto document = ReadBvhFile(files[i * files.size() / 3].string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    motions.push_back(std::move(document->motion));
  }
  TempDir dir;
  for (const char* mode : {"full", "frame:10", "joint", "joint-frame:200"}) {
    for (const char* compression : {"none", "zstd"}) {
      Layout layout = MakeLayout(mode, compression);
      SCOPED_TRACE(LayoutName(layout));
      std::filesystem::path path = dir / (LayoutName(layout) + ".mocap");
      auto db = OpenWriter(path);
      for (size_t i = 0; i < motions.size(); ++i) {
        ASSERT_TRUE(db->Put(NumberedKey("cmu", i), motions[i], layout).ok());
      }
      ASSERT_TRUE(db->Commit().ok());
      auto reader = OpenReader(path);
      for (size_t i = 0; i < motions.size(); ++i) {
        auto ref = reader->Find(NumberedKey("cmu", i));
        ASSERT_TRUE(ref.ok());
        CheckEveryTime(*reader, *ref, motions[i], {}, 17 + i);
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

TEST(Sample, BadTimesJointsAndBuffersAreClearErrorsNamingTheMotion) {
  TempDir dir;
  Motion motion = RandomMotion(3, RandomMotionOptions{2, 5, 20, 30});
  for (const char* compression : {"none", "zstd"}) {
    std::filesystem::path path = dir / (std::string(compression) + ".mocap");
    auto db = OpenWriter(path);
    ASSERT_TRUE(db->Put("walk", motion, MakeLayout("frame:10", compression)).ok());
    ASSERT_TRUE(db->Commit().ok());
    auto reader = OpenReader(path);
    auto ref = reader->Find("walk");
    ASSERT_TRUE(ref.ok());
    auto sampler = Sampler::Create(*reader, *ref);
    ASSERT_TRUE(sampler.ok());
    std::vector<Quat> rotations(motion.joint_count());
    PoseBuffer out{rotations, {}, {}};
    for (double t : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      Status status = sampler->Sample(t, SampleOptions{}, out);
      EXPECT_TRUE(status.IsInvalidArgument());
      EXPECT_NE(status.message().find("motion 'walk'"), std::string::npos) << status.ToString();
      EXPECT_NE(status.message().find("not a finite number"), std::string::npos);
      EXPECT_TRUE(reader->Sample(*ref, t, SampleOptions{}, out).IsInvalidArgument());
    }
    std::vector<Quat> short_buffer(motion.joint_count() - 1);
    Status wrong = sampler->Sample(0.0, SampleOptions{}, PoseBuffer{short_buffer, {}, {}});
    EXPECT_TRUE(wrong.IsInvalidArgument());
    EXPECT_NE(wrong.message().find("wrong size"), std::string::npos) << wrong.ToString();
    uint32_t bad_joint[] = {static_cast<uint32_t>(motion.joint_count())};
    SampleOptions subset;
    subset.joints = bad_joint;
    std::vector<Quat> one(1);
    EXPECT_TRUE(reader->Sample(*ref, 0.0, subset, PoseBuffer{one, {}, {}}).IsInvalidArgument());
  }
}

}  // namespace
}  // namespace mocapdb::testing
