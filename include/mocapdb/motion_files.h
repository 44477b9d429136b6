// Motion files in and out by format (spec/interchange.md): BVH, glTF 2.0
// (.gltf + .bin, .glb), npz (numpy) and CSV out; the readers chosen by
// extension in. The format is named or taken from a path's extension; every
// file is written by the output-file rules of output_file.h.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/output_file.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class MotionFileFormat : uint8_t { kBvh, kGltf, kGlb, kNpz, kCsv };

std::string_view FormatName(MotionFileFormat format);       // "bvh", "gltf", ...
std::string_view FormatExtension(MotionFileFormat format);  // ".bvh", ".gltf", ...
// "bvh, gltf, glb, npz, csv": for usage messages.
std::string_view FormatList();
// The format named `name` (case-insensitive), or InvalidArgument listing the formats.
Result<MotionFileFormat> ParseFormatName(std::string_view name);
// The format of `path`'s extension (case-insensitive), or InvalidArgument
// naming the path and listing the formats.
Result<MotionFileFormat> FormatOfPath(const std::string& path);

enum class CsvContent : uint8_t { kPositions, kRotations };

struct MotionFileOptions {
  std::string source;  // the source key, written into glTF's extras
  // The unit rule of spec/interchange.md section 2: `scale` (metres per unit,
  // > 0) or `unit` (m, cm, mm, in, ft, cmu); neither: detected for glTF, the
  // source's units for npz and CSV. Not allowed for BVH (always source units).
  double scale = 0.0;
  std::string unit;
  bool positions = false;  // npz: also the world joint positions
  CsvContent csv = CsvContent::kPositions;
  bool mesh = false;  // glTF: a skinned box per bone
};

// The files a write of `format` to `path` creates or replaces: `path`, and for
// .gltf also its .bin beside it.
std::vector<std::string> OutputPathsOf(MotionFileFormat format, const std::string& path);

// The bytes of `motion` in a one-file format (bvh, glb, npz, csv), as
// WriteMotionFile would write them; InvalidArgument for .gltf (two files) and for
// the unit errors below. `name` names the motion in messages.
Result<std::string> EncodeMotionFile(const Motion& motion, MotionFileFormat format,
                                     const MotionFileOptions& options, const std::string& name);

// Writes all frames of `motion` to `path` in `format`. InvalidArgument for a
// unit that is unknown, undetectable (glTF) or given for BVH; the output-file
// errors of output_file.h otherwise. Nothing is written on any error.
Status WriteMotionFile(const Motion& motion, MotionFileFormat format, const std::string& path,
                       const MotionFileOptions& options, const OutputFileOptions& output);

// One motion read from a file: `name` is empty for a file's only motion, the
// animation's name when a file holds several.
struct LoadedMotion {
  std::string name;
  Motion motion;
  std::vector<std::string> warnings;
};

// The extensions ReadMotionFile reads, lower case with the dot.
std::span<const std::string_view> InputExtensions();
// Reads every motion of the file at `path`, the reader chosen by its extension;
// InvalidArgument naming the path for an extension no reader takes.
Result<std::vector<LoadedMotion>> ReadMotionFile(const std::string& path);

}  // namespace mocapdb
