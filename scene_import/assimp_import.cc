#include "scene_import/assimp_import.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <sys/stat.h>

#include <filesystem>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

namespace mocapdb::scene_internal {
namespace {
// The last internal check of Assimp that failed on this thread (see below).
thread_local std::string failed_check;
}  // namespace
}  // namespace mocapdb::scene_internal

// Debian's Assimp 5.2.5 is built with ASSIMP_BUILD_DEBUG: its internal checks (ai_assert)
// call this function, whose own definition prints and aborts the process, and a crafted file
// reaches them (a truncated .dae: "ai_assert failure in ColladaLoader.cpp(1743): pos <
// pData.mValues.size()"). Assimp calls it through the dynamic linker, so this definition in
// the program replaces it: the check throws, and Assimp's own exception region around
// ReadFile turns that into a failed import ("Unknown exception"; the message is kept here).
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
  mocapdb::scene_internal::failed_check = std::string("an internal check failed: ") + expression +
                                          " (" + file + ":" + std::to_string(line) + ")";
  throw std::runtime_error(mocapdb::scene_internal::failed_check);
}
}  // namespace Assimp

namespace mocapdb::scene_internal {
namespace {

// Assimp opens the files a scene names by joining the scene's directory and the name, so a
// crafted .gltf could otherwise read any file ("../../etc/passwd", "/proc/...") or block on a
// FIFO. This one opens regular files below one directory, and nothing else.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  ConfinedIOSystem(std::filesystem::path directory, uint64_t max_file_bytes)
      : directory_(std::move(directory)), max_file_bytes_(max_file_bytes) {}

  bool Exists(const char* file) const override { return Allowed(file); }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    if (mode == nullptr || mode[0] != 'r' || !Allowed(file)) return nullptr;
    return Assimp::DefaultIOSystem::Open(file, mode);
  }

 private:
  bool Allowed(const char* file) const {
    if (file == nullptr) return false;
    std::error_code error;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(file, error);
    if (error) return false;
    auto [inside, rest] =
        std::mismatch(directory_.begin(), directory_.end(), resolved.begin(), resolved.end());
    if (inside != directory_.end() || rest == resolved.end()) return false;
    struct stat info;
    return ::stat(resolved.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
           static_cast<uint64_t>(info.st_size) <= max_file_bytes_;
  }

  std::filesystem::path directory_;
  uint64_t max_file_bytes_;
};

// Nothing but the memory buffer Assimp wraps around it.
class NoFilesIOSystem : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char*) const override { return false; }
  Assimp::IOStream* Open(const char*, const char*) override { return nullptr; }
};

void Configure(Assimp::Importer& importer) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  importer.SetPropertyBool(AI_CONFIG_FBX_CONVERT_TO_M, false);
  // Collada nodes by their name (Blender: name="Hips"), not their id ("_2_01_Hips").
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
  // Only the hierarchy, the skins and the animations are used.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
}

constexpr unsigned kPostProcessing = aiProcess_ValidateDataStructure;

template <typename Read>
Result<const aiScene*> Guarded(Assimp::Importer& importer, const std::string& source_name,
                               Read read) {
  failed_check.clear();
  try {
    const aiScene* scene = read();
    if (scene == nullptr) {
      return Status::InvalidArgument(
          source_name + ": Assimp: " +
          (failed_check.empty() ? std::string(importer.GetErrorString()) : failed_check));
    }
    if (scene->mRootNode == nullptr) {
      return Status::InvalidArgument(source_name + ": Assimp: the scene has no root node");
    }
    return scene;
  } catch (const std::bad_alloc&) {
    return Status::ResourceExhausted(source_name + ": Assimp: out of memory");
  } catch (const std::exception& error) {
    return Status::InvalidArgument(source_name + ": Assimp: " + error.what());
  } catch (...) {
    return Status::InvalidArgument(source_name + ": Assimp: an unknown exception");
  }
}

}  // namespace

Result<const aiScene*> ImportFile(Assimp::Importer& importer, const std::string& path,
                                  const std::string& source_name, uint64_t max_file_bytes) {
  std::error_code error;
  const std::filesystem::path file = std::filesystem::weakly_canonical(path, error);
  if (error) return Status::IOError(source_name + ": " + error.message());
  Configure(importer);
  importer.SetIOHandler(new ConfinedIOSystem(file.parent_path(), max_file_bytes));
  return Guarded(importer, source_name,
                 [&] { return importer.ReadFile(file.string(), kPostProcessing); });
}

Result<const aiScene*> ImportMemory(Assimp::Importer& importer, std::span<const uint8_t> bytes,
                                    std::string_view extension, const std::string& source_name) {
  Configure(importer);
  importer.SetIOHandler(new NoFilesIOSystem);
  const std::string hint(extension.starts_with('.') ? extension.substr(1) : extension);
  return Guarded(importer, source_name, [&] {
    return importer.ReadFileFromMemory(bytes.data(), bytes.size(), kPostProcessing, hint.c_str());
  });
}

}  // namespace mocapdb::scene_internal
