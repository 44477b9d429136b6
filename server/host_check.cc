#include "server/host_check.h"

#include <string>

#include "server/beast.h"

namespace mocapdb::server {

bool IsLoopbackAddress(std::string_view bind) {
  boost::system::error_code ec;
  const boost::asio::ip::address address = boost::asio::ip::make_address(std::string(bind), ec);
  return !ec && address.is_loopback();
}

namespace {

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

}  // namespace

bool LoopbackHostAllowed(std::string_view host, bool present, std::string_view bind,
                         uint16_t port) {
  if (!present) return true;
  std::string_view name = host;
  // The port follows the last ':' outside an IPv6 literal's brackets.
  const size_t colon = host.rfind(':');
  const size_t bracket = host.rfind(']');
  if (colon != std::string_view::npos && (bracket == std::string_view::npos || colon > bracket)) {
    if (host.substr(colon + 1) != std::to_string(port)) return false;
    name = host.substr(0, colon);
  }
  if (name == "127.0.0.1" || name == "[::1]" || EqualsIgnoringCase(name, "localhost")) return true;
  // An IPv6 address stands in brackets in a Host.
  if (name.size() >= 2 && name.front() == '[' && name.back() == ']') {
    return name.substr(1, name.size() - 2) == bind;
  }
  return name == bind;
}

}  // namespace mocapdb::server
