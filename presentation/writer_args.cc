#include "presentation/writer_args.h"

namespace mocapdb::cli {

const char kWriterOptionsUsage[] =
    "  --format F          bvh, gltf, glb, npz or csv (default: OUT's extension)\n"
    "  --unit U            the source's length unit: m, cm, mm, in, ft or cmu (CMU's\n"
    "                      inches x 0.45); glTF is written in metres, npz and csv\n"
    "                      in metres when given (default: the source's units)\n"
    "  --scale S           instead of --unit: S metres per source unit\n"
    "                      (glTF without either: the unit is detected from the\n"
    "                      rest pose's height, spec/interchange.md 2)\n"
    "  --positions         npz: also the world joint positions\n"
    "  --csv positions|rotations\n"
    "                      csv: world joint positions (default) or local rotations\n"
    "  --mesh              glTF: a skinned box per bone, for viewers that need a mesh\n";

Result<MotionFileFormat> OutputFormatOf(const Args& args, const std::string& path) {
  if (auto name = args.Value("format")) return ParseFormatName(*name);
  return FormatOfPath(path);
}

namespace {

// Each option that only one kind of file takes, and that kind.
Status CheckOptionsApply(const Args& args, MotionFileFormat format) {
  const bool gltf = format == MotionFileFormat::kGltf || format == MotionFileFormat::kGlb;
  if (args.Has("mesh") && !gltf) return Status::InvalidArgument("--mesh is for gltf and glb");
  if (args.Has("positions") && format != MotionFileFormat::kNpz) {
    return Status::InvalidArgument("--positions is for npz (csv has --csv positions)");
  }
  if (args.Has("csv") && format != MotionFileFormat::kCsv) {
    return Status::InvalidArgument("--csv is for csv");
  }
  if ((args.Has("unit") || args.Has("scale")) && format == MotionFileFormat::kBvh) {
    return Status::InvalidArgument(
        "--unit and --scale are for gltf, glb, npz and csv (BVH keeps the source's units)");
  }
  return Status::Ok();
}

}  // namespace

Result<MotionFileOptions> WriterOptionsOf(const Args& args, MotionFileFormat format) {
  MOCAPDB_RETURN_IF_ERROR(CheckOptionsApply(args, format));
  MotionFileOptions options;
  if (auto unit = args.Value("unit")) options.unit = *unit;
  if (auto scale = args.Value("scale")) {
    MOCAPDB_ASSIGN_OR_RETURN(options.scale, ParseDouble(*scale, "--scale"));
    if (!(options.scale > 0.0)) {
      return Status::InvalidArgument("--scale must be a positive number of metres per unit");
    }
  }
  if (auto csv = args.Value("csv")) {
    if (*csv == "positions") {
      options.csv = CsvContent::kPositions;
    } else if (*csv == "rotations") {
      options.csv = CsvContent::kRotations;
    } else {
      return Status::InvalidArgument("--csv " + *csv + ": expected positions or rotations");
    }
  }
  options.positions = args.Has("positions");
  options.mesh = args.Has("mesh");
  return options;
}

}  // namespace mocapdb::cli
