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
// route, asset or motion), 405 (another method), 422 (a query over the
// server's time or memory budget), 503 (busy) or 500 (damaged data, naming
// the structure; other motions are unaffected). While the database shows an
// older state than its file may hold, every API response carries the header
// X-Mocapdb-Rejected-Newer-State.
Response Route(Catalog& catalog, const ServerLimits& limits, std::string_view method,
               std::string_view target);

// Whether `target` names a route that evaluates a query or searches
// (/api/query, /api/select, /api/match, /api/features): the server runs
// those on its workers (route_workers.h), never on the I/O thread.
bool RunsOnWorker(std::string_view target);

}  // namespace mocapdb::server
