// The format table, the writer chosen by format, and the reader chosen by
// extension (include/mocapdb/motion_files.h).
#include "mocapdb/motion_files.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "interchange/csv_writer.h"
#include "interchange/gltf_writer.h"
#include "interchange/npz_writer.h"
#include "interchange/units.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"

namespace mocapdb {
namespace {

struct FormatEntry {
  MotionFileFormat format;
  std::string_view name;
  std::string_view extension;
};

constexpr std::array<FormatEntry, 5> kFormats = {{{MotionFileFormat::kBvh, "bvh", ".bvh"},
                                                  {MotionFileFormat::kGltf, "gltf", ".gltf"},
                                                  {MotionFileFormat::kGlb, "glb", ".glb"},
                                                  {MotionFileFormat::kNpz, "npz", ".npz"},
                                                  {MotionFileFormat::kCsv, "csv", ".csv"}}};

std::string Lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The .bin beside a .gltf: the same name with the extension replaced.
std::string BinPathOf(const std::string& gltf_path) {
  return std::filesystem::path(gltf_path).replace_extension(".bin").string();
}

Status WriteGltfPair(const Motion& motion, const std::string& path,
                     const MotionFileOptions& options, const interchange::AppliedUnit& unit,
                     const OutputFileOptions& output) {
  const std::string bin_path = BinPathOf(path);
  // Both checked before either is written; the .bin first, so that the .gltf
  // never names a missing buffer.
  for (const std::string& target : {path, bin_path}) {
    MOCAPDB_RETURN_IF_ERROR(CheckOutputPath(target, output).status());
  }
  MOCAPDB_ASSIGN_OR_RETURN(
      interchange::GltfDocument document,
      interchange::EncodeGltf(motion, options, unit,
                              std::filesystem::path(bin_path).filename().string()));
  MOCAPDB_RETURN_IF_ERROR(WriteOutputFile(bin_path, document.bin, output));
  return WriteOutputFile(path, document.json, output);
}

}  // namespace

std::string_view FormatName(MotionFileFormat format) {
  return kFormats[static_cast<size_t>(format)].name;
}
std::string_view FormatExtension(MotionFileFormat format) {
  return kFormats[static_cast<size_t>(format)].extension;
}
std::string_view FormatList() { return "bvh, gltf, glb, npz, csv"; }

Result<MotionFileFormat> ParseFormatName(std::string_view name) {
  const std::string lower = Lower(name);
  for (const FormatEntry& entry : kFormats) {
    if (entry.name == lower) return entry.format;
  }
  return Status::InvalidArgument("unknown format '" + std::string(name) + "'; the formats are " +
                                 std::string(FormatList()));
}

Result<MotionFileFormat> FormatOfPath(const std::string& path) {
  const std::string extension = Lower(std::filesystem::path(path).extension().string());
  for (const FormatEntry& entry : kFormats) {
    if (entry.extension == extension) return entry.format;
  }
  return Status::InvalidArgument(
      path + ": cannot tell the format from the extension '" + extension +
      "'; name the file .bvh, .gltf, .glb, .npz or .csv, or give --format (" +
      std::string(FormatList()) + ")");
}

std::vector<std::string> OutputPathsOf(MotionFileFormat format, const std::string& path) {
  if (format == MotionFileFormat::kGltf) return {path, BinPathOf(path)};
  return {path};
}

Result<std::string> EncodeMotionFile(const Motion& motion, MotionFileFormat format,
                                     const MotionFileOptions& options, const std::string& name) {
  MOCAPDB_ASSIGN_OR_RETURN(interchange::AppliedUnit unit,
                           interchange::ResolveUnit(motion, format, options, name));
  std::string bytes;
  switch (format) {
    case MotionFileFormat::kBvh:
      MOCAPDB_RETURN_IF_ERROR(WriteBvh(motion, {0, motion.frame_count}, &bytes));
      return bytes;
    case MotionFileFormat::kGltf:
      return Status::InvalidArgument(name + ": .gltf is two files (.gltf and .bin); use glb");
    case MotionFileFormat::kGlb: {
      MOCAPDB_ASSIGN_OR_RETURN(interchange::GltfDocument document,
                               interchange::EncodeGltf(motion, options, unit, ""));
      return interchange::PackGlb(document);
    }
    case MotionFileFormat::kNpz:
      return interchange::EncodeNpz(motion, options, unit);
    case MotionFileFormat::kCsv:
      return interchange::EncodeCsv(motion, options, unit);
  }
  return Status::InvalidArgument("unknown output format");
}

Status WriteMotionFile(const Motion& motion, MotionFileFormat format, const std::string& path,
                       const MotionFileOptions& options, const OutputFileOptions& output) {
  MOCAPDB_ASSIGN_OR_RETURN(interchange::AppliedUnit unit,
                           interchange::ResolveUnit(motion, format, options, path));
  if (format == MotionFileFormat::kBvh) return WriteBvhFile(motion, path, output);
  if (format == MotionFileFormat::kGltf) {
    return WriteGltfPair(motion, path, options, unit, output);
  }
  MOCAPDB_RETURN_IF_ERROR(CheckOutputPath(path, output).status());
  MOCAPDB_ASSIGN_OR_RETURN(std::string bytes, EncodeMotionFile(motion, format, options, path));
  return WriteOutputFile(path, bytes, output);
}

std::span<const std::string_view> InputExtensions() {
  // The one list of readable extensions; the Assimp formats join it (and the
  // switch below) where the import library is linked.
  static constexpr std::string_view kExtensions[] = {".bvh"};
  return kExtensions;
}

Result<std::vector<LoadedMotion>> ReadMotionFile(const std::string& path) {
  const std::string extension = Lower(std::filesystem::path(path).extension().string());
  if (extension == ".bvh") {
    MOCAPDB_ASSIGN_OR_RETURN(BvhDocument document, ReadBvhFile(path));
    std::vector<LoadedMotion> motions;
    motions.push_back({"", std::move(document.motion), std::move(document.warnings)});
    return motions;
  }
  std::string readable;
  for (std::string_view known : InputExtensions()) {
    readable += (readable.empty() ? "" : ", ") + std::string(known);
  }
  return Status::InvalidArgument(path + ": no reader for the extension '" + extension +
                                 "' (readable: " + readable + ")");
}

}  // namespace mocapdb
