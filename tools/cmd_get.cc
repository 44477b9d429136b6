// mocapdb get: frames and joints of a stored motion, as text or JSON.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/sample.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/json.h"
#include "tools/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb get DB KEY [--frames A:B | --at T [--interpolate] [--wrap]]\n"
    "                  [--joints NAME,NAME...] [--json]\n"
    "\n"
    "Reads frames A to B-1 (default: all) of motion KEY, verifying checksums, and\n"
    "prints per frame the rotation quaternion w x y z of each selected joint (in the\n"
    "order given; default: all joints) and the raw position channel values of the\n"
    "selected joints that have position channels.\n"
    "\n"
    "  --frames A:B        0-based, half-open; \"A:\" to the end, \":B\" from 0\n"
    "  --at T              instead of frames, the pose at T seconds (spec/sampling.md):\n"
    "                      the nearest frame, clamped to the motion\n"
    "  --interpolate       with --at: slerp/lerp between the frames around T\n"
    "  --wrap              with --at: loop the motion (the last frame joins the first)\n"
    "  --joints NAME,...   joint names, comma-separated\n"
    "  --json              one JSON object: {key, frame_time, joints: [names],\n"
    "                      frames: [{index, rotations: [[w,x,y,z]...],\n"
    "                      translations: {name: [x,y,z]}}]}, as inspect --json;\n"
    "                      with --at one frame, plus \"time\": T, whose index is\n"
    "                      the frame used (--interpolate: the one at or before T)\n"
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

// The pose at `at` seconds (--at), as one frame of text or JSON.
int PrintSampledPose(const Database& db, const MotionRef& ref, const Skeleton& bones,
                     const std::vector<uint32_t>& joints, double at, const Args& args) {
  SampleOptions options;
  options.rounding =
      args.Has("interpolate") ? SampleRounding::kInterpolate : SampleRounding::kNearest;
  options.looping = args.Has("wrap") ? SampleLooping::kWrap : SampleLooping::kClamp;
  options.joints = joints;
  auto point =
      LocateSample(ref.frame_count(), ref.frame_time(), at, options.rounding, options.looping);
  if (!point.ok()) {
    return Fail("get", Status::InvalidArgument(args.positional()[0] + ": motion '" +
                                               args.positional()[1] +
                                               "': " + std::string(point.status().message())));
  }
  const uint32_t frame = point->frames[0];
  std::vector<Quat> rotations(joints.size());
  std::vector<Vec3> translations(ref.translated_count());
  if (Status status = db.Sample(ref, at, options, PoseBuffer{rotations, {}, translations});
      !status.ok()) {
    return Fail("get", status);
  }
  if (args.Has("json")) {
    JsonWriter json;
    json.BeginObject();
    json.Key("key");
    json.String(ref.key());
    json.Key("frame_time");
    json.Double(ref.frame_time());
    json.Key("joints");
    json.BeginArray();
    for (uint32_t joint : joints) json.String(bones.joint(joint).name);
    json.EndArray();
    json.Key("frames");
    json.BeginArray();
    json.BeginObject();
    json.Key("index");
    json.Uint(frame);
    json.Key("time");
    json.Double(at);
    json.Key("rotations");
    json.BeginArray();
    for (const Quat& q : rotations) JsonFloats(json, {q.w, q.x, q.y, q.z});
    json.EndArray();
    json.Key("translations");
    json.BeginObject();
    for (uint32_t joint : joints) {
      const int32_t slot = bones.joint(joint).translation_slot;
      if (slot < 0) continue;
      const Vec3& t = translations[static_cast<uint32_t>(slot)];
      json.Key(bones.joint(joint).name);
      JsonFloats(json, {t.x, t.y, t.z});
    }
    json.EndObject();
    json.EndObject();
    json.EndArray();
    json.EndObject();
    std::printf("%s\n", json.str().c_str());
    return 0;
  }
  std::printf("time %.9g s (frame %u):\n", at, frame);
  for (size_t i = 0; i < joints.size(); ++i) {
    const Joint& joint = bones.joint(joints[i]);
    const Quat& q = rotations[i];
    std::printf("  %-24s q = (%.7f, %.7f, %.7f, %.7f)", Printable(joint.name).c_str(), q.w, q.x,
                q.y, q.z);
    if (joint.translation_slot >= 0) {
      const Vec3& t = translations[static_cast<uint32_t>(joint.translation_slot)];
      std::printf("  t = (%g, %g, %g)", t.x, t.y, t.z);
    }
    std::printf("\n");
  }
  return 0;
}

