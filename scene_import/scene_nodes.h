// The scene's node tree flattened depth first, and the choice of which nodes are joints
// (spec/scene-import.md section 2). Internal to scene_import/.
#pragma once

#include <assimp/scene.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mocapdb::scene_internal {

struct SceneNode {
  const aiNode* node = nullptr;
  int32_t parent = -1;  // index in SceneNodes::nodes, -1 for the scene root
};

// Every node of the scene, depth first in the file's child order: a parent precedes its
// children. Walked without recursion, so a deep crafted tree cannot exhaust the stack.
struct SceneNodes {
  std::vector<SceneNode> nodes;
  // The first node of that name, depth first, or -1.
  int32_t Find(const aiString& name) const;
};
SceneNodes FlattenNodes(const aiNode& root);

// Node indices of the bones of every mesh (the skin's joints), in node order, without
// repeats; a bone naming no node is reported in *missing. The placeholder mesh Assimp makes
// for a file with motion but no geometry (SkeletonMeshBuilder, material "SkeletonMaterial",
// a bone per node) is not a skin.
std::vector<int32_t> SkinNodes(const aiScene& scene, const SceneNodes& nodes,
                               std::vector<std::string>* missing);

// The joints of a skin: the `marked` nodes and every node on a path between two of them, in
// node order.
std::vector<int32_t> JointsBetween(const SceneNodes& nodes, const std::vector<bool>& marked);

// The joints without a skin: the `marked` (animated) nodes and every node below one of them,
// except a node that carries a mesh and is not marked itself (with what hangs below it), in
// node order.
std::vector<int32_t> JointsBelow(const SceneNodes& nodes, const std::vector<bool>& marked);

}  // namespace mocapdb::scene_internal
