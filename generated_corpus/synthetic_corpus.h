// The generated corpus: CMU-like skeletons, smooth plausible motion and ELAN
// phase annotations, for demos, tests and scale benchmarks when real data is
// absent or too small.
//
// Everything here is deterministic: the same arguments give the same bytes on
// every platform (a private SplitMix64 generator, never std:: distributions).
// Motion is not noise: every joint angle is a sum of a few low-frequency
// sinusoids (the legs and arms locked to one gait frequency per motion, left and
// right half a cycle apart), the root walks a smooth curving path with its
// heading following the path, and some joints stay constant as in real CMU data.
// All functions are pure and thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/skeleton.h"

namespace mocapdb::synth {

// The channels of the generated rigs, CMU's layout: the root's six, every other joint's three.
inline const std::vector<Channel> kRootChannels = {Channel::kXposition, Channel::kYposition,
                                                   Channel::kZposition, Channel::kZrotation,
                                                   Channel::kYrotation, Channel::kXrotation};
// A skeleton the generators built; they build valid ones by construction, so a failure is a
// bug and gives nullptr.
inline std::shared_ptr<const Skeleton> BuildOrDie(SkeletonBuilder& builder) {
  auto built = builder.Build();
  return built.ok() ? std::move(built).value() : nullptr;
}
inline const std::vector<Channel> kJointChannels = {Channel::kZrotation, Channel::kYrotation,
                                                    Channel::kXrotation};

// The CMU skeleton of the classic BVH conversion: 31 joints (Hips with
// Xposition Yposition Zposition Zrotation Yrotation Xrotation, every other joint
// Zrotation Yrotation Xrotation) plus 7 End Sites, 38 nodes in all (the paper's
// "38 joints"), with the offsets of CMU subject 02.
std::shared_ptr<const Skeleton> CmuLikeSkeleton();

// The naming styles of real rigs (spec/features.md section 2.1.1), each
// renaming the CMU-like skeleton's joints: kCmu keeps them (LeftUpLeg), the
// others spell hips, thighs, shins, feet and toes their way (section comments
// in synthetic_rigs.cc); kUnnamed names every joint "joint_<index>", so only the
// structure can bind it.
enum class RigNaming {
  kCmu,               // Hips, LeftUpLeg, LeftFoot
  kMixamoNumbered,    // mixamorig7:Hips, mixamorig7:LeftUpLeg
  kCharacterCreator,  // CC_Base_Hip, CC_Base_L_Thigh, CC_Base_L_Foot
  kSuffix,            // Hips, Thigh_L, Foot_L (Bandai-Namco, Unreal)
  kBlender,           // hips, thigh.L, foot.L
  kLowerPrefix,       // hip, lThigh, lShin, lFoot (lower-case root)
  kSnakeCase,         // pelvis, l_hip, l_knee, l_ankle
  kSpacedNamespace,   // Bip01 Pelvis, Bip01 L Thigh, Bip01 L Foot (3ds Max biped)
  kSideLast,          // SpineBase... HipLeft, KneeLeft, FootLeft (Kinect), root Hips
  kUpperCase,         // HIPS, LEFT_UPLEG, LEFT_FOOT
  kUnnamed,           // joint_0, joint_1, ...
};
inline constexpr RigNaming kAllRigNamings[] = {
    RigNaming::kCmu,       RigNaming::kMixamoNumbered,  RigNaming::kCharacterCreator,
    RigNaming::kSuffix,    RigNaming::kBlender,         RigNaming::kLowerPrefix,
    RigNaming::kSnakeCase, RigNaming::kSpacedNamespace, RigNaming::kSideLast,
    RigNaming::kUpperCase, RigNaming::kUnnamed};
const char* RigNamingName(RigNaming naming);

// The CMU-like skeleton (same parents and offsets) with its joints named in
// `naming`'s style.
std::shared_ptr<const Skeleton> NamedRigSkeleton(RigNaming naming);

// A four-legged rig named like the MANN dog: Hips (root, six channels), hind
// legs LeftUpLeg/LeftLeg/LeftFoot/LeftToeBase, a spine forward along +z, front
// legs LeftShoulder/LeftArm/LeftForeArm/LeftHand/LeftHandToe, a neck, a head and
// a tail; every paw's toe ends on the ground (y = 0) in the bind pose.
std::shared_ptr<const Skeleton> QuadrupedSkeleton();

// A skeleton of `joints` joints for scale benchmarks: a Hips root with six
// channels and five limb chains that grow in turn, every other joint with
// three rotation channels Z Y X, an End Site on every chain tip.
// REQUIRES: joints >= 1.
std::shared_ptr<const Skeleton> SkeletonWithJoints(uint32_t joints);

// `frames` frames of smooth motion on `skeleton`, deterministic for `seed`.
// Rotations are unit and canonical (w >= 0); the root (joint 0, when it has
// position channels) walks on the XZ plane at hip height. Joints named like
// CMU's drive their own amplitudes (legs swing, knees bend one way, fingers and
// hip joints stay constant); other names get seeded small amplitudes.
Motion GenerateMotion(std::shared_ptr<const Skeleton> skeleton, uint32_t frames, uint64_t seed,
                      double frame_time = 1.0 / 120);
// The same, on a copy of `skeleton` owned by the returned motion.
Motion GenerateMotion(const Skeleton& skeleton, uint32_t frames, uint64_t seed,
                      double frame_time = 1.0 / 120);

// An ELAN 3.0 document (.eaf text) annotating a motion of `frames` frames at
// `frame_time` s, deterministic for `seed`, on the tiers of the CMU subject 6
// annotations:
//   Dribble  phases ForwardD, BackwardD, StillD, back to back over a middle part
//   Hand     child of Dribble (Included_In): Rhand or Lhand, one segment inside
//            each dribble phase
//   Action   Walk, SideStep, TurnLeft, TurnRight, Crossover, Shoot, back to back
//            over the whole motion
// Times are whole milliseconds within [0, frames * frame_time]. `key` names the
// media file (key + ".bvh").
std::string GenerateElan(const std::string& key, uint32_t frames, double frame_time, uint64_t seed);

// `text` as XML character data or an attribute value: & < > " ' become the
// five predefined entities, every other byte is kept (UTF-8 passes through).
// The one escape of the annotation writers, GenerateElan's and the tests'.
std::string EscapeXml(std::string_view text);

}  // namespace mocapdb::synth
