// /api/export (spec/http.md): what the page shows, a stored motion or a
// synthesized result, or frames [start, end) of it, as a file to download.
// The writer is chosen by `format` (bvh, glb, npz, csv: the one-file formats of
// mocapdb/motion_files.h), with `unit` for glb, npz and csv as `mocapdb export --unit`.
#include <string>

#include "mocapdb/motion_files.h"
#include "presentation/args.h"
#include "server/route_handlers.h"

namespace mocapdb::server::internal {
namespace {

struct Writer {
  MotionFileFormat format;
  MotionFileOptions options;
};

constexpr MotionFileFormat kServed[] = {MotionFileFormat::kBvh, MotionFileFormat::kGlb,
                                        MotionFileFormat::kNpz, MotionFileFormat::kCsv};

Result<Writer> FindWriter(const RequestTarget& target) {
  const std::string format = target.Param("format").value_or("bvh");
  std::string known;
  for (MotionFileFormat served : kServed) {
    if (format == FormatName(served)) {
      Writer writer{served, {}};
      if (auto unit = target.Param("unit")) writer.options.unit = *unit;
      return writer;
    }
    known += (known.empty() ? "" : ", ") + std::string(FormatName(served));
  }
  return Status::InvalidArgument("format '" + format + "': expected one of " + known);
}

// Frames [start, end) of `frame_count` (default: all) of `name`.
Result<FrameRange> ExportedFrames(const RequestTarget& target, uint32_t frame_count,
                                  const std::string& name) {
  FrameRange range{0, frame_count};
  if (auto start = target.Param("start")) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t value, cli::ParseUnsigned(*start, "start"));
    range.begin = static_cast<uint32_t>(std::min<uint64_t>(value, UINT32_MAX));
  }
  if (auto end = target.Param("end")) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t value, cli::ParseUnsigned(*end, "end"));
    range.end = static_cast<uint32_t>(std::min<uint64_t>(value, UINT32_MAX));
  }
  if (range.begin >= range.end || range.end > frame_count) {
    return Status::InvalidArgument("frames " + std::to_string(range.begin) + ":" +
                                   std::to_string(range.end) + " of " + name + ": it has " +
                                   std::to_string(frame_count) + " frames");
  }
  return range;
}

// A download name from a key that may hold any character.
std::string FileName(const std::string& name, std::string_view extension) {
  std::string safe;
  for (char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.';
    safe += plain ? c : '_';
  }
  if (safe.ends_with(extension)) safe.resize(safe.size() - extension.size());
  return safe + std::string(extension);
}

Response Download(const Writer& writer, const Motion& motion, FrameRange range,
                  const std::string& name) {
  // A copy only for a part of the motion: a whole one (every stored motion, read already as
  // its range) is encoded as it is.
  const bool whole = range.begin == 0 && range.end == motion.frame_count;
  const Motion part = whole ? Motion{} : motion.Slice(range);
  MotionFileOptions options = writer.options;
  options.source = name;
  auto bytes = EncodeMotionFile(whole ? motion : part, writer.format, options, name);
  if (!bytes.ok()) return ErrorResponse(bytes.status());
  Response response;
  response.body = std::move(*bytes);
  response.content_type =
      writer.format == MotionFileFormat::kCsv ? "text/csv" : "application/octet-stream";
  response.headers.emplace_back(
      "Content-Disposition",
      "attachment; filename=\"" + FileName(name, FormatExtension(writer.format)) + "\"");
  return response;
}

}  // namespace

Response Export(const Catalog& catalog, const RequestTarget& target) {
  auto writer = FindWriter(target);
  if (!writer.ok()) return ErrorResponse(writer.status());
  const std::optional<std::string> key = target.Param("key");
  const std::optional<std::string> result_name = target.Param("result");
  if (key.has_value() == result_name.has_value()) {
    return ErrorResponse(Status::InvalidArgument("give 'key' or 'result' (one of them)"));
  }
  if (result_name) {
    const SynthesizedResult* result = catalog.FindResult(*result_name);
    if (result == nullptr)
      return ErrorResponse(Status::NotFound("no result '" + *result_name + "' is served"));
    auto range = ExportedFrames(target, result->motion.frame_count, result->name);
    if (!range.ok()) return ErrorResponse(range.status());
    return Download(*writer, result->motion, *range, result->name);
  }
  auto motion = catalog.db().Find(*key);
  if (!motion.ok()) return ErrorResponse(motion.status());
  auto range = ExportedFrames(target, motion->frame_count(), *key);
  if (!range.ok()) return ErrorResponse(range.status());
  auto frames = catalog.db().ReadMotion(*motion, *range);
  if (!frames.ok()) return ErrorResponse(frames.status());
  return Download(*writer, *frames, {0, frames->frame_count}, *key);
}

}  // namespace mocapdb::server::internal
