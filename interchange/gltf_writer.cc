#include "interchange/gltf_writer.h"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "interchange/gltf_mesh.h"
#include "mocapdb/sample.h"
#include "motion/kinematics.h"

namespace mocapdb::interchange {
namespace {

using Json = nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
// Frame time written for a motion whose own is not positive: glTF times must increase.
constexpr double kFallbackFrameTime = 1.0 / 30.0;

// The one buffer and its views and accessors, appended in order; every view
// starts 4-byte aligned (glTF 2.0 3.6.2.4: the largest component is 4 bytes).
class BufferBuilder {
 public:
  explicit BufferBuilder(Json* document) : document_(*document) {
    document_["bufferViews"] = Json::array();
    document_["accessors"] = Json::array();
  }

  // A new accessor over `count` elements of `type` read from `values`.
  template <typename T>
  int Add(const std::vector<T>& values, int component, size_t count, const char* type,
          int target = 0, Json min = nullptr, Json max = nullptr) {
    const size_t bytes = values.size() * sizeof(T);
    Json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    bin_.append(reinterpret_cast<const char*>(values.data()), bytes);
    bin_.resize((bin_.size() + 3) / 4 * 4, '\0');
    document_["bufferViews"].push_back(std::move(view));
    Json accessor = {{"bufferView", document_["bufferViews"].size() - 1},
                     {"componentType", component},
                     {"count", count},
                     {"type", type}};
    if (!min.is_null()) accessor["min"] = std::move(min);
    if (!max.is_null()) accessor["max"] = std::move(max);
    document_["accessors"].push_back(std::move(accessor));
    return static_cast<int>(document_["accessors"].size() - 1);
  }

  std::string Take() { return std::move(bin_); }

