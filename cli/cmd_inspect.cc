// mocapdb inspect: what a BVH file (or an FBX, glTF or Collada file, through the scene
// reader) holds, as text or as one JSON object.
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/scene_reader.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb inspect FILE [--frames A:B] [--json] [--animation NAME]\n"
    "\n"
    "Reads FILE (.bvh, or .fbx, .gltf, .glb, .dae as `import` reads them,\n"
    "spec/scene-import.md) and prints its skeleton (joints, parents, offsets,\n"
    "channel layouts and rotation orders), frame count, frame time and any\n"
    "warnings; a scene file's every animation in turn, headed FILE#NAME.\n"
    "\n"
    "  --frames A:B   also print frames A to B-1 (0-based, half-open; \"A:\" to the\n"
    "                 end, \":B\" from 0): per joint the rotation quaternion w x y z,\n"
    "                 and the raw position channel values of joints that have them\n"
    "  --json         print one JSON object instead: frame_time, frame_count,\n"
    "                 joints [{name, parent, offset, channels}] in declaration order\n"
    "                 (End Sites not listed) and, with --frames, frames [{index,\n"
    "                 rotations [[w,x,y,z] per joint], translations {name: [x,y,z]}}].\n"
    "                 Warnings then go to stderr. A scene file of several\n"
    "                 animations needs --animation.\n"
    "  --animation N  only the animation named N (as in FILE#N) of a scene file\n"
    "\n"
    "Exit status: 0 on success, 1 if the file cannot be read or parsed (the message\n"
    "names file:line:column), 2 on a usage error.\n";

std::string PrintJson(const Motion& motion, const FrameRange* range) {
  const Skeleton& skeleton = *motion.skeleton;
  JsonWriter json;
  json.BeginObject();
  json.Key("frame_time");
  json.Double(motion.frame_time);
  json.Key("frame_count");
  json.Uint(motion.frame_count);
  json.Key("joints");
  WriteJoints(json, skeleton);
  if (range != nullptr) {
    json.Key("frames");
    json.BeginArray();
    for (uint32_t f = range->begin; f < range->end; ++f) {
      json.BeginObject();
      json.Key("index");
      json.Uint(f);
      json.Key("rotations");
      json.BeginArray();
      for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
        const Quat& q = motion.rotation(f, j);
        json.BeginArray();
        json.Float(q.w);
        json.Float(q.x);
        json.Float(q.y);
        json.Float(q.z);
        json.EndArray();
      }
      json.EndArray();
      json.Key("translations");
      json.BeginObject();
      for (uint32_t slot = 0; slot < motion.translated_count(); ++slot) {
        json.Key(skeleton.joint(skeleton.translated_joints()[slot]).name);
        WriteVec3(json, motion.translation(f, slot));
      }
      json.EndObject();
      json.EndObject();
    }
    json.EndArray();
  }
  json.EndObject();
  return json.Take();
}

std::string Channels(const Joint& joint) {
  std::string out;
  for (Channel channel : joint.channels) {
    if (!out.empty()) out += ' ';
    out += ChannelName(channel);
  }
  return out.empty() ? "(none)" : out;
}

// "Z Y X" for the rotation channels of a joint, or "-" if it has none.
std::string RotationOrderText(const Joint& joint) {
  std::string out;
  for (Channel channel : joint.channels) {
    if (!IsRotation(channel)) continue;
    if (!out.empty()) out += ' ';
    out += "XYZ"[AxisOf(channel)];
  }
  return out.empty() ? "-" : out;
}

