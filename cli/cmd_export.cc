// mocapdb export: a stored motion (or a frame range of it) to a motion file,
// the writer chosen by OUT's extension or --format (spec/interchange.md).
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/catalog.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_files.h"
#include "presentation/args.h"
#include "presentation/did_you_mean.h"
#include "presentation/reader_open.h"
#include "presentation/writer_args.h"

namespace mocapdb::cli {
namespace {

const std::string kUsage =
    std::string(
        "usage: mocapdb export DB|CATALOG KEY OUT [--frames A:B] [--force] [--format F]\n"
        "                      [--unit U | --scale S] [--positions]\n"
        "                      [--csv positions|rotations] [--mesh]\n"
        "\n"
        "Writes motion KEY (frames A to B-1, default all) to OUT in the format of\n"
        "OUT's extension: .bvh (its original channel layout), .gltf (with OUT.bin\n"
        "beside it), .glb, .npz or .csv (spec/interchange.md); any other extension\n"
        "is a usage error unless --format names the format. Every file is written\n"
        "through a temporary file and an atomic rename; it must be a regular file\n"
        "(a device, FIFO or directory is refused) and not the database; an existing\n"
        "file is replaced only with --force.\n"
        "\n"
        "  --frames A:B        0-based, half-open\n"
        "  --force             replace existing files\n") +
    kWriterOptionsUsage +
    "\n"
    "Exit status: 0 on success, 1 if DB cannot be read, KEY is absent, the data is\n"
    "damaged or OUT cannot be written, 2 on a usage error.\n";

int RunExport(const std::vector<std::string>& argv) {
  std::set<std::string> flags = kWriterFlags, options = kWriterOptions;
  flags.insert("force");
  options.insert("frames");
  Args args(flags, options);
  if (auto exit = ParseArgsOrExit("export", kUsage.c_str(), argv, &args)) return *exit;
  if (args.positional().size() != 3) {
    return UsageError("export", "expected DB, KEY and OUT");
  }
  if (Status frames = CheckFramesSyntax(args); !frames.ok()) {
    return UsageError("export", std::string(frames.message()));
  }
  const std::string& out = args.positional()[2];
  const OutputFileOptions output{.overwrite = args.Has("force"),
                                 .protected_files = {args.positional()[0]}};
  // A path that can never be written (a FIFO, a directory, the database) is
  // refused as such before its name is asked for a format.
  if (auto target = CheckOutputPath(out, output); !target.ok())
    return Fail("export", target.status());
  auto format = OutputFormatOf(args, out);
  if (!format.ok()) return UsageError("export", std::string(format.status().message()));
  auto writer = WriterOptionsOf(args, *format);
  if (!writer.ok()) return UsageError("export", std::string(writer.status().message()));
  writer->source = args.positional()[1];
  for (const std::string& path : OutputPathsOf(*format, out)) {
    if (auto target = CheckOutputPath(path, output); !target.ok()) {
      return Fail("export", target.status());
    }
  }
  auto db = Catalog::OpenDatabaseOrCatalog(args.positional()[0]);
  if (!db.ok()) return Fail("export", db.status());
  auto ref = FindMotion(**db, args.positional()[1]);
  if (!ref.ok()) return Fail("export", ref.status());
  auto frames = ParseFramesOption(args, ref->frame_count());
  if (!frames.ok()) return Fail("export", frames.status());
  const FrameRange range = *frames;
  auto motion = (*db)->DatabaseOf(*ref).ReadMotion(*ref, range);
  if (!motion.ok()) return Fail("export", motion.status());
  if (Status status = WriteMotionFile(*motion, *format, out, *writer, output); !status.ok()) {
    return Fail("export", status);
  }
  std::printf("wrote %u frames of %s to %s (%s)\n", range.size(), args.positional()[1].c_str(),
              out.c_str(), std::string(FormatName(*format)).c_str());
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(export, "export", "write a stored motion to a BVH, glTF, glb, npz or CSV file",
                RunExport);

}  // namespace mocapdb::cli
