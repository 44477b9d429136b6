// mocapdb get: frames and joints of a stored motion, as text or JSON.
#include <cstdio>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/json.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb get DB KEY [--frames A:B] [--joints NAME,NAME...] [--json]\n"
    "\n"
    "Reads frames A to B-1 (default: all) of motion KEY, verifying checksums, and\n"
    "prints per frame the rotation quaternion w x y z of each selected joint (in the\n"
    "order given; default: all joints) and the raw position channel values of the\n"
    "selected joints that have position channels.\n"
    "\n"
    "  --frames A:B        0-based, half-open; \"A:\" to the end, \":B\" from 0\n"
    "  --joints NAME,...   joint names, comma-separated\n"
    "  --json              one JSON object: {key, frame_time, joints: [names],\n"
    "                      frames: [{index, rotations: [[w,x,y,z]...],\n"
    "                      translations: {name: [x,y,z]}}]}, as inspect --json\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read, KEY or a joint is absent\n"
    "or the data is damaged, 2 on a usage error.\n";

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    names.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

void JsonFloats(JsonWriter& json, std::initializer_list<float> values) {
  json.BeginArray();
  for (float value : values) json.Float(value);
  json.EndArray();
}

int RunGet(const std::vector<std::string>& argv) {
  Args args({"json"}, {"frames", "joints"});
  if (auto exit = ParseArgsOrExit("get", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("get", "expected DB and KEY", kUsage);
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("get", db.status());
  auto ref = (*db)->Find(args.positional()[1]);
  if (!ref.ok()) return Fail("get", ref.status());
  auto skeleton = (*db)->GetSkeleton(*ref);
  if (!skeleton.ok()) return Fail("get", skeleton.status());
  auto frames = ParseFramesOption(args, ref->frame_count());
  if (!frames.ok()) return Fail("get", frames.status());
  const FrameRange range = *frames;
  std::vector<uint32_t> joints;
  if (auto text = args.Value("joints")) {
    for (const std::string& name : SplitNames(*text)) {
      int32_t joint = (*skeleton)->FindJoint(name);
      if (joint < 0) {
        return Fail("get", Status::NotFound("motion '" + args.positional()[1] +
                                            "' has no joint named '" + name + "'"));
      }
      joints.push_back(static_cast<uint32_t>(joint));
    }
  } else {
    for (uint32_t j = 0; j < ref->joint_count(); ++j) joints.push_back(j);
  }
  std::vector<Quat> rotations(size_t{range.size()} * joints.size());
  std::vector<Vec3> translations(size_t{range.size()} * ref->translated_count());
  GetRequest request;
  request.frames = range;
  request.joints = joints;
  if (Status status = (*db)->Get(*ref, request, PoseBuffer{rotations, {}, translations}); !status.ok()) {
    return Fail("get", status);
  }
  const Skeleton& bones = **skeleton;
  const size_t width = joints.size();
  if (args.Has("json")) {
    JsonWriter json;
    json.BeginObject();
    json.Key("key");
    json.String(ref->key());
    json.Key("frame_time");
    json.Double(ref->frame_time());
    json.Key("joints");
    json.BeginArray();
    for (uint32_t joint : joints) json.String(bones.joint(joint).name);
    json.EndArray();
    json.Key("frames");
    json.BeginArray();
    for (uint32_t f = 0; f < range.size(); ++f) {
      json.BeginObject();
      json.Key("index");
      json.Uint(range.begin + f);
      json.Key("rotations");
      json.BeginArray();
      for (size_t i = 0; i < width; ++i) {
        const Quat& q = rotations[f * width + i];
        JsonFloats(json, {q.w, q.x, q.y, q.z});
      }
      json.EndArray();
      json.Key("translations");
      json.BeginObject();
      for (uint32_t joint : joints) {
        int32_t slot = bones.joint(joint).translation_slot;
        if (slot < 0) continue;
        const Vec3& t = translations[f * ref->translated_count() + static_cast<uint32_t>(slot)];
        json.Key(bones.joint(joint).name);
        JsonFloats(json, {t.x, t.y, t.z});
      }
      json.EndObject();
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
    std::printf("%s\n", json.str().c_str());
    return 0;
  }
  for (uint32_t f = 0; f < range.size(); ++f) {
    std::printf("frame %u:\n", range.begin + f);
    for (size_t i = 0; i < width; ++i) {
      const Joint& joint = bones.joint(joints[i]);
      const Quat& q = rotations[f * width + i];
      std::printf("  %-24s q = (%.7f, %.7f, %.7f, %.7f)", joint.name.c_str(), q.w, q.x, q.y, q.z);
      if (joint.translation_slot >= 0) {
        const Vec3& t = translations[f * ref->translated_count() + static_cast<uint32_t>(joint.translation_slot)];
        std::printf("  t = (%g, %g, %g)", t.x, t.y, t.z);
      }
      std::printf("\n");
    }
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(get, "get", "print frames and joints of a stored motion (text or JSON)", RunGet);

}  // namespace mocapdb::cli
