// The generated corpus (generated_corpus/): structure of the skeletons, smoothness
// and determinism of the motion, validity of the ELAN annotations.
#include "generated_corpus/synthetic_corpus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace mocapdb::synth {
namespace {

TEST(CmuLikeSkeleton, HasThirtyOneJointsAndSevenEndSites) {
  auto skeleton = CmuLikeSkeleton();
  ASSERT_NE(skeleton, nullptr);
  EXPECT_EQ(skeleton->joint_count(), 31u);
  EXPECT_EQ(skeleton->end_sites().size(), 7u);
  EXPECT_EQ(skeleton->joint(0).name, "Hips");
  EXPECT_EQ(skeleton->joint(0).channels,
            (std::vector<Channel>{Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                  Channel::kZrotation, Channel::kYrotation, Channel::kXrotation}));
  for (size_t j = 1; j < skeleton->joint_count(); ++j) {
    EXPECT_EQ(skeleton->joint(j).channels,
              (std::vector<Channel>{Channel::kZrotation, Channel::kYrotation, Channel::kXrotation}))
        << skeleton->joint(j).name;
  }
  EXPECT_EQ(skeleton->channel_count(), 96u);
  EXPECT_EQ(skeleton->translated_joints().size(), 1u);
  EXPECT_EQ(skeleton->FindJoint("RThumb"), 30);
  EXPECT_EQ(CmuLikeSkeleton(), skeleton) << "one shared skeleton";
}

TEST(SkeletonWithJoints, HasExactlyTheJointCountAsked) {
  for (uint32_t joints : {1u, 2u, 6u, 31u, 38u, 100u, 257u}) {
    auto skeleton = SkeletonWithJoints(joints);
    ASSERT_NE(skeleton, nullptr) << joints;
    EXPECT_EQ(skeleton->joint_count(), joints);
    EXPECT_GE(skeleton->end_sites().size(), 1u);
    for (size_t j = 1; j < skeleton->joint_count(); ++j) {
      EXPECT_LT(skeleton->joint(j).parent, static_cast<int32_t>(j));
      EXPECT_GE(skeleton->joint(j).parent, 0);
    }
  }
}

TEST(GenerateMotion, RotationsAreUnitAndCanonical) {
  Motion motion = GenerateMotion(CmuLikeSkeleton(), 240, 7);
  ASSERT_EQ(motion.frame_count, 240u);
  ASSERT_EQ(motion.rotations.size(), 240u * 31u);
  ASSERT_EQ(motion.translations.size(), 240u);
  EXPECT_DOUBLE_EQ(motion.frame_time, 1.0 / 120);
  for (const Quat& q : motion.rotations) {
    EXPECT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0f, 1e-6f);
    EXPECT_GE(q.w, 0.0f);
  }
}

TEST(GenerateMotion, AdjacentFramesAreCloseAsInRealCapture) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Motion motion = GenerateMotion(CmuLikeSkeleton(), 600, seed);
    double max_step = 0.0;
    for (uint32_t f = 1; f < motion.frame_count; ++f) {
      for (uint32_t j = 0; j < 31; ++j) {
        max_step = std::max<double>(
            max_step, GeodesicAngle(motion.rotation(f, j), motion.rotation(f - 1, j)));
      }
      Vec3 a = motion.RootPosition(f - 1);
      Vec3 b = motion.RootPosition(f);
      EXPECT_LT(std::hypot(b.x - a.x, b.y - a.y, b.z - a.z), 0.5f) << "seed " << seed;
    }
    // 0.05 rad per frame at 120 fps is 344 degrees per second.
    EXPECT_LT(max_step, 0.05) << "seed " << seed;
  }
}

TEST(GenerateMotion, MovesLimbsAndKeepsSomeJointsConstant) {
  Motion motion = GenerateMotion(CmuLikeSkeleton(), 600, 3);
  auto range = [&](const char* name) {
    uint32_t j = static_cast<uint32_t>(motion.skeleton->FindJoint(name));
    double widest = 0.0;
    for (uint32_t f = 0; f < motion.frame_count; ++f) {
      widest =
          std::max<double>(widest, GeodesicAngle(motion.rotation(f, j), motion.rotation(0, j)));
    }
    return widest;
  };
  auto constant = [&](const char* name) {
    uint32_t j = static_cast<uint32_t>(motion.skeleton->FindJoint(name));
    for (uint32_t f = 1; f < motion.frame_count; ++f) {
      if (!(motion.rotation(f, j) == motion.rotation(0, j))) return false;
    }
    return true;
  };
  EXPECT_GT(range("LeftUpLeg"), 0.1);
  EXPECT_GT(range("RightLeg"), 0.1);
  EXPECT_GT(range("LeftArm"), 0.05);
  EXPECT_FALSE(constant("Head"));
  EXPECT_TRUE(constant("LHipJoint"));
  EXPECT_TRUE(constant("LeftFingerBase"));
  EXPECT_TRUE(constant("RThumb"));
}

TEST(GenerateMotion, DeterministicForASeedAndDifferentAcrossSeeds) {
  Motion a = GenerateMotion(CmuLikeSkeleton(), 100, 42);
  Motion b = GenerateMotion(CmuLikeSkeleton(), 100, 42);
  Motion c = GenerateMotion(CmuLikeSkeleton(), 100, 43);
  EXPECT_EQ(a.rotations, b.rotations);
  EXPECT_EQ(a.translations, b.translations);
  EXPECT_NE(a.rotations, c.rotations);
}

