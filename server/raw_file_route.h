// GET /db/NAME: the database file itself, with Range support, so that
// `mocapdb serve` is also a host that Database::Open(URL) reads from
// (spec/http.md, spec/remote.md). NAME is the file name of the served
// database; the file opened is always the one the server serves, never one
// the request names.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "server/catalog.h"
#include "server/routes.h"

namespace mocapdb::server {

// The longest range one answer carries (a larger one is 416).
inline constexpr uint64_t kMaxRawRangeBytes = uint64_t{256} << 20;

// Whether `target` is a /db/ route.
bool IsRawFileTarget(std::string_view target);

// The answer to `method` (GET or HEAD) of `target` with the request's Range
// and If-Match headers (empty when absent): 206 with the one range asked
// ("bytes=A-B", "bytes=A-" or "bytes=-N"), 200 with the whole file without a
// Range header (up to kMaxRawRangeBytes), 412 when If-Match names another
// version, 416 for a range outside the file or a list of ranges, 404 for
// another NAME or a database read by URL. The ETag is the file's inode, size
// and modification time, as a static host's is.
Response RawFileRoute(const Catalog& catalog, std::string_view method, std::string_view target,
                      std::string_view range, std::string_view if_match);

}  // namespace mocapdb::server
