// The feature schema: the default schema, the text form and its errors, and
// binding roles to the joints of CMU, Character Creator, Mixamo and Bandai rigs.
#include "mocapdb/feature_schema.h"

#include <gtest/gtest.h>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

std::shared_ptr<const Skeleton> SkeletonOf(const std::vector<std::string>& names) {
  SkeletonBuilder builder;
  for (size_t i = 0; i < names.size(); ++i) {
    builder.AddJoint(names[i], static_cast<int32_t>(i) - 1, {0, 1, 0},
                     {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation});
  }
  auto skeleton = builder.Build();
  EXPECT_TRUE(skeleton.ok()) << skeleton.status().ToString();
  return *skeleton;
}

TEST(FeatureSchema, DefaultIsHoldensTwentySevenValues) {
  FeatureSchema schema = FeatureSchema::Default();
  EXPECT_EQ(schema.dimensions(), 27u);
  std::vector<std::string> names = schema.DimensionNames();
  ASSERT_EQ(names.size(), 27u);
  EXPECT_EQ(names[0], "left_foot_position.x");
  EXPECT_EQ(names[26], "trajectory_direction_1.00.z");
  EXPECT_EQ(schema.Roles(), (std::vector<std::string>{"hips", "left_foot", "left_upleg",
                                                      "right_foot", "right_upleg"}));
}

TEST(FeatureSchema, CanonicalTextParsesBackToTheSameSchema) {
  FeatureSchema schema = FeatureSchema::Default();
  auto parsed = FeatureSchema::Parse(schema.ToText(), "default");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->ToText(), schema.ToText());
  EXPECT_EQ(parsed->Hash(), schema.Hash());

  auto custom = FeatureSchema::Parse(
      "# a walk schema\r\njoint left_foot LeftToeBase\nfeature lf position left_foot 0 2.5\n"
      "feature past trajectory hips -0.25 1  # the past\n",
      "walk.schema");
  ASSERT_TRUE(custom.ok()) << custom.status().ToString();
  EXPECT_EQ(custom->dimensions(), 5u);
  EXPECT_EQ(custom->features()[0].weight, 2.5);
  EXPECT_EQ(custom->features()[1].offset_seconds, -0.25);
  EXPECT_NE(custom->Hash(), schema.Hash());
}

TEST(FeatureSchema, GroupsAreInTheTextButNotInTheHash) {
  const std::string features =
      "feature lf position left_foot 0 1\nfeature rf position right_foot 0 1\n"
      "feature hv velocity hips 0 1\nfeature t trajectory hips 0.5 1\n";
  auto plain = FeatureSchema::Parse(features, "plain.schema");
  // A group may name features defined after its line; its features are kept in schema order.
  auto grouped =
      FeatureSchema::Parse("group feet rf lf\n" + features + "group motion t hv\n", "g.schema");
  ASSERT_TRUE(plain.ok() && grouped.ok()) << grouped.status().ToString();
  ASSERT_EQ(grouped->groups().size(), 2u);
  EXPECT_EQ(grouped->groups()[0].name, "feet");
  EXPECT_EQ(grouped->groups()[0].features, (std::vector<size_t>{0, 1}));
  EXPECT_EQ(grouped->groups()[1].features, (std::vector<size_t>{2, 3}));
  EXPECT_EQ(grouped->ToText(), plain->ToText() + "group feet lf rf\ngroup motion hv t\n");
  EXPECT_EQ(grouped->Hash(), plain->Hash());
  auto again = FeatureSchema::Parse(grouped->ToText(), "canonical");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->ToText(), grouped->ToText());
  EXPECT_TRUE(FeatureSchema::Default().groups().empty());
}

TEST(FeatureSchema, TextErrorsNameTheFileLineAndColumn) {
  auto expect_error = [](std::string_view text, std::string_view message) {
    auto parsed = FeatureSchema::Parse(text, "walk.schema");
    ASSERT_FALSE(parsed.ok());
    EXPECT_TRUE(parsed.status().IsInvalidArgument());
    EXPECT_NE(parsed.status().message().find(message), std::string_view::npos)
        << parsed.status().message();
  };
  expect_error("\n\nfeature a speed hips 0 1\n",
               "walk.schema:3:11: unknown quantity 'speed' (expected position, velocity, "
               "trajectory or direction)");
  expect_error("feature a position hips zero 1\n", "walk.schema:1:25: expected a finite number");
  expect_error("feature a position hips 0 -1\n",
               "walk.schema:1:27: a weight must be between 0 and 1e6, not '-1'");
  // Beyond float32 (and far below it) the stored weighted values and costs overflow.
  expect_error("feature a position hips 0 1\nfeature b velocity hips 0 1e300\n",
               "walk.schema:2:27: a weight must be between 0 and 1e6, not '1e300'");
  expect_error("feature a position hips 0 1000001\n", "walk.schema:1:27: a weight must be");
  EXPECT_TRUE(FeatureSchema::Parse("feature a position hips 0 1e6\n", "walk.schema").ok());
  expect_error("feature a position hips 0 1\nfeature a velocity hips 0 1\n",
               "walk.schema:2:9: feature 'a' is defined twice");
  expect_error("feature d direction hips 0 1\n", "walk.schema:1:21: a direction feature takes");
  expect_error("bone hips Hips\n", "walk.schema:1:1: unknown line 'bone'");
  expect_error("feature a position hips 0\n", "walk.schema:1:1: expected 'feature NAME");
  expect_error("# nothing\n", "walk.schema: a schema needs at least one feature");
  const std::string two = "feature a position hips 0 1\nfeature b velocity hips 0 1\n";
  expect_error(two + "group g a c\n", "walk.schema:3:11: no feature 'c'");
  expect_error(two + "group g a\ngroup h b a\n",
               "walk.schema:4:11: feature 'a' is already in group 'g'");
  expect_error(two + "group g a\ngroup g b\n", "walk.schema:4:7: group 'g' is defined twice");
  expect_error(two + "group other a\n", "walk.schema:3:7: 'other' names the features in no");
  expect_error(two + "group g\n", "walk.schema:3:1: expected 'group NAME FEATURE...'");
}