int RunGet(const std::vector<std::string>& argv) {
  Args args({"json", "interpolate", "wrap"}, {"frames", "joints", "at"});
  if (auto exit = ParseArgsOrExit("get", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("get", "expected DB and KEY", kUsage);
  if (Status frames = CheckFramesSyntax(args); !frames.ok()) {
    return UsageError("get", std::string(frames.message()), kUsage);
  }
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("get", db.status());
  auto ref = (*db)->Find(args.positional()[1]);
  if (!ref.ok()) return Fail("get", ref.status());
  auto skeleton = (*db)->GetSkeleton(*ref);
  if (!skeleton.ok()) return Fail("get", skeleton.status());
  if (args.Has("at") && args.Has("frames")) {
    return UsageError("get", "--at and --frames exclude each other", kUsage);
  }
  if ((args.Has("interpolate") || args.Has("wrap")) && !args.Has("at")) {
    return UsageError("get", "--interpolate and --wrap need --at", kUsage);
  }
  std::optional<double> at;
  if (auto text = args.Value("at")) {
    auto seconds = ParseDouble(*text, "--at");
    if (!seconds.ok()) return UsageError("get", std::string(seconds.status().message()), kUsage);
    at = *seconds;
  }
  auto frames = ParseFramesOption(args, ref->frame_count());
  if (!frames.ok()) return Fail("get", frames.status());
  FrameRange range = *frames;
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
  const Skeleton& bones = **skeleton;
  if (at) return PrintSampledPose(**db, *ref, bones, joints, *at, args);
  const size_t width = joints.size();
  // Frames are read and printed in batches of at most 64 MiB, so that memory
  // follows the batch, never the frame count a (possibly hostile) file
  // declares. A motion that fits one batch is verified whole before anything
  // is printed; a larger one may print some batches before a damaged one.
  const uint64_t frame_bytes =
      width * sizeof(Quat) + uint64_t{ref->translated_count()} * sizeof(Vec3) + 1;
  const uint32_t batch_frames = static_cast<uint32_t>(
      std::clamp<uint64_t>((uint64_t{64} << 20) / frame_bytes, 1, range.size() + 1));
  std::vector<Quat> rotations;
  std::vector<Vec3> translations;
  const bool json = args.Has("json");
  if (json) {
    JsonWriter head;
    head.BeginObject();
    head.Key("key");
    head.String(ref->key());
    head.Key("frame_time");
    head.Double(ref->frame_time());
    head.Key("joints");
    head.BeginArray();
    for (uint32_t joint : joints) head.String(bones.joint(joint).name);
    head.EndArray();
    head.Key("frames");
    // The frames array is written by hand, one frame's object at a time.
    std::fputs(head.str().c_str(), stdout);
  }
  bool first_frame = true;
  for (uint32_t begin = range.begin; begin < range.end;) {
    const uint32_t end = begin + std::min(batch_frames, range.end - begin);
    const uint32_t count = end - begin;
    rotations.resize(size_t{count} * width);
    translations.resize(size_t{count} * ref->translated_count());
    GetRequest request;
    request.frames = {begin, end};
    request.joints = joints;
    if (Status status = (*db)->Get(*ref, request, PoseBuffer{rotations, {}, translations});
        !status.ok()) {
      if (json) std::fputs("\n", stdout);
      return Fail("get", status);
    }
    for (uint32_t f = 0; f < count; ++f) {
      if (json) {
        JsonWriter frame;
        frame.BeginObject();
        frame.Key("index");
        frame.Uint(begin + f);
        frame.Key("rotations");
        frame.BeginArray();
        for (size_t i = 0; i < width; ++i) {
          const Quat& q = rotations[f * width + i];
          JsonFloats(frame, {q.w, q.x, q.y, q.z});
        }
        frame.EndArray();
        frame.Key("translations");
        frame.BeginObject();
        for (uint32_t joint : joints) {
          int32_t slot = bones.joint(joint).translation_slot;
          if (slot < 0) continue;
          const Vec3& t = translations[f * ref->translated_count() + static_cast<uint32_t>(slot)];
          frame.Key(bones.joint(joint).name);
          JsonFloats(frame, {t.x, t.y, t.z});
        }
        frame.EndObject();
        frame.EndObject();
        std::fputs(first_frame ? "[" : ",", stdout);
        std::fputs(frame.str().c_str(), stdout);
        first_frame = false;
        continue;
      }
      std::printf("frame %u:\n", begin + f);
      for (size_t i = 0; i < width; ++i) {
        const Joint& joint = bones.joint(joints[i]);
        const Quat& q = rotations[f * width + i];
        std::printf("  %-24s q = (%.7f, %.7f, %.7f, %.7f)", Printable(joint.name).c_str(), q.w, q.x, q.y, q.z);
        if (joint.translation_slot >= 0) {
          const Vec3& t = translations[f * ref->translated_count() +
                                       static_cast<uint32_t>(joint.translation_slot)];
          std::printf("  t = (%g, %g, %g)", t.x, t.y, t.z);
        }
        std::printf("\n");
      }
    }
    begin = end;
  }
  if (json) std::fputs(first_frame ? "[]}\n" : "]}\n", stdout);
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(get, "get", "print frames and joints of a stored motion (text or JSON)", RunGet);

}  // namespace mocapdb::cli
