// One animation of a scene into a Motion: the joints chosen, the frames sampled, the world
// transforms resolved into local rotations and translations (spec/scene-import.md sections
// 2, 3 and 5). Internal to scene_import/.
#pragma once

#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mocapdb/scene_reader.h"
#include "scene_import/scene_nodes.h"

namespace mocapdb::scene_internal {

struct SceneContext {
  const aiScene* scene = nullptr;
  SceneNodes nodes;
  std::vector<int32_t> skin;   // the skin's joint nodes; empty without a skin
  Eigen::Affine3d to_mocapdb;  // the conversion C of section 4
  const SceneReadOptions* options = nullptr;
};

// The motion of `animation`, its messages labelled `label` ("walk.fbx#Take 001").
Result<SceneMotion> BuildMotion(const SceneContext& context, const aiAnimation& animation,
                                const std::string& label);

}  // namespace mocapdb::scene_internal
