#include "server/http_server.h"

#include <csignal>
#include <iterator>
#include <optional>

#include "presentation/json.h"
#include "server/beast.h"
#include "server/routes.h"

namespace mocapdb::server {

namespace beast = boost::beast;
namespace http = boost::beast::http;
namespace net = boost::asio;
using tcp = boost::asio::ip::tcp;

struct HttpServer::Impl {
  Impl(Catalog* catalog, const ServerOptions& options) : catalog(catalog), limits(options.limits) {}
  void Accept();

  // Declared before io: sessions still pending when the server is destroyed
  // are destroyed with io and count themselves out of `connections`.
  Catalog* catalog;
  ServerLimits limits;
  size_t connections = 0;
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::signal_set signals{io};
};

namespace {

// One connection: read a request under the limits, route it, write the
// response, and again while the client keeps the connection alive.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, HttpServer::Impl* server)
      : stream_(std::move(socket)),
        server_(server),
        // Larger than the header limit, so that the parser's limit, with its
        // clear error, is reached before the buffer's.
        buffer_(2 * server->limits.max_header_bytes + server->limits.max_body_bytes) {
    ++server_->connections;
  }
  ~Session() { --server_->connections; }

  void ReadRequest() {
    const ServerLimits& limits = server_->limits;
    parser_.emplace();
    parser_->header_limit(static_cast<uint32_t>(limits.max_header_bytes));
    parser_->body_limit(limits.max_body_bytes);
    stream_.expires_after(limits.read_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&Session::OnRead, shared_from_this()));
  }

 private:
  void OnRead(beast::error_code ec, size_t) {
    // The client went away or was too slow (the stream is closed already).
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted) {
      return Close();
    }
    if (ec == http::error::header_limit || ec == http::error::buffer_overflow) {
      return ReplyAndClose(431, "the request header is larger than " +
                                    std::to_string(server_->limits.max_header_bytes) + " bytes");
    }
    if (ec == http::error::body_limit) {
      return ReplyAndClose(413, "the request body is larger than " +
                                    std::to_string(server_->limits.max_body_bytes) + " bytes");
    }
    if (ec) return ReplyAndClose(400, "malformed request: " + ec.message());

    const http::request<http::string_body>& request = parser_->get();
    if (static_cast<size_t>(std::distance(request.begin(), request.end())) >
        server_->limits.max_header_fields) {
      return ReplyAndClose(431, "the request has more than " +
                                    std::to_string(server_->limits.max_header_fields) +
                                    " header fields");
    }
    const beast::string_view method = request.method_string();
    const beast::string_view target = request.target();
    Response routed =
        Route(*server_->catalog, server_->limits, std::string_view(method.data(), method.size()),
              std::string_view(target.data(), target.size()));
    Write(std::move(routed), request.version(), request.keep_alive(),
          request.method() == http::verb::head);
  }

  void ReplyAndClose(unsigned status, const std::string& message) {
    Response response;
    response.status = status;
    cli::JsonWriter json;
    json.BeginObject();
    json.Key("error");
    json.String(message);
    json.EndObject();
    response.body = json.Take();
    Write(std::move(response), 11, false, false);
  }

  void Write(Response routed, unsigned version, bool keep_alive, bool head) {
    response_.emplace(static_cast<http::status>(routed.status), version);
    http::response<http::string_body>& response = *response_;
    response.set(http::field::server, "mocapdb");
    response.set(http::field::content_type, routed.content_type);
    response.set(http::field::cache_control, "no-store");
    response.set("X-Content-Type-Options", "nosniff");
    response.set("Content-Security-Policy", "default-src 'self'");
    for (const auto& [name, value] : routed.headers) response.set(name, value);
    response.keep_alive(keep_alive);
    if (head) {
      response.content_length(routed.body.size());
    } else {
      response.body() = std::move(routed.body);
      response.prepare_payload();
    }
    stream_.expires_after(server_->limits.write_timeout);
    http::async_write(stream_, response,
                      beast::bind_front_handler(&Session::OnWrite, shared_from_this()));
  }

  void OnWrite(beast::error_code ec, size_t) {
    if (ec) return Close();
    if (!response_->keep_alive()) return Close();
    response_.reset();
    ReadRequest();
  }

  void Close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.close();
  }

  beast::tcp_stream stream_;
  HttpServer::Impl* server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> response_;
};

}  // namespace

void HttpServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      if (connections < limits.max_connections) {
        std::make_shared<Session>(std::move(socket), this)->ReadRequest();
      } else {
        beast::error_code ignored;
        socket.close(ignored);  // over the limit: the client may retry
      }
    }
    Accept();
  });
}

Result<std::unique_ptr<HttpServer>> HttpServer::Listen(Catalog* catalog,
                                                       const ServerOptions& options) {
  auto impl = std::make_unique<Impl>(catalog, options);
  beast::error_code ec;
  const net::ip::address address = net::ip::make_address(options.bind, ec);
  if (ec) return Status::InvalidArgument("'" + options.bind + "' is not an IP address");
  const tcp::endpoint endpoint(address, options.port);
  const std::string where = options.bind + ":" + std::to_string(options.port);
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return Status::IOError("cannot listen on " + where + ": " + ec.message());
  if (options.stop_on_signals) {
    impl->signals.add(SIGINT);
    impl->signals.add(SIGTERM);
    Impl* raw = impl.get();
    impl->signals.async_wait([raw](beast::error_code error, int) {
      if (!error) raw->io.stop();
    });
  }
  return std::unique_ptr<HttpServer>(new HttpServer(std::move(impl)));
}

HttpServer::HttpServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HttpServer::~HttpServer() = default;

uint16_t HttpServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void HttpServer::Run() {
  impl_->Accept();
  impl_->io.run();
}

void HttpServer::Stop() {
  net::post(impl_->io, [impl = impl_.get()] { impl->io.stop(); });
}

}  // namespace mocapdb::server
