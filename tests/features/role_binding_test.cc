// Role binding on real rigs (spec/features.md section 2.1): every naming style
// of the generated rigs, a rig bound by its structure only, skeleton scopes, and
// a four-legged rig with four feet.
#include <gtest/gtest.h>

#include "features/role_names.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/feature_store.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

// The CMU-like skeleton's leg joints (generated_corpus/synthetic_skeleton.cc).
constexpr uint32_t kHips = 0, kLeftUpleg = 2, kLeftFoot = 4, kLeftToe = 5, kRightUpleg = 7,
                   kRightFoot = 9;

const RoleBinding& RoleOf(const FeatureBinding& binding, std::string_view role) {
  for (const RoleBinding& r : binding.roles) {
    if (r.role == role) return r;
  }
  ADD_FAILURE() << "no role " << role;
  return binding.roles.front();
}

TEST(RoleBinding, EveryNamingStyleBindsTheSameJoints) {
  for (synth::RigNaming naming : synth::kAllRigNamings) {
    SCOPED_TRACE(synth::RigNamingName(naming));
    auto skeleton = synth::NamedRigSkeleton(naming);
    auto binding = FeatureSchema::Default().Bind(*skeleton, "rig");
    ASSERT_TRUE(binding.ok()) << binding.status().ToString();
    EXPECT_EQ(binding->joint("hips"), kHips);
    EXPECT_EQ(binding->joint("left_upleg"), kLeftUpleg);
    EXPECT_EQ(binding->joint("left_foot"), kLeftFoot);
    EXPECT_EQ(binding->joint("right_upleg"), kRightUpleg);
    EXPECT_EQ(binding->joint("right_foot"), kRightFoot);
    const BindRule expected =
        naming == synth::RigNaming::kUnnamed ? BindRule::kStructure : BindRule::kName;
    for (const RoleBinding& role : binding->roles) {
      EXPECT_EQ(role.rule, expected) << role.role << ": " << role.detail;
    }
  }
}

TEST(RoleBinding, EverySharedRealRigBindsByName) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  size_t files = 0;
  for (const auto& file : testing::FilesUnder(data / "bvh", ".bvh")) {
    SCOPED_TRACE(file.string());
    auto document = ReadBvhFile(file.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    auto binding = FeatureSchema::Default().Bind(*document->motion.skeleton, file.string());
    ASSERT_TRUE(binding.ok()) << binding.status().ToString();
    for (const RoleBinding& role : binding->roles) {
      EXPECT_EQ(role.rule, BindRule::kName) << role.role << ": " << role.detail;
    }
    ++files;
  }
  EXPECT_EQ(files, 64u);  // data/README.md: 5 + 56 + 3 BVH files
}

