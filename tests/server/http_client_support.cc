#include "tests/server/http_client_support.h"

#include <cctype>

namespace mocapdb::testing {

namespace beast = boost::beast;
namespace http = boost::beast::http;
namespace net = boost::asio;
using tcp = boost::asio::ip::tcp;

HttpReply HttpGet(uint16_t port, const std::string& target, const std::string& method) {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request(http::string_to_verb(method), target, 11);
  request.set(http::field::host, "127.0.0.1");
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  parser.skip(method == "HEAD");
  http::read(stream, buffer, parser);
  HttpReply reply;
  reply.message = parser.release();
  reply.status = reply.message.result_int();
  reply.content_type = std::string(reply.message[http::field::content_type]);
  reply.body = reply.message.body();
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return reply;
}

TriedReply TryHttpGet(uint16_t port, const std::string& target, const ClientOptions& options) {
  TriedReply reply;
  net::io_context io;
  beast::tcp_stream stream(io);
  beast::error_code ec;
  stream.socket().open(tcp::v4(), ec);
  if (!ec) stream.socket().bind(tcp::endpoint(net::ip::make_address(options.source), 0), ec);
  if (ec) {
    reply.error = "bind " + options.source + ": " + ec.message();
    return reply;
  }
  http::request<http::empty_body> request(http::verb::get, target, 11);
  request.set(http::field::host, options.host);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  // One deadline over the exchange; any failure ends it with its error.
  stream.expires_after(options.deadline);
  stream.async_connect(
      tcp::endpoint(net::ip::make_address("127.0.0.1"), port), [&](beast::error_code error) {
        if (error) {
          reply.error = "connect: " + error.message();
          return;
        }
        http::async_write(stream, request, [&](beast::error_code error, size_t) {
          if (error) {
            reply.error = "write: " + error.message();
            return;
          }
          http::async_read(stream, buffer, parser, [&](beast::error_code error, size_t) {
            if (error) {
              reply.error = "read: " + error.message();
              return;
            }
            reply.status = parser.get().result_int();
            reply.body = parser.get().body();
          });
        });
      });
  io.run();
  return reply;
}

std::string RawExchange(uint16_t port, const std::string& bytes, std::chrono::milliseconds wait,
                        bool* closed) {
  net::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  beast::error_code ec;
  net::write(socket, net::buffer(bytes), ec);
  std::string received;
  char chunk[4096];
  *closed = false;
  // Reads with a deadline: the io_context runs until the read completes or
  // the timer cancels it.
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (!*closed && std::chrono::steady_clock::now() < deadline) {
    net::steady_timer timer(io, deadline);
    bool done = false;
    size_t got = 0;
    socket.async_read_some(net::buffer(chunk), [&](beast::error_code error, size_t n) {
      done = true;
      got = n;
      ec = error;
      timer.cancel();
    });
    timer.async_wait([&](beast::error_code error) {
      if (!error) socket.cancel();
    });
    io.restart();
    io.run();
    received.append(chunk, got);
    if (done && ec && ec != net::error::operation_aborted) *closed = true;
  }
  return received;
}

std::string UrlEncode(const std::string& text) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

}  // namespace mocapdb::testing