void PrintText(const std::string& path, const Motion& motion,
               const std::vector<std::string>& warnings, const FrameRange* range) {
  const Skeleton& skeleton = *motion.skeleton;
  std::printf("%s\n", Printable(path).c_str());
  std::printf("frames: %u\n", motion.frame_count);
  if (motion.frame_time > 0.0) {
    std::printf("frame time: %.9g s (%.7g fps)\n", motion.frame_time, 1.0 / motion.frame_time);
  } else {
    std::printf("frame time: %.9g s\n", motion.frame_time);
  }
  std::printf("joints: %zu, End Sites: %zu, channels per frame: %zu\n", skeleton.joint_count(),
              skeleton.end_sites().size(), skeleton.channel_count());
  std::map<std::string, size_t> orders;
  for (const Joint& joint : skeleton.joints()) ++orders[RotationOrderText(joint)];
  std::printf("rotation orders:");
  for (const auto& [order, count] : orders) std::printf("  %s x%zu", order.c_str(), count);
  std::printf("\n\nskeleton (index parent name offset channels):\n");
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    std::printf("  %4zu %4d  %s  (%g, %g, %g)  %s\n", j, joint.parent,
                Printable(joint.name).c_str(), joint.offset.x, joint.offset.y, joint.offset.z,
                Channels(joint).c_str());
  }
  for (const EndSite& site : skeleton.end_sites()) {
    std::printf("     - %4d  End Site%s%s  (%g, %g, %g)\n", site.parent,
                site.name.empty() ? "" : " ", Printable(site.name).c_str(), site.offset.x,
                site.offset.y, site.offset.z);
  }
  if (range != nullptr) {
    for (uint32_t f = range->begin; f < range->end; ++f) {
      std::printf("\nframe %u:\n", f);
      for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
        const Quat& q = motion.rotation(f, j);
        const Joint& joint = skeleton.joint(j);
        std::printf("  %-24s q = (%.7f, %.7f, %.7f, %.7f)", Printable(joint.name).c_str(), q.w, q.x,
                    q.y, q.z);
        if (joint.translation_slot >= 0) {
          const Vec3& t = motion.translation(f, static_cast<uint32_t>(joint.translation_slot));
          std::printf("  t = (%g, %g, %g)", t.x, t.y, t.z);
        }
        std::printf("\n");
      }
    }
  }
  std::printf("\nwarnings: %zu\n", warnings.size());
  for (const std::string& warning : warnings) {
    std::printf("  %s\n", Printable(warning).c_str());
  }
}

// One motion of the file: its label in the text output, its motion and warnings.
struct Inspected {
  std::string label;
  Motion motion;
  std::vector<std::string> warnings;
};

Result<std::vector<Inspected>> ReadInspected(const std::string& path,
                                             const std::optional<std::string>& animation) {
  std::vector<Inspected> out;
  if (!IsSceneFile(path)) {
    MOCAPDB_ASSIGN_OR_RETURN(BvhDocument document, ReadBvhFile(path));
    out.push_back({path, std::move(document.motion), std::move(document.warnings)});
    return out;
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<SceneMotion> scene, ReadSceneFile(path));
  std::string names;
  for (SceneMotion& motion : scene) {
    names.append(names.empty() ? "" : ", ")
        .append(motion.key_suffix.empty() ? motion.name : motion.key_suffix.substr(1));
    if (!animation || motion.key_suffix == "#" + *animation ||
        (scene.size() == 1 && motion.name == *animation)) {
      out.push_back(
          {path + motion.key_suffix, std::move(motion.motion), std::move(motion.warnings)});
    }
  }
  if (out.empty()) {
    return Status::NotFound(path + ": no animation '" + *animation + "' (the file holds " + names +
                            ")");
  }
  return out;
}

int RunInspect(const std::vector<std::string>& argv) {
  Args args({"json"}, {"frames", "animation"});
  if (auto exit = ParseArgsOrExit("inspect", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("inspect", "expected FILE");
  const std::string& path = args.positional()[0];
  if (args.Has("animation") && !IsSceneFile(path)) {
    return UsageError("inspect", "--animation is for FBX, glTF and Collada files");
  }
  auto inspected = ReadInspected(path, args.Value("animation"));
  if (!inspected.ok()) return Fail("inspect", inspected.status());
  if (args.Has("json") && inspected->size() > 1) {
    return UsageError("inspect", path + " holds " + std::to_string(inspected->size()) +
                                     " animations; choose one with --animation NAME");
  }
  for (const Inspected& one : *inspected) {
    auto range = ParseFramesOption(args, one.motion.frame_count);
    if (!range.ok()) return UsageError("inspect", std::string(range.status().message()));
    const FrameRange* selected = args.Has("frames") ? &*range : nullptr;
    if (args.Has("json")) {
      for (const std::string& warning : one.warnings) {
        std::fprintf(stderr, "mocapdb inspect: warning: %s\n", Printable(warning).c_str());
      }
      std::string json = PrintJson(one.motion, selected);
      std::fwrite(json.data(), 1, json.size(), stdout);
      std::fputc('\n', stdout);
    } else {
      if (&one != &inspected->front()) std::printf("\n");
      PrintText(one.label, one.motion, one.warnings, selected);
    }
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(inspect, "inspect",
                "show the skeleton, frames and warnings of a BVH, FBX, glTF or Collada file",
                RunInspect);

}  // namespace mocapdb::cli
