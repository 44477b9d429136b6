// The Host header rule against DNS rebinding (spec/http.md, "Security").
//
// Without authentication, a page whose name an attacker rebinds to 127.0.0.1
// could read the API from a user's browser: its requests carry the
// attacker's name in Host. A server bound to a loopback address therefore
// answers only requests naming the loopback by literal address or as
// localhost; a server bound elsewhere is reachable under any name anyway.
#pragma once

#include <cstdint>
#include <string_view>

namespace mocapdb::server {

// Whether `bind` (an IP address as ServerOptions gives it) is a loopback one.
bool IsLoopbackAddress(std::string_view bind);

// Whether a server bound to loopback address `bind` on `port` answers a
// request whose Host header is `host` (absent: empty with `present` false).
// Allowed: 127.0.0.1, localhost (any case), [::1] and `bind` itself, each
// with `:port` or without a port; a request without Host (HTTP/1.0) too.
bool LoopbackHostAllowed(std::string_view host, bool present, std::string_view bind, uint16_t port);

}  // namespace mocapdb::server
