// mocapdb rewrite: reads a BVH file into the model and writes it back.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "presentation/args.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb rewrite IN.bvh OUT.bvh [--frames A:B] [--force]\n"
    "\n"
    "Reads IN.bvh into the motion model (quaternions, raw translations) and writes\n"
    "it to OUT.bvh in its original channel layout, with its End Sites, Frame Time\n"
    "and frame count. Rotations come back within 1e-5 rad of IN's angles;\n"
    "positions and offsets as the float32 nearest to IN's text (about 7\n"
    "significant digits: -880.362641 is written -880.3627), and exactly so after\n"
    "a second rewrite.\n"
    "OUT.bvh is written through a temporary file and an atomic rename; it must be\n"
    "a regular file (a device, FIFO or directory is refused). An existing OUT.bvh\n"
    "(IN.bvh itself too) is replaced only with --force.\n"
    "\n"
    "  --frames A:B   write only frames A to B-1 (0-based, half-open)\n"
    "  --force        replace an existing OUT.bvh\n"
    "\n"
    "Exit status: 0 on success, 1 if IN.bvh cannot be read or parsed (the message\n"
    "names file:line:column) or OUT.bvh cannot be written, 2 on a usage error.\n";

int RunRewrite(const std::vector<std::string>& argv) {
  Args args({"force"}, {"frames"});
  if (auto exit = ParseArgsOrExit("rewrite", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 2) {
    return UsageError("rewrite", "expected IN.bvh and OUT.bvh");
  }
  const std::string& in = args.positional()[0];
  const std::string& out = args.positional()[1];
  auto document = ReadBvhFile(in);
  if (!document.ok()) return Fail("rewrite", document.status());
  for (const std::string& warning : document->warnings) {
    std::fprintf(stderr, "mocapdb rewrite: warning: %s\n", Printable(warning).c_str());
  }
  const Motion& motion = document->motion;
  auto frames = ParseFramesOption(args, motion.frame_count);
  if (!frames.ok()) return UsageError("rewrite", std::string(frames.status().message()));
  const FrameRange range = *frames;
  const OutputFileOptions output{.overwrite = args.Has("force"), .protected_files = {}};
  if (Status status = WriteBvhFile(motion, range, out, output); !status.ok()) {
    return Fail("rewrite", status);
  }
  std::printf("wrote %s: %u frames, %zu joints\n", out.c_str(), range.size(), motion.joint_count());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(rewrite, "rewrite", "read a BVH file into the model and write it back", RunRewrite);

}  // namespace mocapdb::cli
