// The nominal frame rate through the command (spec/sampling.md 1.1): a file
// whose Frame Time is 1/N rounded to 6 decimals has frame N at 1 s, for the
// pose at a time and for the frames of an annotated phase.
#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

// A one-joint motion of `frames` frames whose root X position is the frame index.
std::string CountingBvh(const std::string& frame_time, int frames) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: " + frame_time + "\n";
  for (int i = 0; i < frames; ++i) text += std::to_string(i) + " 0 0 0 0 0\n";
  return text;
}

// One phase from 1 s to 2 s.
std::string OneSecondPhase() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
  <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
  <TIME_ORDER><TIME_SLOT TIME_SLOT_ID="t1" TIME_VALUE="1000"/>
    <TIME_SLOT TIME_SLOT_ID="t2" TIME_VALUE="2000"/></TIME_ORDER>
  <TIER LINGUISTIC_TYPE_REF="top" TIER_ID="Step"><ANNOTATION>
    <ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="t1" TIME_SLOT_REF2="t2">
      <ANNOTATION_VALUE>on</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER>
  <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID="top" TIME_ALIGNABLE="true"/>
</ANNOTATION_DOCUMENT>)";
}

struct Rate {
  const char* written;
  int fps;
};

TEST(FrameRate, OneSecondIsFrameNAtTheRatesFilesWrite) {
  for (const Rate& rate : {Rate{"0.041667", 24}, Rate{"0.033333", 30}, Rate{"0.016667", 60},
                           Rate{"0.008333", 120}, Rate{"0.004167", 240}}) {
    SCOPED_TRACE(rate.written);
    TempDir dir;
    WriteFileOrDie(dir / "clip.bvh", CountingBvh(rate.written, 3 * rate.fps));
    WriteFileOrDie(dir / "clip.eaf", OneSecondPhase());
    const std::string db = (dir / "db.mocap").string();
    ASSERT_EQ(RunMocapdb({"import", db, (dir / "clip.bvh").string(), "--no-features"}).exit_code,
              0);
    ASSERT_EQ(RunMocapdb({"annotate", db, (dir / "clip.eaf").string()}).exit_code, 0);
    const std::string n = std::to_string(rate.fps);
    for (const char* rounding : {"--interpolate", "--at"}) {
      std::vector<std::string> args = {"get", db, "clip", "--at", "1.0", "--json"};
      if (std::string(rounding) == "--interpolate") args.push_back(rounding);
      const CommandResult pose = RunMocapdb(args);
      ASSERT_EQ(pose.exit_code, 0) << pose.err;
      EXPECT_NE(pose.out.find("\"index\":" + n + ",\"time\":1,"), std::string::npos) << pose.out;
      EXPECT_NE(pose.out.find("\"Hips\":[" + n + ",0,0]"), std::string::npos) << pose.out;
      // The stored frame time is the file's.
      EXPECT_NE(pose.out.find(std::string("\"frame_time\":") + rate.written), std::string::npos);
    }
    const CommandResult phase = RunMocapdb({"query", db, "Step=on"});
    ASSERT_EQ(phase.exit_code, 0) << phase.err;
    EXPECT_NE(phase.out.find("frames " + n + ":" + std::to_string(2 * rate.fps)), std::string::npos)
        << phase.out;
  }
}

}  // namespace
}  // namespace mocapdb::testing
