// The routes of `mocapdb serve` (spec/http.md): a request line in, a whole
// response out. No socket here, so that every route can be exercised directly
// and the HTTP layer (http_server.h) stays a transport.
//
// A request path is only ever compared with the fixed route names below and
// the fixed table of page assets (assets.h); it never reaches the file system.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/catalog.h"
#include "server/limits.h"

namespace mocapdb::server {

struct Response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // beyond the defaults
};

// Answers one GET or HEAD request for `target` (origin form, as received).
// API routes first bring `catalog` to the latest committed state. Errors are
// JSON {"error": message} with 400 (bad parameter or query), 404 (no such
// route, asset or motion), 405 (another method) or 500 (damaged data, naming
// the structure; other motions are unaffected).
Response Route(Catalog& catalog, const ServerLimits& limits, std::string_view method,
               std::string_view target);

}  // namespace mocapdb::server
