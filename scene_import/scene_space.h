// The conversion C from a file's space to mocapdb's (right-handed, +Y up, in the unit asked):
// the unit and axis rule of spec/scene-import.md section 4. Internal to scene_import/.
#pragma once

#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <string>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb::scene_internal {

enum class SceneFormat { kFbx, kGltf, kCollada };

// The format of a lower-case extension with its dot, as kSceneExtensions lists them.
Result<SceneFormat> SceneFormatOf(std::string_view extension, const std::string& source_name);

// C for `scene` read as `format`, giving positions in units of `metres_per_unit`.
Result<Eigen::Affine3d> SceneToMocapdb(const aiScene& scene, SceneFormat format,
                                       double metres_per_unit, const std::string& source_name);

}  // namespace mocapdb::scene_internal
