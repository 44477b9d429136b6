#include "server/http_server.h"

#include <csignal>
#include <iterator>
#include <optional>

#include "presentation/json.h"
#include "server/beast.h"
#include "server/connection_registry.h"
#include "server/host_check.h"
#include "server/raw_file_route.h"
#include "server/route_handlers.h"
#include "server/route_workers.h"
#include "server/routes.h"

namespace mocapdb::server {

namespace beast = boost::beast;
namespace http = boost::beast::http;
namespace net = boost::asio;
using tcp = boost::asio::ip::tcp;

struct HttpServer::Impl {
  Impl(Catalog* catalog, const ServerOptions& options)
      : catalog(catalog),
        limits(options.limits),
        bind(options.bind),
        loopback_only(IsLoopbackAddress(options.bind)),
        registry(options.limits) {}
  void Accept();

  // Declared before io: sessions still pending when the server is destroyed
  // are destroyed with io and take themselves out of `registry`.
  Catalog* catalog;
  ServerLimits limits;
  std::string bind;
  bool loopback_only;
  uint16_t port = 0;
  ConnectionRegistry registry;
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::signal_set signals{io};
  // Declared after io: destroyed first, so that the jobs it drops (each
  // holding a session) go while io and the registry still exist.
  std::unique_ptr<RouteWorkers> workers;
};

namespace {

using State = ConnectionRegistry::State;

// One connection: wait for a request, read it under the limits, route it
// (here or on a worker), write the response, and again while the client
// keeps the connection alive and the server has room.
class Session : public std::enable_shared_from_this<Session>,
                public ConnectionRegistry::Connection {
 public:
  Session(tcp::socket socket, HttpServer::Impl* server)
      : stream_(std::move(socket)),
        server_(server),
        // Larger than the header limit, so that the parser's limit, with its
        // clear error, is reached before the buffer's.
        buffer_(2 * server->limits.max_header_bytes + server->limits.max_body_bytes) {}
  ~Session() { server_->registry.Remove(this); }

  // The first wait of a new connection is bounded like a request's reading:
  // a connection that never sends is a slow client, not an idle one.
  void Start() { WaitForRequest(server_->limits.read_timeout); }

  void Evict() override { Close(); }

 private:
  // Until the first byte of a request arrives the connection is idle (the
  // first to give way when the server is full).
  void WaitForRequest(std::chrono::milliseconds timeout) {
    if (buffer_.size() > 0) return ReadRequest();  // the client sent it already
    server_->registry.SetState(this, State::kWaiting);
    stream_.expires_after(timeout);
    constexpr size_t kFirstRead = 1024;
    stream_.async_read_some(buffer_.prepare(std::min(kFirstRead, buffer_.max_size())),
                            beast::bind_front_handler(&Session::OnFirstBytes, shared_from_this()));
  }

  void OnFirstBytes(beast::error_code ec, size_t bytes) {
    if (closed_) return;
    if (ec) return Close();
    buffer_.commit(bytes);
    ReadRequest();
  }

  void ReadRequest() {
    const ServerLimits& limits = server_->limits;
    server_->registry.SetState(this, State::kReading);
    parser_.emplace();
    parser_->header_limit(static_cast<uint32_t>(limits.max_header_bytes));
    parser_->body_limit(limits.max_body_bytes);
    stream_.expires_after(limits.read_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&Session::OnRead, shared_from_this()));
  }

  void OnRead(beast::error_code ec, size_t) {
    if (closed_) return;
    // The client went away or was too slow (the stream is closed already).
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted) {
      return Close();
    }
    server_->registry.SetState(this, State::kAnswering);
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
    if (server_->loopback_only) {
      const auto host = request.find(http::field::host);
      const bool present = host != request.end();
      const beast::string_view value = present ? host->value() : beast::string_view();
      if (!LoopbackHostAllowed(std::string_view(value.data(), value.size()), present, server_->bind,
                               server_->port)) {
        return ReplyAndClose(421,
                             "this server answers only Host 127.0.0.1, localhost or "
                             "[::1] with port " +
                                 std::to_string(server_->port) +
                                 " (it is bound to loopback; see spec/http.md, Security)");
      }
    }
    const beast::string_view method_view = request.method_string();
    const beast::string_view target_view = request.target();
    std::string method(method_view.data(), method_view.size());
    std::string target(target_view.data(), target_view.size());
    const unsigned version = request.version();
    const bool keep_alive = request.keep_alive();
    const bool head = request.method() == http::verb::head;
    if (IsRawFileTarget(target)) {
      const auto header = [&request](http::field field) {
        const auto found = request.find(field);
        return found == request.end() ? std::string()
                                      : std::string(found->value().data(), found->value().size());
      };
      return Write(RawFileRoute(*server_->catalog, method, target, header(http::field::range),
                                header(http::field::if_match)),
                   version, keep_alive, head);
    }
    if (!RunsOnWorker(target)) {
      return Write(Route(*server_->catalog, server_->limits, method, target), version, keep_alive,
                   head);
    }
    // The response comes back to the I/O thread, which alone touches the
    // stream. The worker hands its hold on the session over, so that the
    // session is never destroyed on a worker thread.
    auto done = [self = shared_from_this(), version, keep_alive, head](Response response) mutable {
      net::io_context& io = self->server_->io;
      net::post(io, [self = std::move(self), response = std::move(response), version, keep_alive,
                     head]() mutable {
        if (!self->closed_) self->Write(std::move(response), version, keep_alive, head);
      });
    };
    if (!server_->workers->Submit(std::move(method), std::move(target), std::move(done))) {
      Response busy = server::internal::ErrorResponse(Status::Busy(
          "the server is busy with " + std::to_string(server_->limits.max_queued_requests) +
          " queued queries; retry later"));
      busy.headers.emplace_back("Retry-After", "1");
      Write(std::move(busy), version, keep_alive, head);
    }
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
    // Near the connection limit, a response closes its connection: room for
    // new clients without evicting anyone.
    response.keep_alive(keep_alive && server_->registry.KeepAlive());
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
    if (closed_) return;
    if (ec) return Close();
    if (!response_->keep_alive()) return Close();
    response_.reset();
    WaitForRequest(server_->limits.idle_timeout);
  }

  void Close() {
    if (closed_) return;
    closed_ = true;
    server_->registry.Remove(this);
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.close();
  }

  beast::tcp_stream stream_;
  HttpServer::Impl* server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> response_;
  bool closed_ = false;
};

}  // namespace

void HttpServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      beast::error_code peer_error;
      const tcp::endpoint peer = socket.remote_endpoint(peer_error);
      const std::string address = peer_error ? std::string() : peer.address().to_string();
      if (!peer_error && registry.MakeRoom(address)) {
        auto session = std::make_shared<Session>(std::move(socket), this);
        registry.Add(session.get(), address);
        session->Start();
      } else {
        beast::error_code ignored;
        socket.close(ignored);  // over a limit: the client may retry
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
  impl->port = impl->acceptor.local_endpoint().port();
  MOCAPDB_ASSIGN_OR_RETURN(impl->workers,
                           RouteWorkers::Start(catalog->db().path(), options.limits));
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

uint16_t HttpServer::port() const { return impl_->port; }

void HttpServer::Run() {
  impl_->Accept();
  impl_->io.run();
}

void HttpServer::Stop() {
  net::post(impl_->io, [impl = impl_.get()] { impl->io.stop(); });
}

}  // namespace mocapdb::server
