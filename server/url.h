// The request target of an HTTP request, split into its path and query
// parameters. This is the only URL handling of the server: the path is
// compared with fixed route and asset names and never used to build a file
// name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::server {

struct RequestTarget {
  std::string path;                                         // percent-decoded, e.g. "/api/query"
  std::vector<std::pair<std::string, std::string>> params;  // in order, decoded

  // The value of the last parameter named `name`, or nullopt.
  std::optional<std::string> Param(std::string_view name) const;
};

// Splits "path?a=1&b=x%20y" (origin form, RFC 9112 3.2.1). '+' in the query
// means a space (HTML forms). InvalidArgument for a target that does not start
// with '/', a bad percent escape or a decoded NUL byte.
Result<RequestTarget> ParseTarget(std::string_view target);

}  // namespace mocapdb::server
