// Generated rigs of every naming style and a four-legged rig: the test data of
// role binding (spec/features.md section 2.1).
#include <map>
#include <string>

#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::synth {
namespace {

// The new names of the CMU joints a style spells its own way (hips, legs); the
// other joints keep their CMU names behind the style's namespace.
struct Style {
  std::string ns;  // put before every joint's name
  std::map<std::string, std::string> names;
};

Style StyleOf(RigNaming naming) {
  auto legs = [](std::string hips, std::string l_hipjoint, std::string l_thigh, std::string l_shin,
                 std::string l_foot, std::string l_toe, std::string r_hipjoint, std::string r_thigh,
                 std::string r_shin, std::string r_foot, std::string r_toe) {
    return std::map<std::string, std::string>{{"Hips", hips},
                                              {"LHipJoint", l_hipjoint},
                                              {"LeftUpLeg", l_thigh},
                                              {"LeftLeg", l_shin},
                                              {"LeftFoot", l_foot},
                                              {"LeftToeBase", l_toe},
                                              {"RHipJoint", r_hipjoint},
                                              {"RightUpLeg", r_thigh},
                                              {"RightLeg", r_shin},
                                              {"RightFoot", r_foot},
                                              {"RightToeBase", r_toe}};
  };
  switch (naming) {
    case RigNaming::kCmu:
      return {};
    case RigNaming::kMixamoNumbered:
      return {"mixamorig7:", {}};
    case RigNaming::kCharacterCreator:
      return {"CC_Base_", legs("Hip", "L_Pelvis", "L_Thigh", "L_Calf", "L_Foot", "L_ToeBase",
                               "R_Pelvis", "R_Thigh", "R_Calf", "R_Foot", "R_ToeBase")};
    case RigNaming::kSuffix:
      return {"", legs("Hips", "Pelvis_L", "Thigh_L", "Calf_L", "Foot_L", "Toe_L", "Pelvis_R",
                       "Thigh_R", "Calf_R", "Foot_R", "Toe_R")};
    case RigNaming::kBlender:
      return {"", legs("hips", "pelvis.L", "thigh.L", "shin.L", "foot.L", "toe.L", "pelvis.R",
                       "thigh.R", "shin.R", "foot.R", "toe.R")};
    case RigNaming::kLowerPrefix:
      return {"", legs("hip", "lButtock", "lThigh", "lShin", "lFoot", "lToe", "rButtock", "rThigh",
                       "rShin", "rFoot", "rToe")};
    case RigNaming::kSnakeCase:
      return {"", legs("pelvis", "l_pelvis_joint", "l_hip", "l_knee", "l_ankle", "l_toe",
                       "r_pelvis_joint", "r_hip", "r_knee", "r_ankle", "r_toe")};
    case RigNaming::kSpacedNamespace:
      return {"Bip01 ", legs("Pelvis", "L Clavicle Hip", "L Thigh", "L Calf", "L Foot", "L Toe0",
                             "R Clavicle Hip", "R Thigh", "R Calf", "R Foot", "R Toe0")};
    case RigNaming::kSideLast:
      return {"", legs("Hips", "HipJointLeft", "HipLeft", "KneeLeft", "AnkleLeft", "ToeLeft",
                       "HipJointRight", "HipRight", "KneeRight", "AnkleRight", "ToeRight")};
    case RigNaming::kUpperCase:
      return {"", legs("HIPS", "LEFT_HIPJOINT", "LEFT_UPLEG", "LEFT_LEG", "LEFT_FOOT", "LEFT_TOE",
                       "RIGHT_HIPJOINT", "RIGHT_UPLEG", "RIGHT_LEG", "RIGHT_FOOT", "RIGHT_TOE")};
    case RigNaming::kUnnamed:
      break;
  }
  return {};
}

}  // namespace

