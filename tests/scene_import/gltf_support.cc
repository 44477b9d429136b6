#include "tests/scene_import/gltf_support.h"

#include <cmath>
#include <cstring>
#include <sstream>

namespace mocapdb::testing {
namespace {

struct Accessor {
  size_t offset = 0;  // in the buffer
  size_t count = 0;
  int components = 1;
  float min = 0, max = 0;  // of a SCALAR accessor (glTF requires them on animation inputs)
};

// Every channel's times then values, float32 little-endian, one accessor each.
struct Layout {
  std::string bytes;
  std::vector<std::pair<Accessor, Accessor>> channels;
  Accessor inverse_binds;
  Accessor mesh_positions, mesh_joints, mesh_weights;
};

Accessor Append(std::string* bytes, const std::vector<float>& values, int components) {
  Accessor accessor;
  accessor.offset = bytes->size();
  accessor.count = values.size() / static_cast<size_t>(components);
  accessor.components = components;
  if (!values.empty()) accessor.min = accessor.max = values[0];
  for (float value : values) {
    accessor.min = std::min(accessor.min, value);
    accessor.max = std::max(accessor.max, value);
    char raw[4];
    std::memcpy(raw, &value, 4);
    bytes->append(raw, 4);
  }
  return accessor;
}

Layout LayOut(const GltfScene& scene) {
  Layout layout;
  for (const GltfAnimation& animation : scene.animations) {
    for (const GltfChannel& channel : animation.channels) {
      const int components = channel.path == "rotation" ? 4 : 3;
      Accessor times = Append(&layout.bytes, channel.times, 1);
      Accessor values = Append(&layout.bytes, channel.values, components);
      layout.channels.push_back({times, values});
    }
  }
  if (!scene.skin_joints.empty()) {
    std::vector<float> identities;
    for (size_t j = 0; j < scene.skin_joints.size(); ++j) {
      for (int i = 0; i < 16; ++i) identities.push_back(i % 5 == 0 ? 1.0f : 0.0f);
    }
    layout.inverse_binds = Append(&layout.bytes, identities, 16);
    layout.mesh_positions = Append(&layout.bytes, {0, 0, 0, 1, 0, 0, 0, 1, 0}, 3);
    // JOINTS_0 is unsigned bytes, four per vertex (components -4 marks that accessor).
    layout.mesh_joints.offset = layout.bytes.size();
    layout.mesh_joints.count = 3;
    layout.mesh_joints.components = -4;
    for (int v = 0; v < 3; ++v) {
      for (int c = 0; c < 4; ++c)
        layout.bytes +=
            static_cast<char>(c == 0 ? static_cast<size_t>(v) % scene.skin_joints.size() : 0);
    }
    layout.mesh_weights = Append(&layout.bytes, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 4);
  }
  return layout;
}

std::string Base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 2]);
    out += kDigits[(chunk >> 18) & 63];
    out += kDigits[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[chunk & 63] : '=';
  }
  return out;
}

template <typename Values>
void List(std::ostringstream& json, const Values& values) {
  json << "[";
  for (size_t i = 0; i < values.size(); ++i) json << (i ? "," : "") << values[i];
  json << "]";
}