TEST(GenerateMotion, WorksOnAnySkeletonAndCopiesABorrowedOne) {
  auto skeleton = SkeletonWithJoints(57);
  Motion motion = GenerateMotion(*skeleton, 50, 1);
  ASSERT_NE(motion.skeleton, nullptr);
  EXPECT_EQ(*motion.skeleton, *skeleton);
  EXPECT_EQ(motion.rotations.size(), 50u * 57u);
  EXPECT_EQ(GenerateMotion(skeleton, 50, 1).rotations, motion.rotations);
}

TEST(GenerateMotion, ZeroFramesIsAnEmptyMotion) {
  Motion motion = GenerateMotion(CmuLikeSkeleton(), 0, 1);
  EXPECT_EQ(motion.frame_count, 0u);
  EXPECT_TRUE(motion.rotations.empty());
}

struct ElanSegment {
  uint32_t begin;
  uint32_t end;
  std::string value;
};

// A deliberately small reader for the generator's own output: tiers of
// ALIGNABLE_ANNOTATIONs resolved through TIME_SLOTs.
std::map<std::string, std::vector<ElanSegment>> ReadTiers(const std::string& eaf) {
  std::map<std::string, uint32_t> slots;
  std::regex slot_re(R"re(TIME_SLOT_ID="(ts\d+)" TIME_VALUE="(\d+)")re");
  for (std::sregex_iterator it(eaf.begin(), eaf.end(), slot_re), end; it != end; ++it) {
    slots[(*it)[1]] = static_cast<uint32_t>(std::stoul((*it)[2]));
  }
  std::map<std::string, std::vector<ElanSegment>> tiers;
  std::regex tier_re(R"re(TIER_ID="(\w+)"[^>]*>([\s\S]*?)</TIER>)re");
  std::regex annotation_re(
      R"re(TIME_SLOT_REF1="(ts\d+)" TIME_SLOT_REF2="(ts\d+)">\s*<ANNOTATION_VALUE>(\w+)<)re");
  for (std::sregex_iterator it(eaf.begin(), eaf.end(), tier_re), end; it != end; ++it) {
    std::string body = (*it)[2];
    auto& segments = tiers[(*it)[1]];
    for (std::sregex_iterator a(body.begin(), body.end(), annotation_re); a != end; ++a) {
      segments.push_back(ElanSegment{slots.at((*a)[1]), slots.at((*a)[2]), (*a)[3]});
    }
  }
  return tiers;
}

TEST(GenerateElan, PhasesNestAndStayInsideTheMotion) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    std::string eaf = GenerateElan("synth_0001", 1200, 1.0 / 120, seed);
    EXPECT_NE(eaf.find("FORMAT=\"3.0\""), std::string::npos);
    EXPECT_NE(eaf.find("PARENT_REF=\"Dribble\""), std::string::npos);
    EXPECT_NE(eaf.find("CONSTRAINTS=\"Included_In\""), std::string::npos);
    auto tiers = ReadTiers(eaf);
    ASSERT_EQ(tiers.size(), 3u);
    const auto& dribble = tiers["Dribble"];
    const auto& hands = tiers["Hand"];
    const auto& actions = tiers["Action"];
    ASSERT_FALSE(dribble.empty());
    ASSERT_EQ(hands.size(), dribble.size());
    ASSERT_FALSE(actions.empty());
    EXPECT_EQ(actions.front().begin, 0u);
    EXPECT_EQ(actions.back().end, 10000u);
    for (size_t i = 0; i < dribble.size(); ++i) {
      EXPECT_LT(dribble[i].begin, dribble[i].end);
      EXPECT_LE(dribble[i].end, 10000u);
      if (i > 0) {
        EXPECT_EQ(dribble[i].begin, dribble[i - 1].end);
      }
      EXPECT_GE(hands[i].begin, dribble[i].begin);
      EXPECT_LE(hands[i].end, dribble[i].end);
      EXPECT_LT(hands[i].begin, hands[i].end);
      EXPECT_TRUE(hands[i].value == "Rhand" || hands[i].value == "Lhand");
      EXPECT_TRUE(dribble[i].value == "ForwardD" || dribble[i].value == "BackwardD" ||
                  dribble[i].value == "StillD");
    }
  }
}

TEST(GenerateElan, DeterministicForASeed) {
  EXPECT_EQ(GenerateElan("k", 900, 1.0 / 120, 5), GenerateElan("k", 900, 1.0 / 120, 5));
  EXPECT_NE(GenerateElan("k", 900, 1.0 / 120, 5), GenerateElan("k", 900, 1.0 / 120, 6));
}

TEST(GenerateElan, EscapesTheKeyAndHandlesAnEmptyMotion) {
  std::string eaf = GenerateElan("a&b<c>\"", 0, 1.0 / 120, 1);
  EXPECT_NE(eaf.find("a&amp;b&lt;c&gt;&quot;.bvh"), std::string::npos);
  EXPECT_EQ(eaf.find("<ANNOTATION>"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb::synth