TEST(RoleBinding, JointNamesAreReadPastNamespacesWithTheirSide) {
  auto has = [](std::string_view name, Side side, std::string_view part) {
    for (const JointReading& reading : ReadJointName(name)) {
      if (reading.side == side && reading.part == part) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("mixamorig12:LeftUpLeg", Side::kLeft, "upleg"));
  EXPECT_TRUE(has("CC_Base_R_Thigh", Side::kRight, "thigh"));
  EXPECT_TRUE(has("Bip01 L Foot", Side::kLeft, "foot"));
  EXPECT_TRUE(has("lShin", Side::kLeft, "shin"));
  EXPECT_TRUE(has("foot.R", Side::kRight, "foot"));
  EXPECT_TRUE(has("FootLeft", Side::kLeft, "foot"));
  EXPECT_TRUE(has("LEFT_FOOT", Side::kLeft, "foot"));
  EXPECT_TRUE(has("hip", Side::kNone, "hip"));
  // A hip joint is not a thigh, and a word inside another is not that word.
  EXPECT_TRUE(has("LHipJoint", Side::kLeft, "hipjoint"));
  EXPECT_FALSE(has("LHipJoint", Side::kLeft, "hip"));
  EXPECT_FALSE(has("lowerback", Side::kLeft, "owerback"));
}

TEST(RoleBinding, AWordOfSeveralJointsIsPassedOverForTheNext) {
  // Two joints read left "foot": the word binds neither, "ankle" binds.
  SkeletonBuilder builder;
  const std::vector<Channel> channels = {Channel::kZrotation};
  builder.AddJoint("Hips", -1, {0, 0, 0}, channels);
  builder.AddJoint("LeftFoot", 0, {1, -1, 0}, channels);
  builder.AddJoint("l_foot", 0, {1, -1, 0}, channels);
  builder.AddJoint("LeftAnkle", 0, {1, -1, 0}, channels);
  auto skeleton = builder.Build();
  ASSERT_TRUE(skeleton.ok());
  auto schema = FeatureSchema::Parse("feature lf position left_foot 0 1\n", "s");
  ASSERT_TRUE(schema.ok());
  auto roles = schema->Explain(**skeleton, "m");
  ASSERT_TRUE(roles.ok());
  for (const RoleBinding& role : *roles) {
    if (role.role == "left_foot") {
      EXPECT_EQ(role.joint, 3u);
      EXPECT_EQ(role.detail, "word 'ankle' (left)");
    }
  }
}

TEST(RoleBinding, TheStructureSaysItBoundAnUnnamedRig) {
  auto binding =
      FeatureSchema::Default().Bind(*synth::NamedRigSkeleton(synth::RigNaming::kUnnamed), "m");
  ASSERT_TRUE(binding.ok()) << binding.status().ToString();
  const RoleBinding& foot = RoleOf(*binding, "left_foot");
  EXPECT_EQ(BindRuleName(foot.rule), "structure");
  EXPECT_EQ(foot.detail, "bind pose (tried names foot, ankle (left) bound nothing)");
}

TEST(RoleBinding, TheStructureTellsLeftFromRightByTheToes) {
  // The unnamed rig turned to face -z: its left leg is now at -x.
  auto rig = synth::NamedRigSkeleton(synth::RigNaming::kUnnamed);
  SkeletonBuilder builder;
  for (const Joint& joint : rig->joints()) {
    builder.AddJoint(joint.name, joint.parent, {-joint.offset.x, joint.offset.y, -joint.offset.z},
                     joint.channels);
  }
  auto turned = builder.Build();
  ASSERT_TRUE(turned.ok());
  auto binding = FeatureSchema::Default().Bind(**turned, "m");
  ASSERT_TRUE(binding.ok()) << binding.status().ToString();
  EXPECT_EQ(binding->joint("left_foot"), kLeftFoot);
  EXPECT_EQ(binding->joint("right_upleg"), kRightUpleg);
}

TEST(RoleBinding, TheStructureRefusesARigThatDoesNotStandInItsBindPose) {
  // The unnamed rig lying on its back (y and z swapped), as the Character
  // Creator rig's bind pose lies: nothing ends below the hips.
  auto rig = synth::NamedRigSkeleton(synth::RigNaming::kUnnamed);
  SkeletonBuilder builder;
  for (const Joint& joint : rig->joints()) {
    builder.AddJoint(joint.name, joint.parent, {joint.offset.x, joint.offset.z, joint.offset.y},
                     joint.channels);
  }
  auto lying = builder.Build();
  ASSERT_TRUE(lying.ok());
  auto binding = FeatureSchema::Default().Bind(**lying, "m");
  ASSERT_FALSE(binding.ok());
  EXPECT_NE(binding.status().message().find(
                "structure: no chain from the hips ends below them with a downward bone"),
            std::string_view::npos)
      << binding.status().message();
}

TEST(RoleBinding, SkeletonScopesBindEachRigItsOwnWay) {
  auto unnamed = synth::NamedRigSkeleton(synth::RigNaming::kUnnamed);
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(RigHash(*unnamed)));
  const std::string text = std::string("skeleton hash ") + hash +
                           "\njoint left_foot joint_5\n"
                           "skeleton key walk\njoint left_foot LeftToeBase\n"
                           "skeleton any\njoint right_foot RightFoot\n" +
                           FeatureSchema::Default().ToText();
  auto schema = FeatureSchema::Parse(text, "rigs.schema");
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  auto again = FeatureSchema::Parse(schema->ToText(), "canonical");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->ToText(), schema->ToText());

  auto on_unnamed =
      FeatureSchema::Parse(std::string("skeleton hash ") + hash + "\njoint left_foot joint_5\n" +
                               FeatureSchema::Default().ToText(),
                           "s");
  ASSERT_TRUE(on_unnamed.ok());
  auto bound = on_unnamed->Bind(*unnamed, "any");
  ASSERT_TRUE(bound.ok()) << bound.status().ToString();
  EXPECT_EQ(bound->joint("left_foot"), kLeftToe);
  EXPECT_EQ(RoleOf(*bound, "left_foot").detail,
            std::string("joint line (scope skeleton hash ") + hash + ")");

  auto cmu = synth::CmuLikeSkeleton();
  auto walk = schema->Bind(*cmu, "walk");
  ASSERT_TRUE(walk.ok()) << walk.status().ToString();
  EXPECT_EQ(walk->joint("left_foot"), kLeftToe);
  auto run = schema->Bind(*cmu, "run");
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_EQ(run->joint("left_foot"), kLeftFoot);
  EXPECT_EQ(RoleOf(*run, "left_foot").rule, BindRule::kName);
  EXPECT_EQ(RoleOf(*run, "right_foot").rule, BindRule::kExplicit);
}

