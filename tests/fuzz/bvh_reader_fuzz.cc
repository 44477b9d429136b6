// Fuzzes the BVH reader: any bytes must give a Motion or a clean Status, never
// a crash, a sanitizer report, a hang or unbounded memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mocapdb/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mocapdb::BvhReadOptions options;
  options.source_name = "fuzz.bvh";
  auto result =
      mocapdb::ReadBvh(std::string_view(reinterpret_cast<const char*>(data), size), options);
  if (result.ok()) {
    const mocapdb::Motion& motion = result->motion;
    if (motion.rotations.size() != size_t{motion.frame_count} * motion.joint_count()) {
      __builtin_trap();
    }
  }
  return 0;
}
