#include "engine/motion_warnings.h"

#include <cstdint>
#include <cstring>

#include "format/file_format.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

void AppendU32(std::vector<std::byte>* out, uint32_t value) {
  const size_t at = out->size();
  out->resize(at + sizeof value);
  std::memcpy(out->data() + at, &value, sizeof value);
}

void AppendText(std::vector<std::byte>* out, const std::string& text) {
  AppendU32(out, static_cast<uint32_t>(text.size()));
  const size_t at = out->size();
  out->resize(at + text.size());
  std::memcpy(out->data() + at, text.data(), text.size());
}

std::string Bounded(const std::string& warning) {
  if (warning.size() <= ff::kMaxWarningLength) return warning;
  return warning.substr(0, ff::kMaxWarningLength - 3) + "...";
}

}  // namespace

std::vector<std::byte> EncodeWarnings(std::span<const std::string> warnings) {
  std::vector<std::byte> out;
  if (warnings.empty()) return out;
  const size_t kept =
      warnings.size() <= ff::kMaxStoredWarnings ? warnings.size() : ff::kMaxStoredWarnings - 1;
  const bool cut = kept < warnings.size();
  AppendU32(&out, static_cast<uint32_t>(kept + (cut ? 1 : 0)));
  for (size_t i = 0; i < kept; ++i) AppendText(&out, Bounded(warnings[i]));
  if (cut) {
    AppendText(&out,
               "... and " + std::to_string(warnings.size() - kept) + " more warnings (not stored)");
  }
  return out;
}

Result<std::vector<std::string>> DecodeWarnings(const MotionAccess& motion) {
  std::vector<std::string> warnings;
  if ((motion.entry.flags & ff::kFlagWarnings) == 0) return warnings;
  const uint64_t begin = uint64_t{motion.entry.key_offset} + motion.entry.key_length;
  // CheckEntry: begin <= end; a lossy record ends the region.
  const uint64_t end = motion.entry.table_offset - LossyRecordBytes(motion.entry);
  uint64_t at = begin;
  auto fail = [&](const std::string& what) {
    return Status::Corruption(motion.Where(motion.entry.extent_offset + at, "warnings record") +
                              what);
  };
  auto read_u32 = [&](uint32_t* value) {
    if (end - at < sizeof *value) return false;
    std::memcpy(value, motion.extent + at, sizeof *value);
    at += sizeof *value;
    return true;
  };
  uint32_t count = 0;
  if (!read_u32(&count)) return fail("truncated count");
  if (count > ff::kMaxStoredWarnings) return fail("more than 64 warnings");
  warnings.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t length = 0;
    if (!read_u32(&length)) return fail("truncated warning length");
    if (length > ff::kMaxWarningLength || length > end - at)
      return fail("warning outside its region");
    warnings.emplace_back(reinterpret_cast<const char*>(motion.extent + at), length);
    at += length;
  }
  return warnings;
}

}  // namespace mocapdb::internal
