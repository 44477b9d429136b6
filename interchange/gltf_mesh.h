// The optional mesh of a glTF export: a box around each bone, skinned rigidly
// to the bone's parent joint, in the bind pose (spec/interchange.md section 3).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace mocapdb::interchange {

struct Bone {
  std::array<float, 3> from;  // bind-pose world position of the joint it hangs from
  std::array<float, 3> to;    // of its child joint or End Site
  uint16_t joint;             // the skin joint that moves it
};

struct BoneMesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint16_t> joints;   // 4 per vertex (JOINTS_0)
  std::vector<float> weights;     // 4 per vertex (WEIGHTS_0)
  std::vector<uint32_t> indices;  // 3 per triangle
};

// 8 vertices and 12 triangles per bone; bones shorter than 1e-6 are left out.
BoneMesh BuildBoneMesh(const std::vector<Bone>& bones);

}  // namespace mocapdb::interchange
