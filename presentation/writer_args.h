// The writer options that export, convert and synthesize share
// (spec/interchange.md): the format (--format or the extension), the unit rule
// (--unit, --scale), --positions (npz), --csv positions|rotations, --mesh (glTF).
#pragma once

#include <set>
#include <string>

#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"
#include "presentation/args.h"

namespace mocapdb::cli {

inline const std::set<std::string> kWriterFlags = {"positions", "mesh"};
inline const std::set<std::string> kWriterOptions = {"format", "unit", "scale", "csv"};

// The lines of usage text describing the options above.
extern const char kWriterOptionsUsage[];

// --format when given, else the format of `path`'s extension; the error lists
// the formats (a usage error for the caller: exit 2).
Result<MotionFileFormat> OutputFormatOf(const Args& args, const std::string& path);

// The writer options given in `args`, checked against the format they are
// for (--mesh with csv, --unit with bvh, ...: errors are usage errors).
Result<MotionFileOptions> WriterOptionsOf(const Args& args, MotionFileFormat format);

}  // namespace mocapdb::cli
