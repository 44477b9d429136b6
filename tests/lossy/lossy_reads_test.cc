// Every read of a lossy motion (spec/format.md 5.3, 6.5, 7.3.1): Get in every
// access mode gives the same numbers as a whole read, Sample and a Sampler
// give Get's frames, views are NotSupported naming the motion, and the
// engine's other paths (Check, relayout between kinds, compaction) keep them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/sample.h"
#include "tests/lossy/lossy_test_support.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

Layout Lossy(const std::string& mode, const std::string& compression = "lossy:0.01u:3u") {
  Layout layout = MakeLayout(mode);
  EXPECT_TRUE(ParseCompression(compression, &layout).ok());
  return layout;
}

const char* const kModes[] = {"full", "frame:10", "joint", "joint-frame:7"};

TEST(LossyReads, EveryAccessModeGivesTheNumbersOfAWholeRead) {
  const Motion motion = LossyShapeMotion(LossyShape::kBranchy, 83, 2);
  for (const char* mode : kModes) {
    TempDir dir;
    auto db = OpenWriter(dir / "reads.mocapdb");
    ASSERT_TRUE(db->Put("m", motion, Lossy(mode)).ok());
    ASSERT_TRUE(db->Commit().ok());
    auto ref = db->Find("m");
    ASSERT_TRUE(ref.ok());
    auto whole = db->ReadMotion(*ref, FrameRange{0, motion.frame_count});
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    for (FrameRange frames :
         {FrameRange{0, 1}, FrameRange{15, 17}, FrameRange{30, 83}, FrameRange{82, 83}}) {
      auto part = db->ReadMotion(*ref, frames);
      ASSERT_TRUE(part.ok()) << mode << ": " << part.status().ToString();
      ExpectSameFrames(whole->Slice(frames), FrameRange{0, frames.size()}, *part);
    }
    const std::vector<uint32_t> joints = {7, 0, 3, 11};
    const FrameRange frames{5, 40};
    std::vector<Quat> rotations(frames.size() * joints.size());
    std::vector<Vec3> roots(frames.size());
    GetRequest request;
    request.frames = frames;
    request.joints = joints;
    request.order = PoseOrder::kJointMajor;
    ASSERT_TRUE(db->Get(*ref, request, PoseBuffer{rotations, roots, {}}).ok());
    for (uint32_t i = 0; i < joints.size(); ++i) {
      for (uint32_t f = 0; f < frames.size(); ++f) {
        ASSERT_TRUE(SameBits(rotations[i * frames.size() + f],
                             whole->rotation(frames.begin + f, joints[i])))
            << mode << " joint " << joints[i] << " frame " << f;
      }
    }
    for (uint32_t f = 0; f < frames.size(); ++f) {
      ASSERT_TRUE(SameBits(roots[f], whole->translation(frames.begin + f, 0))) << mode;
    }
  }
}

TEST(LossyReads, SampleAndSamplerGiveTheDecodedFrames) {
  const Motion motion = LossyShapeMotion(LossyShape::kFastSpins, 70, 4);
  for (const char* mode : kModes) {
    TempDir dir;
    auto db = OpenWriter(dir / "sample.mocapdb");
    ASSERT_TRUE(db->Put("m", motion, Lossy(mode)).ok());
    ASSERT_TRUE(db->Commit().ok());
    auto ref = db->Find("m");
    auto whole = db->ReadMotion(*ref, FrameRange{0, motion.frame_count});
    ASSERT_TRUE(whole.ok());
    auto sampler = Sampler::Create(*db, *ref);
    ASSERT_TRUE(sampler.ok());
    SampleOptions options;
    options.rounding = SampleRounding::kFloor;
    std::vector<Quat> a(motion.joint_count()), b(motion.joint_count());
    // Forward, then seeks back and across segments.
    for (uint32_t f : {0u, 1u, 15u, 16u, 17u, 69u, 3u, 40u, 33u}) {
      const double t = f * motion.frame_time;
      ASSERT_TRUE(db->Sample(*ref, t, options, PoseBuffer{a, {}, {}}).ok());
      ASSERT_TRUE(sampler->Sample(t, options, PoseBuffer{b, {}, {}}).ok());
      for (uint32_t j = 0; j < motion.joint_count(); ++j) {
        ASSERT_TRUE(SameBits(a[j], whole->rotation(f, j))) << mode << " frame " << f;
        ASSERT_TRUE(SameBits(b[j], whole->rotation(f, j))) << mode << " frame " << f;
      }
    }
    options.rounding = SampleRounding::kInterpolate;
    for (double t : {0.004, 0.13, 0.2, 0.5}) {
      ASSERT_TRUE(db->Sample(*ref, t, options, PoseBuffer{a, {}, {}}).ok());
      ASSERT_TRUE(sampler->Sample(t, options, PoseBuffer{b, {}, {}}).ok());
      for (uint32_t j = 0; j < motion.joint_count(); ++j) ASSERT_TRUE(SameBits(a[j], b[j])) << t;
    }
  }
}