const char* RigNamingName(RigNaming naming) {
  switch (naming) {
    case RigNaming::kCmu:
      return "cmu";
    case RigNaming::kMixamoNumbered:
      return "mixamo_numbered";
    case RigNaming::kCharacterCreator:
      return "character_creator";
    case RigNaming::kSuffix:
      return "suffix";
    case RigNaming::kBlender:
      return "blender";
    case RigNaming::kLowerPrefix:
      return "lower_prefix";
    case RigNaming::kSnakeCase:
      return "snake_case";
    case RigNaming::kSpacedNamespace:
      return "spaced_namespace";
    case RigNaming::kSideLast:
      return "side_last";
    case RigNaming::kUpperCase:
      return "upper_case";
    case RigNaming::kUnnamed:
      return "unnamed";
  }
  return "?";
}

std::shared_ptr<const Skeleton> NamedRigSkeleton(RigNaming naming) {
  const Style style = StyleOf(naming);
  const Skeleton& cmu = *CmuLikeSkeleton();
  SkeletonBuilder builder;
  for (size_t j = 0; j < cmu.joint_count(); ++j) {
    const Joint& joint = cmu.joint(j);
    std::string name;
    if (naming == RigNaming::kUnnamed) {
      name = "joint_" + std::to_string(j);
    } else {
      auto renamed = style.names.find(joint.name);
      name = style.ns + (renamed != style.names.end() ? renamed->second : joint.name);
    }
    builder.AddJoint(std::move(name), joint.parent, joint.offset, joint.channels);
  }
  for (const EndSite& end : cmu.end_sites()) builder.AddEndSite(end.parent, end.offset, end.name);
  return BuildOrDie(builder);
}

std::shared_ptr<const Skeleton> QuadrupedSkeleton() {
  static const std::shared_ptr<const Skeleton> skeleton = [] {
    SkeletonBuilder builder;
    const int32_t hips = builder.AddJoint("Hips", -1, Vec3{0, 5, 0}, kRootChannels);
    auto leg = [&](int32_t parent, const std::vector<std::string>& names, float side,
                   float height) {
      // The first bone goes sideways, then straight down to the paw, then the toe forward.
      int32_t at = builder.AddJoint(names[0], parent, Vec3{side, -0.5f, 0}, kJointChannels);
      const float drop = (height - 1.0f) / static_cast<float>(names.size() - 2);
      for (size_t i = 1; i + 1 < names.size(); ++i) {
        at = builder.AddJoint(names[i], at, Vec3{0, -drop, 0}, kJointChannels);
      }
      at = builder.AddJoint(names.back(), at, Vec3{0, -0.5f, 0.5f}, kJointChannels);
      builder.AddEndSite(at, Vec3{0, 0, 0.3f});
    };
    leg(hips, {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"}, 1.0f, 5.0f);
    leg(hips, {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"}, -1.0f, 5.0f);
    const int32_t spine = builder.AddJoint("Spine", hips, Vec3{0, 0, 3}, kJointChannels);
    const int32_t chest = builder.AddJoint("Spine1", spine, Vec3{0, 0, 3}, kJointChannels);
    leg(chest, {"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "LeftHandToe"}, 1.0f, 5.0f);
    leg(chest, {"RightShoulder", "RightArm", "RightForeArm", "RightHand", "RightHandToe"}, -1.0f,
        5.0f);
    const int32_t neck = builder.AddJoint("Neck", chest, Vec3{0, 1, 1}, kJointChannels);
    const int32_t head = builder.AddJoint("Head", neck, Vec3{0, 0.5f, 1}, kJointChannels);
    builder.AddEndSite(head, Vec3{0, 0, 1});
    const int32_t tail = builder.AddJoint("Tail", hips, Vec3{0, 0, -1}, kJointChannels);
    const int32_t tail1 = builder.AddJoint("Tail1", tail, Vec3{0, -0.2f, -1}, kJointChannels);
    builder.AddEndSite(tail1, Vec3{0, 0, -1});
    return BuildOrDie(builder);
  }();
  return skeleton;
}

}  // namespace mocapdb::synth
