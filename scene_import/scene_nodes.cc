#include "scene_import/scene_nodes.h"

#include <assimp/material.h>

#include <algorithm>
#include <string_view>
#include <utility>

namespace mocapdb::scene_internal {

int32_t SceneNodes::Find(const aiString& name) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].node->mName == name) return static_cast<int32_t>(i);
  }
  return -1;
}

SceneNodes FlattenNodes(const aiNode& root) {
  SceneNodes flat;
  // (node, parent index); children pushed in reverse so they come out in file order.
  std::vector<std::pair<const aiNode*, int32_t>> pending{{&root, -1}};
  while (!pending.empty()) {
    auto [node, parent] = pending.back();
    pending.pop_back();
    const auto index = static_cast<int32_t>(flat.nodes.size());
    flat.nodes.push_back({node, parent});
    for (unsigned i = node->mNumChildren; i-- > 0;) {
      if (node->mChildren[i] != nullptr) pending.push_back({node->mChildren[i], index});
    }
  }
  return flat;
}

namespace {

bool IsPlaceholder(const aiScene& scene, const aiMesh& mesh) {
  if (mesh.mMaterialIndex >= scene.mNumMaterials) return false;
  const aiMaterial* material = scene.mMaterials[mesh.mMaterialIndex];
  aiString name;
  return material != nullptr && material->Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS &&
         std::string_view(name.C_Str()) == "SkeletonMaterial";
}

}  // namespace

std::vector<int32_t> SkinNodes(const aiScene& scene, const SceneNodes& nodes,
                               std::vector<std::string>* missing) {
  std::vector<bool> seen(nodes.nodes.size(), false);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr || IsPlaceholder(scene, *mesh)) continue;
    for (unsigned b = 0; mesh != nullptr && b < mesh->mNumBones; ++b) {
      const int32_t node = nodes.Find(mesh->mBones[b]->mName);
      if (node < 0) {
        missing->push_back(mesh->mBones[b]->mName.C_Str());
      } else {
        seen[static_cast<size_t>(node)] = true;
      }
    }
  }
  std::vector<int32_t> out;
  for (size_t i = 0; i < seen.size(); ++i) {
    if (seen[i]) out.push_back(static_cast<int32_t>(i));
  }
  return out;
}

std::vector<int32_t> JointsBetween(const SceneNodes& nodes, const std::vector<bool>& marked) {
  const size_t count = nodes.nodes.size();
  // below[i]: i or a descendant is marked (children follow their parent, so walk backwards);
  // above[i]: i or an ancestor is marked.
  std::vector<bool> below(marked), above(marked), child_below(count, false);
  for (size_t i = count; i-- > 0;) {
    const int32_t parent = nodes.nodes[i].parent;
    if (parent >= 0 && below[i]) {
      below[static_cast<size_t>(parent)] = true;
      child_below[static_cast<size_t>(parent)] = true;
    }
  }
  std::vector<int32_t> joints;
  for (size_t i = 0; i < count; ++i) {
    const int32_t parent = nodes.nodes[i].parent;
    const bool parent_above = parent >= 0 && above[static_cast<size_t>(parent)];
    if (parent_above) above[i] = true;
    if (marked[i] || (parent_above && child_below[i])) joints.push_back(static_cast<int32_t>(i));
  }
  return joints;
}

std::vector<int32_t> JointsBelow(const SceneNodes& nodes, const std::vector<bool>& marked) {
  std::vector<bool> joint(nodes.nodes.size(), false);
  std::vector<int32_t> joints;
  for (size_t i = 0; i < nodes.nodes.size(); ++i) {
    const int32_t parent = nodes.nodes[i].parent;
    const bool below_joint = parent >= 0 && joint[static_cast<size_t>(parent)];
    joint[i] = marked[i] || (below_joint && nodes.nodes[i].node->mNumMeshes == 0);
    if (joint[i]) joints.push_back(static_cast<int32_t>(i));
  }
  return joints;
}

}  // namespace mocapdb::scene_internal
