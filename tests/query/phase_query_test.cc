#include "mocapdb/phase_query.h"

#include <gtest/gtest.h>

#include "tests/query/phase_test_support.h"

namespace mocapdb {
namespace {

using testing::Describe;
using testing::MakeIndex;
using testing::RunEager;
using testing::RunLazy;
using Lines = std::vector<std::string>;

testing::TestIndex Dribbles() {
  return MakeIndex({
      {"m2", "Dribble", "ForwardD", 0, 1000},
      {"m2", "Dribble", "ForwardD", 1000, 2000},
      {"m2", "Dribble", "StillD", 2000, 2500},
      {"m2", "Hand", "Rhand", 100, 900},
      {"m2", "Hand", "Lhand", 1100, 2000},  // ends where StillD starts: no overlap with it
      {"m1", "Dribble", "ForwardD", 500, 800},
      {"m1", "Hand", "Rhand", 700, 1200},
      {"m1", "Beat", "Clap", 800, 800},  // a point at ForwardD's end
  });
}

TEST(PhaseQuery, OneConditionReturnsEveryPhaseByKeyThenTime) {
  const auto data = Dribbles();
  EXPECT_EQ(Describe(RunEager(data.index, "Dribble=ForwardD")),
            Lines({"m1 500-800", "m2 0-1000", "m2 1000-2000"}));
  EXPECT_EQ(Describe(RunEager(data.index, "Rhand")), Lines({"m1 700-1200", "m2 100-900"}));
}

TEST(PhaseQuery, AndIntersectsIntervalsOfTheSameMotion) {
  const auto data = Dribbles();
  const auto hits = RunEager(data.index, "Dribble=ForwardD & Hand=Rhand");
  EXPECT_EQ(Describe(hits), Lines({"m1 700-800", "m2 100-900"}));
  ASSERT_EQ(hits[0].phases.size(), 2u);
  EXPECT_EQ(hits[0].phases[0].channel, "Dribble");
  EXPECT_EQ(hits[0].phases[0].value, "ForwardD");
  EXPECT_EQ(hits[0].phases[0].start_ms, 500);
  EXPECT_EQ(hits[0].phases[1].value, "Rhand");
  EXPECT_EQ(hits[0].phases[1].end_ms, 1200);
  EXPECT_EQ(Describe(RunEager(data.index, "StillD & Lhand")), Lines());
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD & Lhand")), Lines({"m2 1100-2000"}));
}

TEST(PhaseQuery, APointIntersectsTheIntervalsThatContainIt) {
  const auto data = Dribbles();
  EXPECT_EQ(Describe(RunEager(data.index, "Clap & ForwardD")), Lines({"m1 800-800"}));
  EXPECT_EQ(Describe(RunEager(data.index, "Clap & Rhand")), Lines({"m1 800-800"}));
}

TEST(PhaseQuery, OrMergesAndRemovesDuplicates) {
  const auto data = Dribbles();
  EXPECT_EQ(Describe(RunEager(data.index, "StillD | Lhand | StillD")),
            Lines({"m2 1100-2000", "m2 2000-2500"}));
  EXPECT_EQ(Describe(RunEager(data.index, "(StillD | ForwardD) & Hand=Lhand")),
            Lines({"m2 1100-2000"}));
}

TEST(PhaseQuery, ThenFindsTheNextPhaseWithinTheBound) {
  const auto data = Dribbles();
  // The default bound is 1000 ms, inclusive.
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD then StillD")),
            Lines({"m2 0-2500", "m2 1000-2500"}));
  EXPECT_EQ(Describe(RunEager(data.index, "Rhand then[<=200ms] Lhand")), Lines({"m2 100-2000"}));
  EXPECT_EQ(Describe(RunEager(data.index, "Rhand then[<=199ms] Lhand")), Lines());
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD then[0ms] ForwardD")), Lines({"m2 0-2000"}));
}

TEST(PhaseQuery, DurationBoundsFilterHits) {
  const auto data = Dribbles();
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD{>=500ms}")),
            Lines({"m2 0-1000", "m2 1000-2000"}));
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD{<1000ms}")), Lines({"m1 500-800"}));
  EXPECT_EQ(Describe(RunEager(data.index, "(ForwardD & Rhand){>=0.1s,<=0.2s}")),
            Lines({"m1 700-800"}));
}

TEST(PhaseQuery, KeyRestrictionKeepsOnlyThoseMotions) {
  const auto data = Dribbles();
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD & key=m2")),
            Lines({"m2 0-1000", "m2 1000-2000"}));
  EXPECT_EQ(Describe(RunEager(data.index, "key in (m1, m2) & Rhand")),
            Lines({"m1 700-1200", "m2 100-900"}));
  EXPECT_EQ(Describe(RunEager(data.index, "ForwardD & key=m1 | StillD")),
            Lines({"m1 500-800", "m2 2000-2500"}));
}