TEST(LossyReads, ViewsAreNotSupportedAndNameTheMotion) {
  TempDir dir;
  auto db = OpenWriter(dir / "views.mocapdb");
  ASSERT_TRUE(db->Put("walk", LossyShapeMotion(LossyShape::kBranchy, 20, 1), Lossy("full")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("walk");
  auto view = db->Rotations(*ref, 1, FrameRange{0, 20});
  ASSERT_FALSE(view.ok());
  EXPECT_TRUE(view.status().IsNotSupported());
  EXPECT_NE(view.status().message().find("'walk' is lossy-coded"), std::string::npos)
      << view.status().ToString();
  EXPECT_FALSE(db->Translations(*ref, 0, FrameRange{0, 20}).ok());
  EXPECT_EQ(LayoutName(ref->layout()), "full+lossy");
}

TEST(LossyReads, RelayoutBetweenEveryKindAndCompactionKeepTheNumbers) {
  const Motion motion = LossyShapeMotion(LossyShape::kDeepChain, 50, 9);
  TempDir dir;
  auto db = OpenWriter(dir / "relayout.mocapdb");
  ASSERT_TRUE(db->Put("m", motion, Lossy("frame:10")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto decoded = db->ReadMotion(*db->Find("m"), FrameRange{0, 50});
  ASSERT_TRUE(decoded.ok());
  const double first_max = (*db->LossyError(*db->Find("m")))->max_error;
  // To every lossless layout: the decoded numbers, exactly, and no longer lossy.
  for (const char* compression : {"none", "zstd:3"}) {
    for (const char* mode : kModes) {
      ASSERT_TRUE(db->Relayout("m", MakeLayout(mode, compression)).ok());
      ASSERT_TRUE(db->Commit().ok());
      auto ref = db->Find("m");
      auto read = db->ReadMotion(*ref, FrameRange{0, 50});
      ASSERT_TRUE(read.ok()) << mode << " " << compression;
      ExpectSameFrames(*decoded, FrameRange{0, 50}, *read);
      EXPECT_FALSE((*db->LossyError(*ref)).has_value());
    }
  }
  // Lossy again: from the lossless copy the error is measured against its
  // numbers (the first decode); from a lossy motion it adds to the old one.
  ASSERT_TRUE(db->Relayout("m", Lossy("joint")).ok());
  ASSERT_TRUE(db->Commit().ok());
  ASSERT_TRUE(db->Relayout("m", Lossy("full", "lossy:0.02u:3u")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("m");
  auto info = db->LossyError(*ref);
  ASSERT_TRUE(info.ok() && info->has_value());
  EXPECT_TRUE((*info)->inherited);
  EXPECT_GE((*info)->max_error, first_max);
  auto relaid = db->ReadMotion(*ref, FrameRange{0, 50});
  ASSERT_TRUE(relaid.ok());
  double from_first_decode = 0, from_source = 0;
  for (double e : VirtualVertexErrors(*decoded, *relaid, 3.0)) {
    from_first_decode = std::max(from_first_decode, e);
  }
  for (double e : VirtualVertexErrors(motion, *relaid, 3.0)) from_source = std::max(from_source, e);
  EXPECT_LE(from_first_decode, (*info)->max_error + 1e-9);
  EXPECT_LE(from_source, first_max + (*info)->max_error + 1e-9);
  ASSERT_TRUE(db->Compact().ok());
  EXPECT_TRUE(db->Check().ok());
  auto compacted = db->ReadMotion(*db->Find("m"), FrameRange{0, 50});
  ASSERT_TRUE(compacted.ok());
  ExpectSameFrames(*relaid, FrameRange{0, 50}, *compacted);
}

}  // namespace
}  // namespace mocapdb::testing
