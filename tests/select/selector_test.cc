// The selection algorithm (first / best / k-best / budget) against a naive
// DTW over the same frames.
#include "mocapdb/selector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "tests/support/memory_store_support.h"

namespace mocapdb {
namespace {

// prefix + number (std::string's operator+ trips GCC 12's -Wrestrict at -O3).
std::string KeyOf(const char* prefix, int number) {
  std::string key = prefix;
  key += std::to_string(number);
  return key;
}

using testing::InMemoryMotionStore;
using testing::VectorCandidateSource;

// DTW straight from two motions' frames, by the textbook recurrence.
double NaiveDtw(const Motion& a, FrameRange ra, const Motion& b, FrameRange rb) {
  FrameMetric metric = FrameMetric::AllJoints(static_cast<uint32_t>(a.joint_count()));
  uint32_t n = ra.size(), m = rb.size();
  std::vector<double> d(size_t{n} * m);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t k = 0; k < m; ++k) {
      std::span<const Quat> pa(&a.rotations[(ra.begin + i) * a.joint_count()], a.joint_count());
      std::span<const Quat> pb(&b.rotations[(rb.begin + k) * b.joint_count()], b.joint_count());
      double best = 0.0;
      if (i > 0 || k > 0) {
        best = std::numeric_limits<double>::infinity();
        if (i > 0) best = std::min(best, d[(i - 1) * m + k]);
        if (k > 0) best = std::min(best, d[i * m + k - 1]);
        if (i > 0 && k > 0) best = std::min(best, d[(i - 1) * m + k - 1]);
      }
      d[i * m + k] = ReferenceFrameDistance(metric, pa, pb) + best;
    }
  }
  return d.back();
}

class SelectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto skeleton = synth::CmuLikeSkeleton();
    store_.Add("current", synth::GenerateMotion(skeleton, 200, 1000));
    for (int i = 0; i < 6; ++i) {
      std::string key = KeyOf("m", i);
      store_.Add(key, synth::GenerateMotion(skeleton, 240, 2000 + i));
      for (uint32_t start : {0u, 37u, 95u, 150u, 235u}) {
        items_.push_back({key, start, start + 40});
      }
    }
    const Motion& current = store_.motion("current");
    for (const auto& item : items_) {
      const Motion& motion = store_.motion(item.key);
      uint32_t end = std::min(item.start_frame + 10, motion.frame_count);
      distances_.push_back(
          NaiveDtw(current, FrameRange{190, 200}, motion, FrameRange{item.start_frame, end}));
    }
  }

  SelectionReport Run(const SelectOptions& options,
                      std::vector<VectorCandidateSource::Item> items) {
    auto selector = Selector::Create(&store_, options);
    EXPECT_TRUE(selector.ok()) << selector.status().ToString();
    auto current = store_.Find("current");
    EXPECT_TRUE(selector->SetCurrent(*current, std::nullopt, FrameMetric::AllJoints(31)).ok());
    VectorCandidateSource source(std::move(items));
    auto report = selector->Select(&source);
    EXPECT_TRUE(report.ok()) << report.status().ToString();
    return std::move(report).value();
  }

  InMemoryMotionStore store_;
  std::vector<VectorCandidateSource::Item> items_;
  std::vector<double> distances_;  // naive, per item
};

TEST_F(SelectorTest, FirstReturnsTheFirstCandidateUnderTheThresholdInQueryOrder) {
  std::vector<double> sorted = distances_;
  std::sort(sorted.begin(), sorted.end());
  for (size_t rank : {0u, 3u, 10u, 20u}) {
    // A threshold between two distances, so that the expected answer is sharp.
    double threshold = (sorted[rank] + sorted[rank + 1]) / 2;
    size_t expected = 0;
    while (!(distances_[expected] < threshold)) ++expected;
    SelectOptions options;
    options.threshold = threshold;
    SelectionReport report = Run(options, items_);
    ASSERT_EQ(report.choices.size(), 1u) << "rank " << rank;
    const Choice& choice = report.choices[0];
    EXPECT_EQ(choice.key, items_[expected].key);
    EXPECT_EQ(choice.start_frame, items_[expected].start_frame);
    EXPECT_EQ(choice.end_frame, std::min(items_[expected].start_frame + 40, 240u));
    EXPECT_NEAR(choice.distance, distances_[expected], distances_[expected] * 1e-5);
    EXPECT_TRUE(choice.under_threshold);
    EXPECT_EQ(report.iterations, expected + 1);
    EXPECT_EQ(choice.iteration, expected + 1);
  }
}

TEST_F(SelectorTest, FirstFetchesTheChosenFramesFromTheStore) {
  SelectOptions options;
  options.threshold = *std::max_element(distances_.begin(), distances_.end()) + 1;
  SelectionReport report = Run(options, items_);
  ASSERT_EQ(report.choices.size(), 1u);
  const Choice& choice = report.choices[0];
  Motion expected = store_.motion(choice.key).Slice({choice.start_frame, choice.end_frame});
  EXPECT_EQ(choice.frames.frame_count, expected.frame_count);
  EXPECT_EQ(choice.frames.rotations, expected.rotations);
  EXPECT_EQ(report.iterations, 1u);
}

