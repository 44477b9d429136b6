// Calls Assimp the one way spec/scene-import.md section 1 states, and turns every failure
// (a null scene, an exception Assimp lets out) into a Status naming the source. Internal to
// scene_import/.
#pragma once

#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb::scene_internal {

// Parses the file at `path`. Files it names (a .gltf's buffers) are opened only inside the
// file's own directory, only if regular and at most `max_file_bytes`. The scene is owned by
// `importer`. REQUIRES: `path` was checked to be a regular file.
Result<const aiScene*> ImportFile(Assimp::Importer& importer, const std::string& path,
                                  const std::string& source_name, uint64_t max_file_bytes);

// Parses `bytes` as a file of `extension` (".glb"); nothing else is opened.
Result<const aiScene*> ImportMemory(Assimp::Importer& importer, std::span<const uint8_t> bytes,
                                    std::string_view extension, const std::string& source_name);

}  // namespace mocapdb::scene_internal
