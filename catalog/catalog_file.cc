#include "catalog/catalog_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "base/input_file.h"

namespace mocapdb {
namespace {

std::string_view Trimmed(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const size_t last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::string Where(const std::string& path, uint32_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

// A relative path is relative to the catalog's folder, not to the reader's
// working directory, so a catalog and its shards move together.
std::string Resolved(std::string_view location, const std::string& catalog_path) {
  if (IsUrl(location) || location.front() == '/') return std::string(location);
  const std::filesystem::path folder = std::filesystem::path(catalog_path).parent_path();
  return (folder / std::filesystem::path(location)).lexically_normal().string();
}

}  // namespace

bool IsUrl(std::string_view location) {
  return location.starts_with("http://") || location.starts_with("https://");
}

Result<std::vector<CatalogEntry>> ParseCatalogText(std::string_view text, const std::string& path) {
  std::vector<CatalogEntry> entries;
  std::map<std::string, uint32_t> line_of_location;
  uint32_t line = 0;
  while (!text.empty()) {
    ++line;
    const size_t end = text.find('\n');
    std::string_view row = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    if (row.ends_with('\r')) row.remove_suffix(1);
    if (row.size() > kMaxCatalogLineBytes && line > 1) {
      return Status::InvalidArgument(Where(path, line) + "line longer than " +
                                     std::to_string(kMaxCatalogLineBytes) + " bytes");
    }
    if (line == 1) {
      if (row == kCatalogHeader) continue;
      if (row.starts_with(kCatalogMagic) && row.size() > kCatalogMagic.size() &&
          row[kCatalogMagic.size()] == ' ' && row.size() <= kMaxCatalogLineBytes) {
        return Status::InvalidArgument(Where(path, line) + "unsupported catalog version '" +
                                       std::string(row.substr(kCatalogMagic.size() + 1)) +
                                       "' (this reader knows 1)");
      }
      return Status::InvalidArgument(Where(path, line) + "not a catalog: expected '" +
                                     std::string(kCatalogHeader) + "'");
    }
    const std::string_view location = Trimmed(row);
    if (location.empty() || location.front() == '#') continue;
    if (entries.size() == kMaxCatalogEntries) {
      return Status::InvalidArgument(Where(path, line) + "more than " +
                                     std::to_string(kMaxCatalogEntries) + " entries");
    }
    CatalogEntry entry{std::string(location), Resolved(location, path), line};
    const auto [previous, inserted] = line_of_location.emplace(entry.resolved, line);
    if (!inserted) {
      return Status::InvalidArgument(Where(path, line) + "'" + entry.location +
                                     "' is listed twice (also on line " +
                                     std::to_string(previous->second) + ")");
    }
    entries.push_back(std::move(entry));
  }
  if (line == 0) return Status::InvalidArgument(path + ": empty file, not a catalog");
  if (entries.empty()) return Status::InvalidArgument(path + ": lists no database");
  return entries;
}

Result<std::vector<CatalogEntry>> ReadCatalogFile(const std::string& path) {
  // A database (or any large file) given as a catalog is named as what it is not.
  if (!IsCatalogFile(path)) {
    return Status::InvalidArgument(path + ":1: not a catalog: expected '" +
                                   std::string(kCatalogHeader) + "'");
  }
  // Regular files only, at most kMaxCatalogBytes (base/input_file.h).
  MOCAPDB_ASSIGN_OR_RETURN(std::string text, ReadInputFile(path, kMaxCatalogBytes));
  return ParseCatalogText(text, path);
}

bool IsCatalogFile(const std::string& path) {
  if (IsUrl(path)) return false;
  // O_NONBLOCK and a regular file only: a FIFO, a socket or a device is no
  // catalog, and probing one must not wait for a writer (Database::Open then
  // refuses it by name).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st;
  char head[kCatalogMagic.size()];
  const bool is_catalog = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
                          ::pread(fd, head, sizeof head, 0) == static_cast<ssize_t>(sizeof head) &&
                          std::string_view(head, sizeof head) == kCatalogMagic;
  ::close(fd);
  return is_catalog;
}

}  // namespace mocapdb
