// mocapdb get: frames and joints of a stored motion, as text or JSON.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/database.h"
#include "mocapdb/kinematics.h"
#include "mocapdb/sample.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb get DB|CATALOG KEY [--frames A:B | --at T [--interpolate] [--wrap]]\n"
    "                  [--joints NAME,NAME...] [--positions] [--json]\n"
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
    "  --positions         also each selected joint's world position (forward\n"
    "                      kinematics, spec/interchange.md 1), in the skeleton's units\n"
    "  --json              one JSON object: {key, frame_time, joints: [names],\n"
    "                      frames: [{index, rotations: [[w,x,y,z]...],\n"
    "                      translations: {name: [x,y,z]}}]}, as inspect --json;\n"
    "                      with --positions each frame has positions: [[x,y,z]...];\n"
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

// Prints the frames of one motion, one at a time, as text or as the JSON
// object of --json (written by hand around the frames, so that memory follows
// a batch of frames, never the motion).
class FramePrinter {
 public:
  FramePrinter(const MotionRef& ref, const Skeleton& bones, const std::vector<uint32_t>& joints,
               bool json)
      : bones_(bones), joints_(joints), json_(json) {
    if (!json_) return;
    JsonWriter head;
    head.BeginObject();
    WriteMotionHeader(head, ref);
    head.Key("joints");
    head.BeginArray();
    for (uint32_t joint : joints_) head.String(bones_.joint(joint).name);
    head.EndArray();
    head.Key("frames");
    std::fputs(head.str().c_str(), stdout);
  }

  // Frame `index` (sampled at `time` seconds for --at): the rotations of the
  // selected joints and the motion's translations for that frame, and with
  // --positions (`positions` not null) the selected joints' world positions.
  void Print(uint32_t index, std::optional<double> time, const Quat* rotations,
             const Vec3* translations, const Vec3* positions) {
    if (json_) {
      JsonWriter frame;
      frame.BeginObject();
      frame.Key("index");
      frame.Uint(index);
      if (time) {
        frame.Key("time");
        frame.Double(*time);
      }
      frame.Key("rotations");
      frame.BeginArray();
      for (size_t i = 0; i < joints_.size(); ++i) {
        WriteQuat(frame, rotations[i]);
      }
      frame.EndArray();
      frame.Key("translations");
      frame.BeginObject();
      for (uint32_t joint : joints_) {
        const int32_t slot = bones_.joint(joint).translation_slot;
        if (slot < 0) continue;
        frame.Key(bones_.joint(joint).name);
        WriteVec3(frame, translations[slot]);
      }
      frame.EndObject();
      if (positions != nullptr) {
        frame.Key("positions");
        frame.BeginArray();
        for (size_t i = 0; i < joints_.size(); ++i) WriteVec3(frame, positions[i]);
        frame.EndArray();
      }
      frame.EndObject();
      std::fputs(frames_ == 0 ? "[" : ",", stdout);
      std::fputs(frame.str().c_str(), stdout);
    } else {
      if (time) {
        std::printf("time %.9g s (frame %u):\n", *time, index);
      } else {
        std::printf("frame %u:\n", index);
      }
      for (size_t i = 0; i < joints_.size(); ++i) {
        const Joint& joint = bones_.joint(joints_[i]);
        const Quat& q = rotations[i];
        std::printf("  %-24s q = (%.7f, %.7f, %.7f, %.7f)", Printable(joint.name).c_str(), q.w, q.x,
                    q.y, q.z);
        if (joint.translation_slot >= 0) {
          const Vec3& t = translations[joint.translation_slot];
          std::printf("  t = (%g, %g, %g)", t.x, t.y, t.z);
        }
        if (positions != nullptr) {
          std::printf("  p = (%.9g, %.9g, %.9g)", positions[i].x, positions[i].y, positions[i].z);
        }
        std::printf("\n");
      }
    }
    ++frames_;
  }

  // Ends the output after the last frame.
  void Finish() {
    if (json_) std::fputs(frames_ == 0 ? "[]}\n" : "]}\n", stdout);
  }
  // Ends the line of a JSON output cut short by an error (the error follows on stderr).
  void Abandon() {
    if (json_) std::fputs("\n", stdout);
  }

 private:
  const Skeleton& bones_;
  const std::vector<uint32_t>& joints_;
  const bool json_;
  uint64_t frames_ = 0;
};