TEST(FeatureSchema, BindsTheRigsOfCmuCharacterCreatorMixamoAndBandaiByName) {
  FeatureSchema schema = FeatureSchema::Default();
  struct Rig {
    std::vector<std::string> joints;
    std::string left_foot;
  };
  std::vector<Rig> rigs = {
      {{"Hips", "LeftUpLeg", "LeftFoot", "RightUpLeg", "RightFoot"}, "LeftFoot"},
      {{"CC_Base_Hip", "CC_Base_L_Thigh", "CC_Base_L_Foot", "CC_Base_R_Thigh", "CC_Base_R_Foot"},
       "CC_Base_L_Foot"},
      {{"mixamorig:Hips", "mixamorig:LeftUpLeg", "mixamorig:LeftFoot", "mixamorig:RightUpLeg",
        "mixamorig:RightFoot"},
       "mixamorig:LeftFoot"},
      {{"Hips", "UpperLeg_L", "Foot_L", "UpperLeg_R", "Foot_R"}, "Foot_L"},
  };
  for (const Rig& rig : rigs) {
    auto skeleton = SkeletonOf(rig.joints);
    auto binding = schema.Bind(*skeleton, "rig");
    ASSERT_TRUE(binding.ok()) << binding.status().ToString();
    EXPECT_EQ(skeleton->joint(binding->joint("left_foot")).name, rig.left_foot);
    EXPECT_EQ(binding->joint("hips"), 0u);
    EXPECT_EQ(binding->joint("right_foot"), 4u);
  }
  auto cmu = schema.Bind(*synth::CmuLikeSkeleton(), "synth");
  ASSERT_TRUE(cmu.ok()) << cmu.status().ToString();
}

TEST(FeatureSchema, BindsTheSharedRealRigs) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  FeatureSchema schema = FeatureSchema::Default();
  for (const char* file :
       {"bvh/cmu-hahne/02_01.bvh", "bvh/cmu-iclone/006/006_01.bvh", "bvh/dialects/freebvh.bvh",
        "bvh/dialects/mocapbank_crlf_tabs.bvh", "bvh/dialects/pymo_walk.bvh"}) {
    auto document = ReadBvhFile((data / file).string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    auto binding = schema.Bind(*document->motion.skeleton, file);
    EXPECT_TRUE(binding.ok()) << file << ": " << binding.status().ToString();
  }
}

TEST(FeatureSchema, AMissingRoleIsAnErrorNamingItAndThePatternsTried) {
  auto skeleton = SkeletonOf({"Hips", "LeftUpLeg", "RightUpLeg", "RightFoot"});
  auto binding = FeatureSchema::Default().Bind(*skeleton, "006_01");
  ASSERT_FALSE(binding.ok());
  EXPECT_EQ(binding.status().message(),
            "006_01: no joint for role 'left_foot' (tried names foot, ankle (left); structure: "
            "no chain from the hips ends below them with a downward bone); bind one with a line "
            "'joint left_foot NAME' in a schema file");
}

TEST(FeatureSchema, AnExplicitBindingWinsAndMustNameAJointOfTheSkeleton) {
  auto skeleton = SkeletonOf({"Hips", "LeftUpLeg", "LeftToe", "RightUpLeg", "RightToe"});
  auto schema = FeatureSchema::Parse(
      "joint left_foot LeftToe\njoint right_foot RightToe\n"
      "feature lf position left_foot 0 1\nfeature rf position right_foot 0 1\n",
      "toes.schema");
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  auto binding = schema->Bind(*skeleton, "m");
  ASSERT_TRUE(binding.ok()) << binding.status().ToString();
  EXPECT_EQ(binding->joint("left_foot"), 2u);

  auto wrong = FeatureSchema::Parse("joint left_foot LeftFoot\nfeature lf position left_foot 0 1\n",
                                    "x.schema");
  ASSERT_TRUE(wrong.ok());
  auto failed = wrong->Bind(*skeleton, "m");
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().message(),
            "m: the schema binds role 'left_foot' to joint 'LeftFoot', which this skeleton does "
            "not have");
}

}  // namespace
}  // namespace mocapdb
