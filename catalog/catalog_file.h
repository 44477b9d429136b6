// Reading a catalog file (spec/catalog.md section 1) into its entries: the
// text is checked line by line, nothing is opened here.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/catalog.h"
#include "mocapdb/status.h"

namespace mocapdb {

inline constexpr size_t kMaxCatalogEntries = 65536;
inline constexpr size_t kMaxCatalogBytes = size_t{1} << 20;
inline constexpr size_t kMaxCatalogLineBytes = 4096;

// The entries of the catalog text `text` read from `path`, relative locations
// resolved against the folder of `path`. InvalidArgument "PATH:LINE: ..." for
// a bad header, an overlong line or a location listed twice (naming both
// lines), "PATH: lists no database" for none.
Result<std::vector<CatalogEntry>> ParseCatalogText(std::string_view text, const std::string& path);

// The file at `path` read and parsed (its size checked before it is read).
Result<std::vector<CatalogEntry>> ReadCatalogFile(const std::string& path);

// True for an http:// or https:// location.
bool IsUrl(std::string_view location);

}  // namespace mocapdb