TEST(RoleBinding, AKeyScopeSelectsEveryMotionOfThatMotionsRig) {
  testing::TempDir dir;
  const std::string path = (dir / "rigs.mocap").string();
  auto unnamed = synth::NamedRigSkeleton(synth::RigNaming::kUnnamed);
  {
    auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    ASSERT_TRUE((*db)->Put("a", synth::GenerateMotion(unnamed, 200, 1), Layout{}).ok());
    ASSERT_TRUE((*db)->Put("b", synth::GenerateMotion(unnamed, 200, 2), Layout{}).ok());
    ASSERT_TRUE(
        (*db)->Put("c", synth::GenerateMotion(synth::CmuLikeSkeleton(), 200, 3), Layout{}).ok());
    auto schema = FeatureSchema::Parse(
        "skeleton key a\njoint left_foot joint_5\n" + FeatureSchema::Default().ToText(), "s");
    ASSERT_TRUE(schema.ok()) << schema.status().ToString();
    ASSERT_TRUE(StageFeatureSchema(db->get(), *schema).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok());
  auto schema = LoadFeatureSchema(**db);
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  auto b = schema->Bind(*unnamed, "b");  // b has a's rig
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->joint("left_foot"), kLeftToe);
  EXPECT_EQ(RoleOf(*b, "left_foot").detail, "joint line (scope skeleton key a)");
  auto c = schema->Bind(*synth::CmuLikeSkeleton(), "c");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->joint("left_foot"), kLeftFoot);
}

TEST(RoleBinding, ABadSkeletonLineIsAnErrorWithItsPlace) {
  auto bad_hash = FeatureSchema::Parse("skeleton hash 12AB\nfeature a position hips 0 1\n", "s");
  ASSERT_FALSE(bad_hash.ok());
  EXPECT_EQ(bad_hash.status().message(),
            "s:1:10: a skeleton hash is 16 lower-case hex digits, not '12AB'");
  auto bad_form = FeatureSchema::Parse("skeleton walk\nfeature a position hips 0 1\n", "s");
  ASSERT_FALSE(bad_form.ok());
  EXPECT_EQ(bad_form.status().message(),
            "s:1:10: expected 'skeleton hash HEX', 'skeleton key KEY' or 'skeleton any'");
}

TEST(RoleBinding, AFourLeggedRigHasFourFeet) {
  // The schema of spec/features.md section 2.5.
  auto schema = FeatureSchema::Parse(
      "feature left_hind_position   position left_foot  0 1\n"
      "feature right_hind_position  position right_foot 0 1\n"
      "feature left_front_position  position left_hand  0 1\n"
      "feature right_front_position position right_hand 0 1\n"
      "feature hip_velocity         velocity hips       0 1\n"
      "feature trajectory_1.00      trajectory hips     1 1\n"
      "feature direction_1.00       direction -         1 1\n",
      "quadruped.schema");
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  auto dog = synth::QuadrupedSkeleton();
  auto binding = schema->Bind(*dog, "dog");
  ASSERT_TRUE(binding.ok()) << binding.status().ToString();
  EXPECT_EQ(dog->joint(binding->joint("left_foot")).name, "LeftFoot");
  EXPECT_EQ(dog->joint(binding->joint("right_hand")).name, "RightHand");
  Motion trot = synth::GenerateMotion(dog, 240, 7);
  auto features = ExtractFeatures(*schema, *binding, trot, "dog");
  ASSERT_TRUE(features.ok()) << features.status().ToString();
  EXPECT_EQ(features->complete_count, 240u - 120u);
  // The front and hind paws are distinct points: their positions differ.
  const std::span<const float> frame = features->frame(0);
  EXPECT_NE(frame[2], frame[8]);  // left hind z vs left front z
}

}  // namespace
}  // namespace mocapdb
