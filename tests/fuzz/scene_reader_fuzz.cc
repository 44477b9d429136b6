// Fuzzes the glTF path of the scene reader (Assimp's glTF 2 importer and mocapdb's
// skeleton, sampling and world-space resolve): any bytes, read as a .glb, or as a .gltf when
// they start with '{', must give motions or a clean Status, never a crash, a hang or
// unbounded memory. Nothing but the bytes is read (ReadScene opens no other file).
// Assimp is Debian's library, not built with the fuzzer's instrumentation: coverage guides
// the search only through mocapdb's code, and a memory error inside Assimp shows only when
// it crashes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "mocapdb/scene_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mocapdb::SceneReadOptions options;
  options.source_name = "fuzz.glb";
  // Keep each input's work small: the limits are what the fuzzer should run into.
  options.max_frames = 100000;
  options.max_rotations = uint64_t{1} << 22;
  const bool text = size > 0 && data[0] == '{';
  auto result = mocapdb::ReadScene(std::span<const uint8_t>(data, size), text ? ".gltf" : ".glb",
                                   options);
  if (result.ok()) {
    for (const mocapdb::SceneMotion& motion : *result) {
      const mocapdb::Motion& m = motion.motion;
      if (m.rotations.size() != size_t{m.frame_count} * m.joint_count() ||
          m.translations.size() != size_t{m.frame_count} * m.translated_count()) {
        __builtin_trap();
      }
    }
  }
  return 0;
}
