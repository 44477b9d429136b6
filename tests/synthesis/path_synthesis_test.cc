// Motion matching along a path on generated motion: the result follows a
// straight and a curved path within a stated error (spec/path-synthesis.md),
// keeps the root continuous at every switch, records segments that cover the
// output, and refuses bad starts and options with clear errors.
#include "mocapdb/path_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/feature_extractor.h"
#include "tests/support/memory_store_support.h"

namespace mocapdb {
namespace {

using testing::InMemoryMotionStore;

constexpr int kClips = 12;
constexpr uint32_t kFrames = 1200;  // 10 s at 120 fps

// Generated clips in a store and an index built from their features.
struct Library {
  InMemoryMotionStore store;
  std::vector<std::string> keys;
  std::vector<MotionFeatures> features;
  std::unique_ptr<PoseIndex> index;
};

std::unique_ptr<Library> MakeLibrary() {
  auto library = std::make_unique<Library>();
  auto skeleton = synth::CmuLikeSkeleton();
  std::vector<PoseIndexMotion> motions;
  for (int i = 0; i < kClips; ++i) {
    std::string key = "clip" + std::to_string(10 + i);
    Motion motion = synth::GenerateMotion(skeleton, kFrames, 700 + i);
    auto features = ExtractFeatures(FeatureSchema::Default(), motion, key);
    EXPECT_TRUE(features.ok()) << features.status().ToString();
    library->store.Add(key, std::move(motion));
    library->keys.push_back(key);
    library->features.push_back(std::move(*features));
  }
  for (int i = 0; i < kClips; ++i) {
    const MotionFeatures& f = library->features[i];
    motions.push_back(
        {library->keys[i], f.first_complete, f.complete_count,
         std::span<const float>(f.values).subspan(size_t{f.first_complete} * f.dimensions,
                                                  size_t{f.complete_count} * f.dimensions),
         f.stats});
  }
  auto index = PoseIndex::Build(FeatureSchema::Default(), std::move(motions));
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  library->index = std::move(*index);
  return library;
}

double MeanSpeed(const Motion& m) {
  double d = 0;
  for (uint32_t f = 1; f < m.frame_count; ++f) {
    Vec3 a = m.RootPosition(f - 1), b = m.RootPosition(f);
    d += std::hypot(b.x - a.x, b.z - a.z);
  }
  return d / ((m.frame_count - 1) * m.frame_time);
}

// The largest root step of a motion, on the ground.
double LargestGroundStep(const Motion& m) {
  double largest = 0;
  for (uint32_t f = 1; f < m.frame_count; ++f) {
    Vec3 a = m.RootPosition(f - 1), b = m.RootPosition(f);
    largest = std::max(largest, std::hypot(double{b.x} - a.x, double{b.z} - a.z));
  }
  return largest;
}

void ExpectSegmentsCoverTheOutput(const PathSynthesisResult& result) {
  uint32_t next = 0;
  for (const PathSegment& segment : result.segments) {
    EXPECT_EQ(segment.output.begin, next);
    EXPECT_EQ(segment.output.size(), segment.source.size());
    next = segment.output.end;
  }
  EXPECT_EQ(next, result.motion.frame_count);
  EXPECT_EQ(result.switches + 1, result.segments.size());
}

// The error spec/path-synthesis.md states for these tests: mean within 2% of
// the path's length, the largest and the end within 4%.
void ExpectWithinTheStatedError(const PathSynthesisResult& result, double length) {
  EXPECT_LE(result.path_error.mean, 0.02 * length);
  EXPECT_LE(result.path_error.max, 0.04 * length);
  EXPECT_LE(result.path_error.end, 0.04 * length);
}

class PathSynthesis : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { library_ = MakeLibrary().release(); }
  static void TearDownTestSuite() { delete library_; }
  static Library* library_;
};
Library* PathSynthesis::library_ = nullptr;

TEST_F(PathSynthesis, FollowsAStraightPath) {
  const double speed = MeanSpeed(library_->store.motion("clip10"));
  const double length = 6.0 * speed;  // six seconds of walking
  auto path = GroundPath::FromPoints({{0, 0}, {0, length}}, "test");
  ASSERT_TRUE(path.ok());
  auto result = SynthesizePath(*library_->index, &library_->store, {"clip10", 0}, *path, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  std::printf(
      "straight: length %.3g, %u frames, %llu switches, error mean %.3g max %.3g end %.3g\n",
      length, result->motion.frame_count, static_cast<unsigned long long>(result->switches),
      result->path_error.mean, result->path_error.max, result->path_error.end);
  EXPECT_TRUE(result->reached_end);
  ExpectWithinTheStatedError(*result, length);
  ExpectSegmentsCoverTheOutput(*result);
  double clip_step = 0;
  for (const std::string& key : library_->keys) {
    clip_step = std::max(clip_step, LargestGroundStep(library_->store.motion(key)));
  }
  EXPECT_LE(LargestGroundStep(result->motion), 1.01 * clip_step) << "a jump at a switch";
}

// A quarter circle of radius `radius` from the origin, first heading +z,
// turning towards +x, as `points` segments.
// `side` +1 turns towards +x, -1 towards -x.
GroundPath QuarterCircle(double radius, int points, double side) {
  std::vector<GroundPoint> arc;
  for (int i = 0; i <= points; ++i) {
    double a = std::numbers::pi / 2 * i / points;
    arc.push_back({side * (radius - radius * std::cos(a)), radius * std::sin(a)});
  }
  return *GroundPath::FromPoints(std::move(arc), "arc");
}

TEST_F(PathSynthesis, FollowsACurvedPath) {
  const double speed = MeanSpeed(library_->store.motion("clip10"));
  // Both turns from the same start: their ends lie 8 speeds apart, so only a
  // synthesis that steers can stay near both.
  for (double side : {1.0, -1.0}) {
    const GroundPath path = QuarterCircle(4.0 * speed, 32, side);  // about 6.3 s of walking
    auto result = SynthesizePath(*library_->index, &library_->store, {"clip10", 0}, path, {});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    std::printf(
        "curved %+g: length %.3g, %u frames, %llu switches, error mean %.3g max %.3g "
        "end %.3g\n",
        side, path.length(), result->motion.frame_count,
        static_cast<unsigned long long>(result->switches), result->path_error.mean,
        result->path_error.max, result->path_error.end);
    EXPECT_TRUE(result->reached_end);
    ExpectWithinTheStatedError(*result, path.length());
    ExpectSegmentsCoverTheOutput(*result);
  }
}

TEST_F(PathSynthesis, SwitchesOnlyToFramesInsideTheSegments) {
  const double speed = MeanSpeed(library_->store.motion("clip10"));
  auto path = GroundPath::FromPoints({{0, 0}, {0, 5.0 * speed}}, "test");
  ASSERT_TRUE(path.ok());
  PathSynthesisOptions options;
  options.segments.emplace();
  for (int i = 1; i < kClips; i += 2) {
    for (uint32_t start : {100u, 500u, 800u}) {
      options.segments->push_back({library_->keys[i], {start, start + 150}});
    }
  }
  auto result = SynthesizePath(*library_->index, &library_->store, {"clip10", 0}, *path, options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_GT(result->segments.size(), 1u);
  ExpectSegmentsCoverTheOutput(*result);
  const bool started_on_the_start = result->segments.front().key == "clip10";
  for (size_t s = started_on_the_start ? 1 : 0; s < result->segments.size(); ++s) {
    const PathSegment& played = result->segments[s];
    bool inside = false;
    for (const PoseSegment& allowed : *options.segments) {
      inside =
          inside || (allowed.key == played.key && played.source.begin >= allowed.frames.begin &&
                     played.source.begin < allowed.frames.end);
    }
    EXPECT_TRUE(inside) << played.key << "@" << played.source.begin;
  }
}

TEST_F(PathSynthesis, RefusesBadStartsAndOptions) {
  auto path = GroundPath::FromPoints({{0, 0}, {0, 100}}, "test");
  ASSERT_TRUE(path.ok());
  auto unknown = SynthesizePath(*library_->index, &library_->store, {"nope", 0}, *path, {});
  EXPECT_TRUE(unknown.status().IsNotFound()) << unknown.status().ToString();
  // The default schema's trajectory reaches 1 s ahead: frame 1150 of 1200 is incomplete.
  auto incomplete = SynthesizePath(*library_->index, &library_->store, {"clip10", 1150}, *path, {});
  EXPECT_TRUE(incomplete.status().IsInvalidArgument()) << incomplete.status().ToString();
  PathSynthesisOptions still;
  still.speed = 0.0;
  auto no_speed = SynthesizePath(*library_->index, &library_->store, {"clip10", 0}, *path, still);
  EXPECT_TRUE(no_speed.status().IsInvalidArgument());
  EXPECT_NE(no_speed.status().message().find("speed"), std::string::npos);
  PathSynthesisOptions no_interval;
  no_interval.search_interval_seconds = 0.0;
  EXPECT_TRUE(SynthesizePath(*library_->index, &library_->store, {"clip10", 0}, *path, no_interval)
                  .status()
                  .IsInvalidArgument());
}

TEST(GroundPathText, ParsesPointsAndNamesTheBadOne) {
  auto path = GroundPath::Parse("0,0  3,4\t3,10", "--path");
  ASSERT_TRUE(path.ok()) << path.status().ToString();
  EXPECT_DOUBLE_EQ(path->length(), 11.0);
  EXPECT_DOUBLE_EQ(path->PointAt(5.0).x, 3.0);
  EXPECT_DOUBLE_EQ(path->PointAt(5.0).z, 4.0);
  EXPECT_DOUBLE_EQ(path->DistanceTo({0, 4}), 2.4);  // to the first segment: 3*4/5
  auto bad = GroundPath::Parse("0,0 1,a 2,2", "--path");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "--path: point 2 '1,a': expected two numbers x,z");
  auto single = GroundPath::Parse("1,1 1,1", "--path");
  ASSERT_FALSE(single.ok());
  EXPECT_NE(single.status().message().find("at least two distinct points"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
