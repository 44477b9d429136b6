#include "mocapdb/scene_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "base/file_kind.h"
#include "scene_import/assimp_import.h"
#include "scene_import/isolated_read.h"
#include "scene_import/scene_motion.h"
#include "scene_import/scene_space.h"

namespace mocapdb {
namespace {

std::string LowerExtension(std::string_view path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// "#NAME" per animation (spec/keys.md): the name, or the index when it is empty or shared.
std::vector<std::string> KeySuffixes(const aiScene& scene, const std::vector<unsigned>& kept) {
  std::map<std::string, int> uses;
  for (unsigned a : kept) ++uses[scene.mAnimations[a]->mName.C_Str()];
  std::vector<std::string> suffixes;
  for (unsigned a : kept) {
    const std::string name = scene.mAnimations[a]->mName.C_Str();
    std::string suffix;
    if (kept.size() > 1)
      suffix.append("#").append(name.empty() || uses[name] > 1 ? std::to_string(a) : name);
    suffixes.push_back(std::move(suffix));
  }
  return suffixes;
}

// Whether the animation keys a node of the scene (mesh and morph channels alone do not).
bool MovesANode(const aiAnimation& animation, const scene_internal::SceneNodes& nodes) {
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim* channel = animation.mChannels[c];
    if (channel != nullptr &&
        channel->mNumPositionKeys + channel->mNumRotationKeys + channel->mNumScalingKeys > 0 &&
        nodes.Find(channel->mNodeName) >= 0) {
      return true;
    }
  }
  return false;
}

Result<std::vector<SceneMotion>> MotionsOf(const aiScene& scene, std::string_view extension,
                                           const SceneReadOptions& options,
                                           const std::string& source_name) {
  using namespace scene_internal;
  MOCAPDB_ASSIGN_OR_RETURN(SceneFormat format, SceneFormatOf(extension, source_name));
  SceneContext context;
  context.scene = &scene;
  context.options = &options;
  context.nodes = FlattenNodes(*scene.mRootNode);
  MOCAPDB_ASSIGN_OR_RETURN(context.to_mocapdb,
                           SceneToMocapdb(scene, format, options.metres_per_unit, source_name));
  std::vector<std::string> missing_bones;
  context.skin = SkinNodes(scene, context.nodes, &missing_bones);

  std::vector<unsigned> kept;
  std::vector<std::string> skipped;
  for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
    if (scene.mAnimations[a] != nullptr && MovesANode(*scene.mAnimations[a], context.nodes)) {
      kept.push_back(a);
    } else {
      skipped.push_back(source_name + ": animation " + std::to_string(a) + " ('" +
                        (scene.mAnimations[a] ? scene.mAnimations[a]->mName.C_Str() : "") +
                        "') has no channel of a node; left out");
    }
  }
  if (kept.empty()) {
    return Status::InvalidArgument(
        source_name + ": no animation (a skeleton or a mesh without motion is not a motion)");
  }
  const std::vector<std::string> suffixes = KeySuffixes(scene, kept);
  std::vector<SceneMotion> motions;
  for (size_t i = 0; i < kept.size(); ++i) {
    MOCAPDB_ASSIGN_OR_RETURN(SceneMotion motion, BuildMotion(context, *scene.mAnimations[kept[i]],
                                                             source_name + suffixes[i]));
    motion.key_suffix = suffixes[i];
    for (const std::string& bone : missing_bones) {
      motion.warnings.push_back(source_name + ": a skin bone names node '" + bone +
                                "', which the scene does not have; ignored");
    }
    motion.warnings.insert(motion.warnings.end(), skipped.begin(), skipped.end());
    motions.push_back(std::move(motion));
  }
  return motions;
}

// The checks every input gets (spec/limits.md section 7) before Assimp opens the path: a
// regular file (a FIFO is opened without blocking and refused) within the size limit.
Status CheckInputFile(const std::string& path, uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    const std::string message = path + ": cannot open: " + std::strerror(error);
    return error == ENOENT ? Status::NotFound(message) : Status::IOError(message);
  }
  struct stat st;
  const int stat_result = ::fstat(fd, &st);
  ::close(fd);
  if (stat_result != 0) return Status::IOError(path + ": fstat: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    return Status::InvalidArgument(path + ": is " + std::string(internal::FileKind(st.st_mode)) +
                                   ", not a regular file; not read");
  }
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    return Status::InvalidArgument(path + ": " + std::to_string(st.st_size) +
                                   " bytes, more than the limit of " + std::to_string(max_bytes) +
                                   " bytes for one input file");
  }
  return Status::Ok();
}

Status CheckOptions(const SceneReadOptions& options, const std::string& source_name) {
  if (!std::isfinite(options.metres_per_unit) || !(options.metres_per_unit > 0)) {
    return Status::InvalidArgument(source_name + ": the unit must be a positive length (" +
                                   std::to_string(options.metres_per_unit) + " m)");
  }
  if (!(options.timeout_seconds > 0)) {
    return Status::InvalidArgument(source_name + ": the timeout must be positive");
  }
  return Status::Ok();
}

}  // namespace

bool IsSceneFile(std::string_view path) {
  const std::string extension = LowerExtension(path);
  return std::find(kSceneExtensions.begin(), kSceneExtensions.end(), extension) !=
         kSceneExtensions.end();
}

Result<std::vector<SceneMotion>> ReadSceneFile(const std::string& path, SceneReadOptions options) {
  if (options.source_name.empty()) options.source_name = path;
  MOCAPDB_RETURN_IF_ERROR(CheckOptions(options, options.source_name));
  MOCAPDB_RETURN_IF_ERROR(CheckInputFile(path, options.max_file_bytes));
  const std::string extension = LowerExtension(path);
  auto read = [&]() -> Result<std::vector<SceneMotion>> {
    Assimp::Importer importer;
    MOCAPDB_ASSIGN_OR_RETURN(
        const aiScene* scene,
        scene_internal::ImportFile(importer, path, options.source_name, options.max_file_bytes));
    return MotionsOf(*scene, extension, options, options.source_name);
  };
  if (!options.isolate) return read();
  return scene_internal::ReadInChild(read, options.source_name, options.timeout_seconds);
}

Result<std::vector<SceneMotion>> ReadScene(std::span<const uint8_t> bytes,
                                           std::string_view extension,
                                           const SceneReadOptions& options) {
  std::string source_name = options.source_name;
  if (source_name.empty()) source_name.append("<scene").append(extension).append(">");
  MOCAPDB_RETURN_IF_ERROR(CheckOptions(options, source_name));
  const std::string lower = LowerExtension(std::string("x").append(extension));
  auto read = [&]() -> Result<std::vector<SceneMotion>> {
    Assimp::Importer importer;
    MOCAPDB_ASSIGN_OR_RETURN(const aiScene* scene,
                             scene_internal::ImportMemory(importer, bytes, extension, source_name));
    return MotionsOf(*scene, lower, options, source_name);
  };
  if (!options.isolate) return read();
  return scene_internal::ReadInChild(read, source_name, options.timeout_seconds);
}

}  // namespace mocapdb
