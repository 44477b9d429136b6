// A small glTF 2.0 writer for the tests: a node tree, animations and an optional skin, as
// .gltf text (buffer embedded as a data URI, or in a .bin beside it) or as .glb bytes. The
// tests state the scene they mean in a few lines and know its joint positions by hand.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mocapdb::testing {

struct GltfNode {
  std::string name;
  std::vector<int> children;
  std::array<double, 3> translation{0, 0, 0};
  std::array<double, 4> rotation{0, 0, 0, 1};  // x y z w, as glTF stores it
  std::array<double, 3> scale{1, 1, 1};
};

struct GltfChannel {
  int node = 0;
  std::string path;  // "translation", "rotation" or "scale"
  std::vector<float> times;
  std::vector<float> values;  // 3 or 4 per time
};

struct GltfAnimation {
  std::string name;
  std::vector<GltfChannel> channels;
};

struct GltfScene {
  std::vector<GltfNode> nodes;
  std::vector<int> roots;  // the scene's root nodes
  std::vector<GltfAnimation> animations;
  std::vector<int> skin_joints;  // empty: no skin
};

// The .gltf JSON; with `external_bin` the buffer's URI is that name (write BinOf beside it),
// otherwise the bytes are a base64 data URI.
std::string GltfText(const GltfScene& scene, const std::string& external_bin = "");
// The buffer bytes the text refers to.
std::string BinOf(const GltfScene& scene);
// The same scene as one .glb file.
std::string GlbBytes(const GltfScene& scene);

// A unit quaternion x y z w of `degrees` about the axis (x, y, z) (normalised here).
std::array<double, 4> AxisAngle(double x, double y, double z, double degrees);

}  // namespace mocapdb::testing
