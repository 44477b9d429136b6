// Runs a scene read in a child process, so that a crash or an abort inside Assimp (Debian's
// 5.2.5 dereferences null on some crafted glb files: found by tests/fuzz/scene_reader_fuzz.cc)
// is an error naming the file, not the end of the program. The child forks from the caller,
// reads, writes its result to a pipe and exits; the parent rebuilds the motions and checks
// them (spec/scene-import.md section 6). Internal to scene_import/.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mocapdb/scene_reader.h"

namespace mocapdb::scene_internal {

using SceneRead = std::function<Result<std::vector<SceneMotion>>()>;

// `read`'s result as the child returned it; a child that dies by a signal, exits without a
// whole result, or runs past `timeout_seconds` (then killed) is InvalidArgument naming
// `source_name`.
Result<std::vector<SceneMotion>> ReadInChild(const SceneRead& read, const std::string& source_name,
                                             double timeout_seconds);

}  // namespace mocapdb::scene_internal