TEST(PhaseQuery, EmptyValuesAreSearchable) {
  const auto data = MakeIndex({{"a", "Notes", "", 0, 10}, {"a", "Notes", "x", 20, 30}});
  EXPECT_EQ(Describe(RunEager(data.index, "Notes=\"\"")), Lines({"a 0-10"}));
}

TEST(PhaseQuery, BuilderMatchesTheText) {
  const auto data = Dribbles();
  const PhaseQuery built = PhaseQuery::Phase("Dribble", "ForwardD")
                               .And(PhaseQuery::Phase("Hand", "Rhand"))
                               .Or(PhaseQuery::Value("StillD").WithDuration(100));
  EXPECT_EQ(built.ToString(), "Dribble=ForwardD & Hand=Rhand | StillD{>=100ms}");
  auto hits = Evaluate(data.index, built);
  ASSERT_TRUE(hits.ok());
  EXPECT_EQ(Describe(*hits), Describe(RunEager(data.index, built.ToString())));
  EXPECT_EQ(PhaseQuery::Value("A").Then(PhaseQuery::Value("B"), 250).ToString(),
            "A then[<=250ms] B");
  EXPECT_EQ(PhaseQuery::Value("A").InKeys({"k"}).ToString(), "A & key in (k)");
}

TEST(PhaseQuery, LimitStopsEarly) {
  const auto data = Dribbles();
  auto query = PhaseQuery::Parse("Dribble=ForwardD", data.index);
  ASSERT_TRUE(query.ok());
  auto hits = Evaluate(data.index, *query, 2);
  ASSERT_TRUE(hits.ok());
  EXPECT_EQ(Describe(*hits), Lines({"m1 500-800", "m2 0-1000"}));
}

TEST(PhaseQueryFrames, FramesComeFromTheRawMotionAtQueryTime) {
  TimingSource timing = [](std::string_view key) -> std::optional<MotionTiming> {
    if (key == "m2") return MotionTiming{1.0 / 120, 300};
    if (key == "m3") return MotionTiming{0.0, 100};
    return std::nullopt;
  };
  const auto data = MakeIndex({{"m1", "D", "F", 0, 100},
                               {"m2", "D", "F", 0, 1000},
                               {"m2", "D", "F", 1000, 2004},
                               {"m2", "D", "F", 2400, 3000},
                               {"m2", "D", "F", 2490, 2490},
                               {"m2", "D", "F", 2600, 2700},
                               {"m3", "D", "F", 0, 100}},
                              timing);
  const auto hits = RunEager(data.index, "D=F");
  ASSERT_EQ(hits.size(), 7u);
  EXPECT_FALSE(hits[0].start_frame.has_value());  // m1: no raw data
  EXPECT_FALSE(hits[0].end_frame.has_value());
  EXPECT_EQ(hits[1].start_frame, 0u);
  EXPECT_EQ(hits[1].end_frame, 120u);
  EXPECT_EQ(hits[2].start_frame, 120u);
  EXPECT_EQ(hits[2].end_frame, 240u);  // 240.48 rounds down
  EXPECT_EQ(hits[3].start_frame, 288u);
  EXPECT_EQ(hits[3].end_frame, 300u);  // clamped to the frame count
  EXPECT_EQ(hits[4].start_frame, 299u);
  EXPECT_EQ(hits[4].end_frame, 300u);             // a point still gets one frame
  EXPECT_FALSE(hits[5].start_frame.has_value());  // after the last frame
  EXPECT_FALSE(hits[6].start_frame.has_value());  // frame time 0
}

TEST(PhaseQueryLazy, CursorYieldsTheEagerSequenceAndStops) {
  const auto data = Dribbles();
  for (const char* text : {"ForwardD", "ForwardD & Rhand", "ForwardD then StillD | Clap",
                           "ForwardD{>=500ms} & key=m2"}) {
    const auto eager = RunEager(data.index, text);
    const auto lazy = RunLazy(data.index, text);
    EXPECT_EQ(Describe(eager), Describe(lazy)) << text;
  }
  auto query = PhaseQuery::Parse("ForwardD", data.index);
  ASSERT_TRUE(query.ok());
  auto cursor = QueryCursor::Open(data.index, *query);
  ASSERT_TRUE(cursor.ok());
  QueryHit hit;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(cursor->Next(&hit));
  EXPECT_FALSE(cursor->Next(&hit));
  EXPECT_FALSE(cursor->Next(&hit));
}

}  // namespace
}  // namespace mocapdb
