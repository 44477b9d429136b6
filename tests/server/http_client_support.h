// A small HTTP client for the server tests, on Boost.Beast, and a raw socket
// for requests no well-behaved client would send.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "server/beast.h"

namespace mocapdb::testing {

struct HttpReply {
  unsigned status = 0;
  std::string content_type;
  std::string body;
  boost::beast::http::response<boost::beast::http::string_body> message;
};

// GET (or `method`) `target` from 127.0.0.1:port on a new connection.
HttpReply HttpGet(uint16_t port, const std::string& target, const std::string& method = "GET");

// How TryHttpGet connects and what it sends as Host.
struct ClientOptions {
  std::string source = "127.0.0.1";  // the client's address (any of 127.0.0.0/8)
  std::string host = "127.0.0.1";
  std::chrono::milliseconds deadline{10'000};  // for connect, write and read together
};
// GET `target` like HttpGet, but never throws: status 0 and `error` saying
// why when the connection is refused, closed or not answered in time.
struct TriedReply {
  unsigned status = 0;
  std::string body;
  std::string error;
};
TriedReply TryHttpGet(uint16_t port, const std::string& target, const ClientOptions& options = {});

// Sends `bytes` as they are, then reads until the server closes the
// connection or `wait` passes; returns what was read. *closed tells which.
std::string RawExchange(uint16_t port, const std::string& bytes, std::chrono::milliseconds wait,
                        bool* closed);

// "%xx" for every byte outside unreserved characters (RFC 3986).
std::string UrlEncode(const std::string& text);

}  // namespace mocapdb::testing