TEST_F(SelectorTest, BestReturnsTheTrueMinimumAndTriesEveryCandidate) {
  SelectOptions options;
  options.mode = SelectMode::kBest;
  options.threshold = 0.0;
  SelectionReport report = Run(options, items_);
  size_t argmin = std::min_element(distances_.begin(), distances_.end()) - distances_.begin();
  ASSERT_EQ(report.choices.size(), 1u);
  EXPECT_EQ(report.choices[0].key, items_[argmin].key);
  EXPECT_EQ(report.choices[0].start_frame, items_[argmin].start_frame);
  EXPECT_NEAR(report.choices[0].distance, distances_[argmin], distances_[argmin] * 1e-5);
  EXPECT_FALSE(report.choices[0].under_threshold);
  EXPECT_EQ(report.iterations, items_.size());
  EXPECT_GT(report.abandoned, 0u) << "the best-so-far bound should prune some candidates";
}

TEST_F(SelectorTest, KBestReturnsTheKNearestInOrder) {
  SelectOptions options;
  options.mode = SelectMode::kKBest;
  options.k = 4;
  SelectionReport report = Run(options, items_);
  std::vector<double> sorted = distances_;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(report.choices.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(report.choices[i].distance, sorted[i], sorted[i] * 1e-5) << i;
  }
}

TEST_F(SelectorTest, FirstWithNoCandidateUnderTheThresholdChoosesNothingItCouldNotMeasure) {
  SelectOptions options;
  options.threshold = 1e-3;
  SelectionReport report = Run(options, items_);
  EXPECT_TRUE(report.choices.empty());
  EXPECT_EQ(report.iterations, items_.size());
  EXPECT_EQ(report.abandoned, items_.size());
}

TEST_F(SelectorTest, SkipsUnknownKeysOtherSkeletonsAndEmptyRanges) {
  store_.Add("other", synth::GenerateMotion(synth::SkeletonWithJoints(31), 100, 1));
  SelectOptions options;
  options.mode = SelectMode::kBest;
  SelectionReport report = Run(options, {{"nope", 0, 10},
                                         {"other", 0, 10},
                                         {"m0", 240, std::nullopt},
                                         {"m0", 20, 20},
                                         {"m1", 5, std::nullopt}});
  EXPECT_EQ(report.skipped, 4u);
  EXPECT_EQ(report.iterations, 1u);
  ASSERT_EQ(report.choices.size(), 1u);
  EXPECT_EQ(report.choices[0].key, "m1");
  EXPECT_EQ(report.choices[0].end_frame, 240u) << "no end frame: to the end of the motion";
}

TEST_F(SelectorTest, AZeroBudgetStopsBeforeTheFirstCandidate) {
  SelectOptions options;
  options.mode = SelectMode::kBest;
  options.budget_us = 0;
  SelectionReport report = Run(options, items_);
  EXPECT_TRUE(report.budget_exhausted);
  EXPECT_EQ(report.iterations, 0u);
  EXPECT_TRUE(report.choices.empty());
}

TEST_F(SelectorTest, AGenerousBudgetChangesNothing) {
  SelectOptions options;
  options.mode = SelectMode::kBest;
  options.budget_us = 60'000'000;
  SelectionReport report = Run(options, items_);
  EXPECT_FALSE(report.budget_exhausted);
  EXPECT_EQ(report.iterations, items_.size());
}

TEST_F(SelectorTest, CandidatesNearTheEndCompareFewerFrames) {
  SelectOptions options;
  options.mode = SelectMode::kBest;
  SelectionReport report = Run(options, {{"m2", 235, std::nullopt}});
  ASSERT_EQ(report.choices.size(), 1u);
  double expected = NaiveDtw(store_.motion("current"), {190, 200}, store_.motion("m2"), {235, 240});
  EXPECT_NEAR(report.choices[0].distance, expected, expected * 1e-5);
}

TEST_F(SelectorTest, TheCurrentWindowEndsAtTheRequestedFrame) {
  SelectOptions options;
  options.mode = SelectMode::kBest;
  auto selector = Selector::Create(&store_, options);
  ASSERT_TRUE(selector.ok());
  auto current = store_.Find("current");
  ASSERT_TRUE(selector->SetCurrent(*current, 50, FrameMetric::AllJoints(31)).ok());
  VectorCandidateSource source({{"m3", 60, std::nullopt}});
  auto report = selector->Select(&source);
  ASSERT_TRUE(report.ok());
  double expected = NaiveDtw(store_.motion("current"), {40, 50}, store_.motion("m3"), {60, 70});
  EXPECT_NEAR(report->choices[0].distance, expected, expected * 1e-5);
  EXPECT_TRUE(selector->SetCurrent(*current, 0, FrameMetric::AllJoints(31)).IsInvalidArgument());
  EXPECT_TRUE(selector->SetCurrent(*current, 201, FrameMetric::AllJoints(31)).IsInvalidArgument());
}

TEST(SelectOptions, RejectsNonsense) {
  auto with = [](auto change) {
    SelectOptions options;
    change(options);
    return options.Validate();
  };
  EXPECT_TRUE(with([](SelectOptions& o) { o.window = 0; }).IsInvalidArgument());
  EXPECT_TRUE(with([](SelectOptions& o) {
                o.mode = SelectMode::kKBest;
                o.k = 0;
              }).IsInvalidArgument());
  EXPECT_TRUE(with([](SelectOptions& o) { o.threshold = std::nan(""); }).IsInvalidArgument());
  EXPECT_TRUE(with([](SelectOptions& o) { o.threshold = -1; }).IsInvalidArgument());
  EXPECT_TRUE(SelectOptions().Validate().ok());
}

}  // namespace
}  // namespace mocapdb