// World positions of `joints` in the pose sampled at `at` seconds: every joint
// sampled as `options` says, then forward kinematics of that one pose.
Result<std::vector<Vec3>> SampledWorldPositions(const Database& db, const MotionRef& ref, double at,
                                                SampleOptions options,
                                                const std::vector<uint32_t>& joints) {
  MOCAPDB_ASSIGN_OR_RETURN(auto skeleton, db.GetSkeleton(ref));
  options.joints = {};
  Motion pose;
  pose.skeleton = skeleton;
  pose.frame_time = ref.frame_time();
  pose.frame_count = 1;
  pose.rotations.resize(ref.joint_count());
  pose.translations.resize(ref.translated_count());
  MOCAPDB_RETURN_IF_ERROR(
      db.Sample(ref, at, options, PoseBuffer{pose.rotations, {}, pose.translations}));
  std::vector<Vec3> positions(joints.size());
  MOCAPDB_RETURN_IF_ERROR(ComputeWorldPoses(pose, {{0, 1}, joints}, {positions, {}}));
  return positions;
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
    return Fail("get",
                Status::InvalidArgument(args.positional()[0] + ": motion '" + args.positional()[1] +
                                        "': " + std::string(point.status().message())));
  }
  std::vector<Quat> rotations(joints.size());
  std::vector<Vec3> translations(ref.translated_count());
  if (Status status = db.Sample(ref, at, options, PoseBuffer{rotations, {}, translations});
      !status.ok()) {
    return Fail("get", status);
  }
  std::vector<Vec3> positions;
  if (args.Has("positions")) {
    auto world = SampledWorldPositions(db, ref, at, options, joints);
    if (!world.ok()) return Fail("get", world.status());
    positions = std::move(*world);
  }
  FramePrinter printer(ref, bones, joints, args.Has("json"));
  printer.Print(point->frames[0], at, rotations.data(), translations.data(),
                positions.empty() ? nullptr : positions.data());
  printer.Finish();
  return 0;
}

int RunGet(const std::vector<std::string>& argv) {
  Args args({"json", "interpolate", "wrap", "positions"}, {"frames", "joints", "at"});
  if (auto exit = ParseArgsOrExit("get", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) return UsageError("get", "expected DB and KEY");
  if (Status frames = CheckFramesSyntax(args); !frames.ok()) {
    return UsageError("get", std::string(frames.message()));
  }
  auto db = OpenForReadingKey("get", args.positional()[0], args.positional()[1]);
  if (!db.ok()) return Fail("get", db.status());
  auto ref = FindMotion(**db, args.positional()[1]);
  if (!ref.ok()) return Fail("get", ref.status());
  auto skeleton = (*db)->GetSkeleton(*ref);
  if (!skeleton.ok()) return Fail("get", skeleton.status());
  if (args.Has("at") && args.Has("frames")) {
    return UsageError("get", "--at and --frames exclude each other");
  }
  if ((args.Has("interpolate") || args.Has("wrap")) && !args.Has("at")) {
    return UsageError("get", "--interpolate and --wrap need --at");
  }
  std::optional<double> at;
  if (auto text = args.Value("at")) {
    auto seconds = ParseDouble(*text, "--at");
    if (!seconds.ok()) return UsageError("get", std::string(seconds.status().message()));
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
  if (at) return ReadExit(**db, PrintSampledPose(**db, *ref, bones, joints, *at, args));
  const size_t width = joints.size();
  // Frames are read and printed in batches of at most 64 MiB, so that memory
  // follows the batch, never the frame count a (possibly hostile) file
  // declares. A motion that fits one batch is verified whole before anything
  // is printed; a larger one may print some batches before a damaged one.
  const uint64_t frame_bytes =
      width * (sizeof(Quat) + sizeof(Vec3)) + uint64_t{ref->translated_count()} * sizeof(Vec3) + 1;
  const uint32_t batch_frames = static_cast<uint32_t>(
      std::clamp<uint64_t>((uint64_t{64} << 20) / frame_bytes, 1, range.size() + 1));
  std::vector<Quat> rotations;
  std::vector<Vec3> translations, positions;
  const bool with_positions = args.Has("positions");
  FramePrinter printer(*ref, bones, joints, args.Has("json"));
  const uint32_t translated = ref->translated_count();
  for (uint32_t begin = range.begin; begin < range.end;) {
    const uint32_t end = begin + std::min(batch_frames, range.end - begin);
    const uint32_t count = end - begin;
    rotations.resize(size_t{count} * width);
    translations.resize(size_t{count} * translated);
    GetRequest request;
    request.frames = {begin, end};
    request.joints = joints;
    if (Status status = (*db)->Get(*ref, request, PoseBuffer{rotations, {}, translations});
        !status.ok()) {
      printer.Abandon();
      return Fail("get", status);
    }
    if (with_positions) {
      positions.resize(size_t{count} * width);
      if (Status status = ComputeWorldPoses(**db, *ref, {{begin, end}, joints}, {positions, {}});
          !status.ok()) {
        printer.Abandon();
        return Fail("get", status);
      }
    }
    for (uint32_t f = 0; f < count; ++f) {
      printer.Print(begin + f, std::nullopt, rotations.data() + size_t{f} * width,
                    translations.data() + size_t{f} * translated,
                    with_positions ? positions.data() + size_t{f} * width : nullptr);
    }
    begin = end;
  }
  printer.Finish();
  return ReadExit(**db, 0);
}

}  // namespace

MOCAPDB_COMMAND(get, "get", "print frames and joints of a stored motion (text or JSON)", RunGet);

}  // namespace mocapdb::cli
