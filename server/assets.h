// The page's own files, embedded in the binary at build time
// (cmake/EmbedAssets.cmake generates the table from web/ and Debian's
// libjs-three). The table is fixed: a request path selects an entry by exact
// comparison, so no request can name any other file.
#pragma once

#include <span>
#include <string_view>

namespace mocapdb::server {

struct Asset {
  std::string_view path;          // the URL path, e.g. "/app.js"
  std::string_view content_type;  // e.g. "text/javascript; charset=utf-8"
  std::string_view bytes;
};

std::span<const Asset> Assets();
// The asset served at exactly `path`, or nullptr.
const Asset* FindAsset(std::string_view path);

}  // namespace mocapdb::server
