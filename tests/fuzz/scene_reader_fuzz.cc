// Fuzzes the glTF path of the scene reader: any bytes, read as a .glb, or as a .gltf when they
// start with '{', must give motions or a clean Status, never a crash, a hang or unbounded
// memory. Nothing but the bytes is read (ReadScene opens no other file).
// By default the read runs as mocapdb runs it, in a child process (SceneReadOptions::isolate):
// what is fuzzed is that every crash of Assimp becomes an error, and the parent's checks of
// the child's result. MOCAPDB_FUZZ_IN_PROCESS=1 fuzzes Assimp's glTF 2 importer and mocapdb's
// skeleton, sampling and world-space resolve in process, with coverage: it finds Assimp's own
// crashes within a minute (tests/data/regressions/scene_reader_fuzz-null-read.glb is one).
// Assimp is Debian's library, not built with the fuzzer's instrumentation: a memory error
// inside it shows only when it crashes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "mocapdb/scene_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mocapdb::SceneReadOptions options;
  options.source_name = "fuzz.glb";
  // Keep each input's work small: the limits are what the fuzzer should run into.
  options.max_frames = 100000;
  options.max_rotations = uint64_t{1} << 22;
  static const bool in_process = std::getenv("MOCAPDB_FUZZ_IN_PROCESS") != nullptr;
  options.isolate = !in_process;
  const bool text = size > 0 && data[0] == '{';
  auto result =
      mocapdb::ReadScene(std::span<const uint8_t>(data, size), text ? ".gltf" : ".glb", options);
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
