#include "features/structural_legs.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mocapdb {
namespace {

bool IsDownward(const Vec3& bone) {
  return bone.y < 0 && std::fabs(bone.y) >= std::hypot(bone.x, bone.z);
}

bool IsZero(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// A leaf below the hips that may end a leg: its chain from the hips (hips
// first) and its foot.
struct Candidate {
  std::vector<uint32_t> chain;
  uint32_t foot = 0;
  float end_height = 0;
};

std::vector<Vec3> BindPose(const Skeleton& skeleton) {
  std::vector<Vec3> at(skeleton.joint_count());
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const Vec3 base = joint.parent < 0 ? Vec3{} : at[joint.parent];
    at[j] = {base.x + joint.offset.x, base.y + joint.offset.y, base.z + joint.offset.z};
  }
  return at;
}

std::vector<Candidate> LegCandidates(const Skeleton& skeleton, uint32_t hips,
                                     const std::vector<Vec3>& at) {
  std::vector<bool> has_child(skeleton.joint_count(), false);
  for (const Joint& joint : skeleton.joints()) {
    if (joint.parent >= 0) has_child[joint.parent] = true;
  }
  std::vector<Candidate> candidates;
  for (uint32_t leaf = hips + 1; leaf < skeleton.joint_count(); ++leaf) {
    if (has_child[leaf]) continue;
    Candidate c;
    for (int32_t j = leaf; j >= 0 && static_cast<uint32_t>(j) != hips;
         j = skeleton.joint(j).parent) {
      c.chain.push_back(static_cast<uint32_t>(j));
      if (skeleton.joint(j).parent < 0) c.chain.clear();  // not below the hips
    }
    if (c.chain.empty()) continue;
    c.chain.push_back(hips);
    std::reverse(c.chain.begin(), c.chain.end());
    // Walking up from the leaf, the first joint with a downward bone is the foot.
    bool found = false;
    for (size_t i = c.chain.size() - 1; i > 0 && !found; --i) {
      if (IsDownward(skeleton.joint(c.chain[i]).offset)) {
        c.foot = c.chain[i];
        found = true;
      }
    }
    // A leg ends below the hips; a rig that does not stand in its bind pose has none.
    if (!found || !(at[leaf].y < at[hips].y)) continue;
    c.end_height = at[leaf].y;
    candidates.push_back(std::move(c));
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) {
                     if (a.end_height != b.end_height) return a.end_height < b.end_height;
                     return a.chain.size() > b.chain.size();
                   });
  return candidates;
}

// The index in both chains of the last joint they share.
size_t PartingIndex(const Candidate& a, const Candidate& b) {
  size_t i = 0;
  while (i + 1 < a.chain.size() && i + 1 < b.chain.size() && a.chain[i + 1] == b.chain[i + 1]) ++i;
  return i;
}

std::optional<uint32_t> Upleg(const Skeleton& skeleton, const Candidate& leg, size_t parting) {
  for (size_t i = parting + 1; i < leg.chain.size(); ++i) {
    if (!IsZero(skeleton.joint(leg.chain[i]).offset)) return leg.chain[i];
  }
  return std::nullopt;
}

bool Contains(const std::vector<uint32_t>& chain, uint32_t joint) {
  return std::find(chain.begin(), chain.end(), joint) != chain.end();
}

// The horizontal direction of the bones below a foot, summed.
void AddToes(const Skeleton& skeleton, const Candidate& leg, Vec3* forward) {
  auto foot = std::find(leg.chain.begin(), leg.chain.end(), leg.foot);
  for (auto it = foot + 1; it != leg.chain.end(); ++it) {
    forward->x += skeleton.joint(*it).offset.x;
    forward->z += skeleton.joint(*it).offset.z;
  }
}

}  // namespace

std::optional<uint32_t> StructuralHips(const Skeleton& skeleton) {
  if (skeleton.joint_count() == 0) return std::nullopt;
  uint32_t joint = 0;
  while (true) {
    std::vector<uint32_t> children;
    for (uint32_t j = joint + 1; j < skeleton.joint_count(); ++j) {
      if (skeleton.joint(j).parent == static_cast<int32_t>(joint)) children.push_back(j);
    }
    if (children.size() != 1) return joint;
    joint = children.front();
  }
}

StructuralLegs FindStructuralLegs(const Skeleton& skeleton, uint32_t hips) {
  StructuralLegs legs;
  const std::vector<Vec3> at = BindPose(skeleton);
  const std::vector<Candidate> candidates = LegCandidates(skeleton, hips, at);
  if (candidates.empty()) {
    legs.failure = "no chain from the hips ends below them with a downward bone";
    return legs;
  }
  const Candidate& first = candidates.front();
  const Candidate* second = nullptr;
  for (size_t i = 1; i < candidates.size() && second == nullptr; ++i) {
    const Candidate& c = candidates[i];
    if (c.foot != first.foot && !Contains(c.chain, first.foot) && !Contains(first.chain, c.foot)) {
      second = &c;
    }
  }
  if (second == nullptr) {
    legs.failure = "only one leg below the hips";
    return legs;
  }
  const size_t parting = PartingIndex(first, *second);
  std::optional<uint32_t> up1 = Upleg(skeleton, first, parting);
  std::optional<uint32_t> up2 = Upleg(skeleton, *second, parting);
  if (!up1 || !up2) {
    legs.failure = "a leg has no bone of non-zero length";
    return legs;
  }
  if (!(at[first.foot].y < at[*up1].y) || !(at[second->foot].y < at[*up2].y)) {
    legs.failure = "a foot is not below its upleg in the bind pose";
    return legs;
  }
  Vec3 forward{};
  AddToes(skeleton, first, &forward);
  AddToes(skeleton, *second, &forward);
  if (forward.x == 0 && forward.z == 0) forward.z = 1;
  // Left of the facing F is (F.z, 0, -F.x) (section 3).
  auto along_left = [&](uint32_t j) { return at[j].x * forward.z - at[j].z * forward.x; };
  const float a = along_left(*up1), b = along_left(*up2);
  if (a == b) {
    legs.failure = "the two legs are not apart along the character's left";
    return legs;
  }
  const bool first_is_left = a > b;
  legs.left_upleg = first_is_left ? up1 : up2;
  legs.right_upleg = first_is_left ? up2 : up1;
  legs.left_foot = first_is_left ? first.foot : second->foot;
  legs.right_foot = first_is_left ? second->foot : first.foot;
  return legs;
}

}  // namespace mocapdb
