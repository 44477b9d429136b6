// glTF 2.0 of a motion (spec/interchange.md section 3): the JSON document and
// its binary buffer, and the two packed into one .glb.
#pragma once

#include <string>
#include <string_view>

#include "interchange/units.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"

namespace mocapdb::interchange {

struct GltfDocument {
  std::string json;  // the glTF JSON
  std::string bin;   // the one buffer's bytes
};

// The document of `motion` in `unit`. `bin_uri` is the buffer's URI for a .gltf
// (the .bin's file name, percent-encoded here); empty for a .glb.
// InvalidArgument when the motion cannot be written (more than 65,535 joints
// with a mesh; a buffer past 4 GiB for a .glb).
Result<GltfDocument> EncodeGltf(const Motion& motion, const MotionFileOptions& options,
                                const AppliedUnit& unit, std::string_view bin_uri);

// The .glb container of a document made with an empty bin_uri.
Result<std::string> PackGlb(const GltfDocument& document);

}  // namespace mocapdb::interchange
