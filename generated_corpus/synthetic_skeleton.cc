#include <array>
#include <string>
#include <utility>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::synth {
namespace {

struct CmuJoint {
  const char* name;
  int32_t parent;
  Vec3 offset;
  bool end_site;  // an End Site (offset 0 0 0, as in the CMU conversion) hangs from it
};

// CMU subject 02 in the classic conversion, in declaration order.
constexpr std::array<CmuJoint, 31> kCmuJoints = {{
    {"Hips", -1, {0, 0, 0}, false},
    {"LHipJoint", 0, {0, 0, 0}, false},
    {"LeftUpLeg", 1, {1.36306f, -1.79463f, 0.83929f}, false},
    {"LeftLeg", 2, {2.44811f, -6.72613f, 0}, false},
    {"LeftFoot", 3, {2.5622f, -7.03959f, 0}, false},
    {"LeftToeBase", 4, {0.15764f, -0.43311f, 2.32255f}, true},
    {"RHipJoint", 0, {0, 0, 0}, false},
    {"RightUpLeg", 6, {-1.30552f, -1.79463f, 0.83929f}, false},
    {"RightLeg", 7, {-2.54253f, -6.98555f, 0}, false},
    {"RightFoot", 8, {-2.56826f, -7.05623f, 0}, false},
    {"RightToeBase", 9, {-0.16473f, -0.45259f, 2.36315f}, true},
    {"LowerBack", 0, {0, 0, 0}, false},
    {"Spine", 11, {0.02827f, 2.03559f, -0.19338f}, false},
    {"Spine1", 12, {0.05672f, 2.04885f, -0.04275f}, false},
    {"Neck", 13, {0, 0, 0}, false},
    {"Neck1", 14, {-0.05417f, 1.74624f, 0.17202f}, false},
    {"Head", 15, {0.10407f, 1.76136f, -0.12397f}, true},
    {"LeftShoulder", 13, {0, 0, 0}, false},
    {"LeftArm", 17, {3.36241f, 1.20089f, -0.31121f}, false},
    {"LeftForeArm", 18, {4.983f, 0, 0}, false},
    {"LeftHand", 19, {3.48356f, 0, 0}, false},
    {"LeftFingerBase", 20, {0, 0, 0}, false},
    {"LeftHandIndex1", 21, {0.71526f, 0, 0}, true},
    {"LThumb", 20, {0, 0, 0}, true},
    {"RightShoulder", 13, {0, 0, 0}, false},
    {"RightArm", 24, {-3.1366f, 1.37405f, -0.40465f}, false},
    {"RightForeArm", 25, {-5.2419f, 0, 0}, false},
    {"RightHand", 26, {-3.44417f, 0, 0}, false},
    {"RightFingerBase", 27, {0, 0, 0}, false},
    {"RightHandIndex1", 28, {-0.62253f, 0, 0}, true},
    {"RThumb", 27, {0, 0, 0}, true},
}};

}  // namespace

std::shared_ptr<const Skeleton> CmuLikeSkeleton() {
  static const std::shared_ptr<const Skeleton> skeleton = [] {
    SkeletonBuilder builder;
    for (const CmuJoint& joint : kCmuJoints) {
      uint32_t index = builder.AddJoint(joint.name, joint.parent, joint.offset,
                                        joint.parent < 0 ? kRootChannels : kJointChannels);
      if (joint.end_site) builder.AddEndSite(static_cast<int32_t>(index), Vec3{});
    }
    return BuildOrDie(builder);
  }();
  return skeleton;
}

std::shared_ptr<const Skeleton> SkeletonWithJoints(uint32_t joints) {
  struct Chain {
    const char* name;
    Vec3 first_offset;  // from the root to the chain's first joint
    Vec3 step;          // between consecutive joints of the chain
  };
  static constexpr std::array<Chain, 5> kChains = {{
      {"LeftLeg", {1.4f, -1.8f, 0.8f}, {0.3f, -3.5f, 0.1f}},
      {"RightLeg", {-1.4f, -1.8f, 0.8f}, {-0.3f, -3.5f, 0.1f}},
      {"Spine", {0.0f, 2.0f, -0.2f}, {0.0f, 1.8f, 0.0f}},
      {"LeftArm", {3.4f, 5.2f, -0.3f}, {2.5f, 0.0f, 0.0f}},
      {"RightArm", {-3.4f, 5.2f, -0.3f}, {-2.5f, 0.0f, 0.0f}},
  }};
  if (joints == 0) joints = 1;
  // Joint i > 0 belongs to chain (i - 1) % 5, so the chains grow in turn; they
  // are declared one after the other because BVH nests each chain depth first.
  std::array<uint32_t, kChains.size()> lengths{};
  for (uint32_t i = 1; i < joints; ++i) ++lengths[(i - 1) % kChains.size()];

  SkeletonBuilder builder;
  builder.AddJoint("Hips", -1, Vec3{}, kRootChannels);
  for (size_t c = 0; c < kChains.size(); ++c) {
    int32_t parent = 0;
    for (uint32_t k = 0; k < lengths[c]; ++k) {
      Vec3 offset = k == 0 ? kChains[c].first_offset : kChains[c].step;
      parent = static_cast<int32_t>(
          builder.AddJoint(std::string(kChains[c].name) + "_" + std::to_string(k + 1), parent,
                           offset, kJointChannels));
    }
    if (lengths[c] > 0) builder.AddEndSite(parent, kChains[c].step);
  }
  if (joints == 1) builder.AddEndSite(0, Vec3{0.0f, 1.0f, 0.0f});
  return BuildOrDie(builder);
}

}  // namespace mocapdb::synth
