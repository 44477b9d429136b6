// One reader for every motion file format: the scene reader's (Assimp) and
// interchange/'s (BVH), so that the command and Python choose by extension alike.
#include "mocapdb/scene_reader.h"

namespace mocapdb {

Result<std::vector<LoadedMotion>> ReadAnyMotionFile(const std::string& path) {
  if (!IsSceneFile(path)) return ReadMotionFile(path);
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<SceneMotion> scene, ReadSceneFile(path));
  std::vector<LoadedMotion> motions;
  for (SceneMotion& read : scene) {
    const std::string name = read.key_suffix.empty() ? "" : read.key_suffix.substr(1);
    motions.push_back({name, std::move(read.motion), std::move(read.warnings)});
  }
  return motions;
}

std::vector<std::string_view> ReadableMotionExtensions() {
  std::vector<std::string_view> extensions(InputExtensions().begin(), InputExtensions().end());
  extensions.insert(extensions.end(), kSceneExtensions.begin(), kSceneExtensions.end());
  return extensions;
}

}  // namespace mocapdb
