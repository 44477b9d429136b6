// mocapdb export: a stored motion (or a frame range of it) back to BVH.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/database.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb export DB KEY OUT.bvh [--frames A:B] [--force]\n"
    "\n"
    "Writes motion KEY (frames A to B-1, default all) as BVH in its original\n"
    "channel layout to OUT.bvh, through a temporary file and an atomic rename.\n"
    "OUT.bvh must be a regular file (a device, FIFO or directory is refused) and\n"
    "not the database; an existing OUT.bvh is replaced only with --force.\n"
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read, KEY is absent, the data is\n"
    "damaged or OUT.bvh cannot be written, 2 on a usage error.\n";

int RunExport(const std::vector<std::string>& argv) {
  Args args({"force"}, {"frames"});
  if (auto exit = ParseArgsOrExit("export", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 3) {
    return UsageError("export", "expected DB, KEY and OUT.bvh", kUsage);
  }
  if (Status frames = CheckFramesSyntax(args); !frames.ok()) {
    return UsageError("export", std::string(frames.message()), kUsage);
  }
  const OutputFileOptions output{.overwrite = args.Has("force"),
                                 .protected_files = {args.positional()[0]}};
  if (auto target = CheckOutputPath(args.positional()[2], output); !target.ok()) {
    return Fail("export", target.status());
  }
  auto db = Database::Open(args.positional()[0]);
  if (!db.ok()) return Fail("export", db.status());
  auto ref = FindMotion(**db, args.positional()[1]);
  if (!ref.ok()) return Fail("export", ref.status());
  auto frames = ParseFramesOption(args, ref->frame_count());
  if (!frames.ok()) return Fail("export", frames.status());
  const FrameRange range = *frames;
  auto motion = (*db)->ReadMotion(*ref, range);
  if (!motion.ok()) return Fail("export", motion.status());
  if (Status status = WriteBvhFile(*motion, args.positional()[2], output); !status.ok()) {
    return Fail("export", status);
  }
  std::printf("wrote %u frames of %s to %s\n", range.size(), args.positional()[1].c_str(),
              args.positional()[2].c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(export, "export", "write a stored motion back to a BVH file", RunExport);

}  // namespace mocapdb::cli