std::string Json(const GltfScene& scene, const Layout& layout, const std::string* uri) {
  std::ostringstream json;
  json.precision(17);
  json << R"({"asset":{"version":"2.0","generator":"mocapdb tests"},"scene":0,)";
  std::vector<int> roots = scene.roots;
  const bool skinned = !scene.skin_joints.empty();
  if (skinned) roots.push_back(static_cast<int>(scene.nodes.size()));
  json << R"("scenes":[{"nodes":)";
  List(json, roots);
  json << "}],\"nodes\":[";
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const GltfNode& node = scene.nodes[n];
    json << (n ? "," : "") << "{\"name\":\"" << node.name << "\",\"translation\":";
    List(json, node.translation);
    json << ",\"rotation\":";
    List(json, node.rotation);
    json << ",\"scale\":";
    List(json, node.scale);
    if (!node.children.empty()) {
      json << ",\"children\":";
      List(json, node.children);
    }
    json << "}";
  }
  if (skinned) json << R"(,{"name":"Body","mesh":0,"skin":0})";
  json << "],\"buffers\":[{\"byteLength\":" << layout.bytes.size();
  if (uri != nullptr) json << ",\"uri\":\"" << *uri << "\"";
  json << "}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":" << layout.bytes.size()
       << "}],\"accessors\":[";
  int accessor_count = 0;
  auto accessor = [&](const Accessor& a) {
    const char* type = a.components == 1    ? "SCALAR"
                       : a.components == 3  ? "VEC3"
                       : a.components == 16 ? "MAT4"
                                            : "VEC4";
    // components -4: unsigned bytes (5121), else float32 (5126).
    json << (accessor_count++ ? "," : "") << "{\"bufferView\":0,\"byteOffset\":" << a.offset
         << ",\"componentType\":" << (a.components < 0 ? 5121 : 5126) << ",\"count\":" << a.count
         << ",\"type\":\"" << type << "\"";
    if (a.components == 1) json << ",\"min\":[" << a.min << "],\"max\":[" << a.max << "]";
    json << "}";
  };
  for (const auto& [times, values] : layout.channels) {
    accessor(times);
    accessor(values);
  }
  if (!scene.skin_joints.empty()) {
    accessor(layout.inverse_binds);
    accessor(layout.mesh_positions);
    accessor(layout.mesh_joints);
    accessor(layout.mesh_weights);
  }
  json << "]";
  if (!scene.skin_joints.empty()) {
    json << ",\"skins\":[{\"inverseBindMatrices\":" << accessor_count - 4 << ",\"joints\":";
    List(json, scene.skin_joints);
    json << "}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" << accessor_count - 3
         << ",\"JOINTS_0\":" << accessor_count - 2 << ",\"WEIGHTS_0\":" << accessor_count - 1
         << "}}]}]";
  }
  json << ",\"animations\":[";
  int channel_index = 0;
  for (size_t a = 0; a < scene.animations.size(); ++a) {
    const GltfAnimation& animation = scene.animations[a];
    json << (a ? "," : "") << "{\"name\":\"" << animation.name << "\",\"channels\":[";
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      json << (c ? "," : "") << "{\"sampler\":" << c
           << ",\"target\":{\"node\":" << animation.channels[c].node << ",\"path\":\""
           << animation.channels[c].path << "\"}}";
    }
    json << "],\"samplers\":[";
    for (size_t c = 0; c < animation.channels.size(); ++c, ++channel_index) {
      json << (c ? "," : "") << "{\"input\":" << 2 * channel_index
           << ",\"output\":" << 2 * channel_index + 1 << ",\"interpolation\":\"LINEAR\"}";
    }
    json << "]}";
  }
  json << "]}";
  return json.str();
}

void AppendU32(std::string* out, uint32_t value) {
  char raw[4];
  std::memcpy(raw, &value, 4);
  out->append(raw, 4);
}

}  // namespace

std::string GltfText(const GltfScene& scene, const std::string& external_bin) {
  const Layout layout = LayOut(scene);
  const std::string uri = external_bin.empty()
                              ? "data:application/octet-stream;base64," + Base64(layout.bytes)
                              : external_bin;
  return Json(scene, layout, &uri);
}

std::string BinOf(const GltfScene& scene) { return LayOut(scene).bytes; }

std::string GlbBytes(const GltfScene& scene) {
  const Layout layout = LayOut(scene);
  std::string json = Json(scene, layout, nullptr);
  while (json.size() % 4 != 0) json += ' ';
  std::string bin = layout.bytes;
  while (bin.size() % 4 != 0) bin += '\0';
  std::string glb;
  AppendU32(&glb, 0x46546C67);  // "glTF"
  AppendU32(&glb, 2);
  AppendU32(&glb, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  AppendU32(&glb, static_cast<uint32_t>(json.size()));
  AppendU32(&glb, 0x4E4F534A);  // "JSON"
  glb += json;
  AppendU32(&glb, static_cast<uint32_t>(bin.size()));
  AppendU32(&glb, 0x004E4942);  // "BIN"
  glb += bin;
  return glb;
}

std::array<double, 4> AxisAngle(double x, double y, double z, double degrees) {
  const double norm = std::sqrt(x * x + y * y + z * z);
  const double half = degrees * M_PI / 360.0;
  const double s = std::sin(half) / norm;
  return {x * s, y * s, z * s, std::cos(half)};
}

}  // namespace mocapdb::testing