 private:
  Json& document_;
  std::string bin_;
};

// RFC 3986: a relative reference naming the .bin beside the .gltf.
std::string PercentEncoded(std::string_view name) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

bool SameRotation(const Quat& a, const Quat& b) { return Canonical(a) == Canonical(b); }

Vec3 Scaled(const Vec3& v, double scale) {
  return Vec3{static_cast<float>(v.x * scale), static_cast<float>(v.y * scale),
              static_cast<float>(v.z * scale)};
}

Vec3 LocalTranslationAt(const Motion& motion, size_t j, uint32_t frame) {
  const Joint& joint = motion.skeleton->joint(j);
  if (joint.translation_slot < 0 || motion.frame_count == 0) return joint.offset;
  return LocalTranslation(joint,
                          motion.translation(frame, static_cast<uint32_t>(joint.translation_slot)));
}

std::string EndSiteName(const Skeleton& skeleton, const EndSite& site) {
  return site.name.empty() ? skeleton.joint(site.parent).name + "_end" : site.name;
}

// Animation channels of `motion`: a rotation per joint whose rotation changes, a
// translation per translated joint whose local translation changes.
void AddAnimation(const Motion& motion, double scale, BufferBuilder* buffer, Json* document) {
  const size_t joints = motion.joint_count();
  // The nominal frame time (spec/sampling.md 1.1): 0.016667 is 1/60 s, as engines read it.
  const double frame_time =
      motion.frame_time > 0 ? NominalFrameTime(motion.frame_time) : kFallbackFrameTime;
  Json samplers = Json::array(), channels = Json::array();
  int input = -1;
  auto add_channel = [&](int output, size_t node, const char* path) {
    if (input < 0) {
      std::vector<float> times(motion.frame_count);
      for (uint32_t f = 0; f < motion.frame_count; ++f) {
        times[f] = static_cast<float>(f * frame_time);
      }
      input = buffer->Add(times, kFloat, times.size(), "SCALAR", 0, Json::array({times.front()}),
                          Json::array({times.back()}));
    }
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  for (size_t j = 0; j < joints; ++j) {
    bool varies = false;
    for (uint32_t f = 1; f < motion.frame_count && !varies; ++f) {
      varies = !SameRotation(motion.rotation(f, j), motion.rotation(0, j));
    }
    if (!varies) continue;
    std::vector<float> xyzw;
    xyzw.reserve(size_t{motion.frame_count} * 4);
    Quat previous = motion.rotation(0, j);
    for (uint32_t f = 0; f < motion.frame_count; ++f) {
      Quat q = motion.rotation(f, j);
      // glTF's LINEAR slerp takes the shorter arc only if neighbours agree in sign.
      if (q.w * previous.w + q.x * previous.x + q.y * previous.y + q.z * previous.z < 0) {
        q = Quat{-q.w, -q.x, -q.y, -q.z};
      }
      xyzw.insert(xyzw.end(), {q.x, q.y, q.z, q.w});
      previous = q;
    }
    add_channel(buffer->Add(xyzw, kFloat, motion.frame_count, "VEC4"), j, "rotation");
  }
  for (uint32_t j : motion.skeleton->translated_joints()) {
    std::vector<float> xyz;
    xyz.reserve(size_t{motion.frame_count} * 3);
    bool varies = false;
    const Vec3 first = LocalTranslationAt(motion, j, 0);
    for (uint32_t f = 0; f < motion.frame_count; ++f) {
      const Vec3 t = LocalTranslationAt(motion, j, f);
      varies = varies || !(t == first);
      const Vec3 s = Scaled(t, scale);
      xyz.insert(xyz.end(), {s.x, s.y, s.z});
    }
    if (varies) add_channel(buffer->Add(xyz, kFloat, motion.frame_count, "VEC3"), j, "translation");
  }
  if (channels.empty()) return;
  (*document)["animations"] =
      Json::array({{{"samplers", std::move(samplers)}, {"channels", std::move(channels)}}});
}

// The bind pose: identity rotations and frame 0's position channels (the
// OFFSETs alone for joints without them), by the shared forward kinematics, scaled.
std::vector<Vec3> BindWorldPositions(const Motion& motion, double scale) {
  std::vector<Vec3> world(motion.joint_count());
  std::vector<Quat> rotations(motion.joint_count());
  GlobalPose(RestPose(motion, 0), 0, world, rotations);
  for (Vec3& p : world) p = Scaled(p, scale);
  return world;
}

Status AddMesh(const Motion& motion, const std::vector<Vec3>& bind, double scale,
               BufferBuilder* buffer, Json* document) {
  const Skeleton& skeleton = *motion.skeleton;
  if (skeleton.joint_count() > std::numeric_limits<uint16_t>::max()) {
    return Status::InvalidArgument("the mesh of glTF export takes at most 65,535 joints, not " +
                                   std::to_string(skeleton.joint_count()));
  }
  auto array = [](const Vec3& v) { return std::array<float, 3>{v.x, v.y, v.z}; };
  std::vector<Bone> bones;
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const int32_t parent = skeleton.joint(j).parent;
    if (parent >= 0) {
      bones.push_back({array(bind[parent]), array(bind[j]), static_cast<uint16_t>(parent)});
    }
  }
  for (const EndSite& site : skeleton.end_sites()) {
    const Vec3 offset = Scaled(site.offset, scale);
    const Vec3& from = bind[site.parent];
    bones.push_back({array(from),
                     {from.x + offset.x, from.y + offset.y, from.z + offset.z},
                     static_cast<uint16_t>(site.parent)});
  }
  const BoneMesh mesh = BuildBoneMesh(bones);
  if (mesh.indices.empty()) return Status::Ok();
  const size_t vertices = mesh.positions.size() / 3;
  Json min = Json::array(), max = Json::array();
  for (int axis = 0; axis < 3; ++axis) {
    float low = mesh.positions[axis], high = low;
    for (size_t v = 0; v < vertices; ++v) {
      low = std::min(low, mesh.positions[v * 3 + axis]);
      high = std::max(high, mesh.positions[v * 3 + axis]);
    }
    min.push_back(low);
    max.push_back(high);
  }
  Json attributes = {
      {"POSITION", buffer->Add(mesh.positions, kFloat, vertices, "VEC3", kArrayBuffer, min, max)},
      {"JOINTS_0", buffer->Add(mesh.joints, kUnsignedShort, vertices, "VEC4", kArrayBuffer)},
      {"WEIGHTS_0", buffer->Add(mesh.weights, kFloat, vertices, "VEC4", kArrayBuffer)}};
  const int indices =
      buffer->Add(mesh.indices, kUnsignedInt, mesh.indices.size(), "SCALAR", kElementArrayBuffer);
  (*document)["meshes"] = Json::array(
      {{{"name", "bones"},
        {"primitives", Json::array({{{"attributes", attributes}, {"indices", indices}}})}}});
  (*document)["nodes"].push_back({{"name", "mocapdb_mesh"}, {"mesh", 0}, {"skin", 0}});
  (*document)["scenes"][0]["nodes"].push_back((*document)["nodes"].size() - 1);
  return Status::Ok();
}

}  // namespace

Result<GltfDocument> EncodeGltf(const Motion& motion, const MotionFileOptions& options,
                                const AppliedUnit& unit, std::string_view bin_uri) {
  const Skeleton& skeleton = *motion.skeleton;
  const size_t joints = skeleton.joint_count();
  Json document;
  document["asset"] = {{"version", "2.0"},
                       {"generator", "mocapdb"},
                       {"extras",
                        {{"mocapdb",
                          {{"source", options.source},
                           {"frame_time", motion.frame_time},
                           {"frame_count", motion.frame_count},
                           {"unit", unit.name},
                           {"metres_per_unit", unit.scale}}}}}};
  BufferBuilder buffer(&document);

  // Nodes: joint j is node j, End Site s node joints + s (spec/interchange.md 3).
  Json nodes = Json::array();
  Json roots = Json::array();
  for (size_t j = 0; j < joints; ++j) {
    const Joint& joint = skeleton.joint(j);
    Json node = {{"name", joint.name}};
    const Vec3 t = Scaled(LocalTranslationAt(motion, j, 0), unit.scale);
    if (!(t == Vec3{})) node["translation"] = {t.x, t.y, t.z};
    const Quat q = motion.frame_count > 0 ? motion.rotation(0, j) : Quat::Identity();
    if (!(q == Quat::Identity())) node["rotation"] = {q.x, q.y, q.z, q.w};
    nodes.push_back(std::move(node));
    if (joint.parent < 0) {
      roots.push_back(j);
    } else {
      nodes[joint.parent]["children"].push_back(j);
    }
  }
  for (size_t s = 0; s < skeleton.end_sites().size(); ++s) {
    const EndSite& site = skeleton.end_sites()[s];
    const Vec3 t = Scaled(site.offset, unit.scale);
    Json node = {{"name", EndSiteName(skeleton, site)}};
    if (!(t == Vec3{})) node["translation"] = {t.x, t.y, t.z};
    nodes.push_back(std::move(node));
    nodes[site.parent]["children"].push_back(joints + s);
  }
  Json scene_nodes = roots;
  if (roots.size() > 1) {
    // A skin's joints need a common root: a forest's roots get one, with no transform.
    nodes.push_back({{"name", "mocapdb_roots"}, {"children", roots}});
    scene_nodes = Json::array({nodes.size() - 1});
  }
  document["nodes"] = std::move(nodes);
  document["scene"] = 0;
  document["scenes"] = Json::array({{{"name", options.source}, {"nodes", scene_nodes}}});

  const std::vector<Vec3> bind = BindWorldPositions(motion, unit.scale);
  std::vector<float> inverse_bind(joints * 16, 0.0f);
  for (size_t j = 0; j < joints; ++j) {
    float* m = inverse_bind.data() + j * 16;  // column-major
    m[0] = m[5] = m[10] = m[15] = 1.0f;
    m[12] = -bind[j].x;
    m[13] = -bind[j].y;
    m[14] = -bind[j].z;
  }
  Json skin_joints = Json::array();
  for (size_t j = 0; j < joints; ++j) skin_joints.push_back(j);
  Json skin = {{"joints", std::move(skin_joints)},
               {"inverseBindMatrices", buffer.Add(inverse_bind, kFloat, joints, "MAT4")}};
  skin["skeleton"] = scene_nodes[0];
  document["skins"] = Json::array({std::move(skin)});

  if (options.mesh) MOCAPDB_RETURN_IF_ERROR(AddMesh(motion, bind, unit.scale, &buffer, &document));
  if (motion.frame_count >= 2) AddAnimation(motion, unit.scale, &buffer, &document);
  if (document.contains("animations")) document["animations"][0]["name"] = options.source;

  GltfDocument out;
  out.bin = buffer.Take();
  Json gltf_buffer = {{"byteLength", out.bin.size()}};
  if (!bin_uri.empty()) gltf_buffer["uri"] = PercentEncoded(bin_uri);
  document["buffers"] = Json::array({std::move(gltf_buffer)});
  // Joint names are bytes from a BVH file: invalid UTF-8 becomes U+FFFD, never an exception.
  out.json = document.dump(-1, ' ', false, Json::error_handler_t::replace);
  return out;
}

Result<std::string> PackGlb(const GltfDocument& document) {
  // The container's integers, and the buffer's floats, are little-endian.
  static_assert(std::endian::native == std::endian::little);
  std::string json = document.json;
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string bin = document.bin;
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  const uint64_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("a .glb holds at most 4 GiB; this motion needs " +
                                   std::to_string(total) + " bytes (write .gltf instead)");
  }
  std::string out;
  out.reserve(total);
  auto put32 = [&](uint32_t value) {
    char bytes[4];
    std::memcpy(bytes, &value, 4);
    out.append(bytes, 4);
  };
  put32(0x46546C67);  // "glTF"
  put32(2);
  put32(static_cast<uint32_t>(total));
  put32(static_cast<uint32_t>(json.size()));
  put32(0x4E4F534A);  // "JSON"
  out += json;
  if (!bin.empty()) {
    put32(static_cast<uint32_t>(bin.size()));
    put32(0x004E4942);  // "BIN\0"
    out += bin;
  }
  return out;
}

}  // namespace mocapdb::interchange
