// mocapdb rewrite: reads a BVH file into the model and writes it back.
#include <cstdio>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "tools/args.h"
#include "tools/command.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb rewrite IN.bvh OUT.bvh [--frames A:B]\n"
    "\n"
    "Reads IN.bvh into the motion model (quaternions, raw translations) and writes\n"
    "it to OUT.bvh in its original channel layout, with its End Sites, Frame Time\n"
    "and frame count. Rotations come back within 1e-5 rad, positions exactly.\n"
    "OUT.bvh is replaced atomically; IN.bvh and OUT.bvh may be the same file.\n"
    "\n"
    "  --frames A:B   write only frames A to B-1 (0-based, half-open)\n"
    "\n"
    "Exit status: 0 on success, 1 if IN.bvh cannot be read or parsed (the message\n"
    "names file:line:column) or OUT.bvh cannot be written, 2 on a usage error.\n";

int RunRewrite(const std::vector<std::string>& argv) {
  Args args({}, {"frames"});
  if (auto exit = ParseArgsOrExit("rewrite", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) {
    return UsageError("rewrite", "expected IN.bvh and OUT.bvh", kUsage);
  }
  const std::string& in = args.positional()[0];
  const std::string& out = args.positional()[1];
  auto document = ReadBvhFile(in);
  if (!document.ok()) return Fail("rewrite", document.status());
  for (const std::string& warning : document->warnings) {
    std::fprintf(stderr, "mocapdb rewrite: warning: %s\n", warning.c_str());
  }
  const Motion& motion = document->motion;
  auto frames = ParseFramesOption(args, motion.frame_count);
  if (!frames.ok()) return UsageError("rewrite", std::string(frames.status().message()), kUsage);
  const FrameRange range = *frames;
  if (Status status = WriteBvhFile(motion, range, out); !status.ok()) {
    return Fail("rewrite", status);
  }
  std::printf("wrote %s: %u frames, %zu joints\n", out.c_str(), range.size(), motion.joint_count());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(rewrite, "rewrite", "read a BVH file into the model and write it back", RunRewrite);

}  // namespace mocapdb::cli
