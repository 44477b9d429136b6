// Reads the animations of an FBX, glTF (.gltf with its buffers, .glb) or Collada (.dae) file
// into Motions, through Assimp (spec/scene-import.md is the contract).
//
//   auto motions = mocapdb::ReadSceneFile("walk.fbx");
//   for (const mocapdb::SceneMotion& m : *motions) db->Put(key + m.key_suffix, m.motion, ...);
//
// One SceneMotion per animation of the file. The skeleton is the skin's joints, or the animated
// node hierarchy when the file has no skin; positions are in mocapdb's space (right-handed, +Y
// up) in the unit asked (metres by default), converted from the file's own unit and axes; the
// world joint positions of the file are what forward kinematics of the Motion gives back.
//
// Errors are InvalidArgument (or NotFound / IOError for the path) whose message starts with the
// source name; Assimp's own message is part of it ("walk.fbx: Assimp: ..."). A file without an
// animation is an error, never an empty result. Nothing here throws, whatever the bytes, and by
// default (SceneReadOptions::isolate) Assimp runs in a child process, so that its crashes on
// crafted files are errors too. Thread-safe: each call uses its own Assimp importer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"

namespace mocapdb {

// The extensions this reader takes, lower case with the dot.
inline constexpr std::string_view kSceneExtensionList[] = {".fbx", ".gltf", ".glb", ".dae"};
inline constexpr std::span<const std::string_view> kSceneExtensions = kSceneExtensionList;

struct SceneReadOptions {
  // Names the input in messages; ReadSceneFile: the path when empty.
  std::string source_name;
  // The unit of the Motion's offsets and translations, in metres (0.01: centimetres).
  // REQUIRES: finite and > 0.
  double metres_per_unit = 1.0;
  // Limits (spec/scene-import.md section 6); passing one is a clean error.
  size_t max_joints = 100000;
  uint32_t max_frames = 10'000'000;
  uint64_t max_rotations = uint64_t{1} << 28;  // frames times joints, per motion
  uint64_t max_file_bytes = uint64_t{4} << 30;
  // Read in a forked child process: a crash or abort inside Assimp (Debian's 5.2.5 has such
  // bugs on crafted files) is an error, and a read past timeout_seconds is killed. Off only to
  // fuzz Assimp in process.
  bool isolate = true;
  double timeout_seconds = 600;
};

struct SceneMotion {
  std::string name;        // the animation's name in the file (may be empty)
  std::string key_suffix;  // "" when the file holds one motion, else "#NAME" (spec/keys.md)
  Motion motion;
  // Non-fatal findings, each starting with the source name (and the #NAME if several).
  std::vector<std::string> warnings;
};

// Reads a scene file; a .gltf's buffers are read beside it (never outside its directory).
Result<std::vector<SceneMotion>> ReadSceneFile(const std::string& path,
                                               SceneReadOptions options = {});

// Reads a scene from memory, the format told by `extension` (".glb", ...). Files the scene
// names (a .gltf's external buffers) are not read: such a scene is an error.
Result<std::vector<SceneMotion>> ReadScene(std::span<const uint8_t> bytes,
                                           std::string_view extension,
                                           const SceneReadOptions& options = {});

// True if `path` ends in one of kSceneExtensions (case-insensitive).
bool IsSceneFile(std::string_view path);

// Every motion of a motion file of any readable format: FBX, glTF and Collada through
// ReadSceneFile (in metres), every other extension through ReadMotionFile
// (mocapdb/motion_files.h). What `mocapdb convert` and Python's mocapdb.read use.
Result<std::vector<LoadedMotion>> ReadAnyMotionFile(const std::string& path);
// The extensions ReadAnyMotionFile reads, lower case with the dot.
std::vector<std::string_view> ReadableMotionExtensions();

}  // namespace mocapdb
