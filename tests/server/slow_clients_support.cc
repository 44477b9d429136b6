#include "tests/server/slow_clients_support.h"

namespace mocapdb::testing {

namespace net = boost::asio;
using tcp = boost::asio::ip::tcp;

struct SlowClients::Connection {
  explicit Connection(net::io_context& io, std::string source)
      : socket(io), timer(io), source(std::move(source)) {}
  tcp::socket socket;
  net::steady_timer timer;
  std::string source;
  uint64_t epoch = 0;  // callbacks of an earlier connection see another epoch and stop
  char sink[512];
};

SlowClients::SlowClients(uint16_t port, size_t count, std::vector<std::string> sources,
                         std::chrono::milliseconds interval)
    : port_(port), interval_(interval) {
  for (size_t i = 0; i < count; ++i) {
    connections_.push_back(std::make_unique<Connection>(io_, sources[i % sources.size()]));
    Connect(*connections_.back());
  }
  thread_ = std::thread([this] { io_.run(); });
}

SlowClients::~SlowClients() {
  io_.stop();
  thread_.join();
}

void SlowClients::Connect(Connection& connection) {
  const uint64_t epoch = ++connection.epoch;
  boost::system::error_code ec;
  connection.socket.close(ec);
  connection.socket.open(tcp::v4(), ec);
  if (!ec) connection.socket.bind(tcp::endpoint(net::ip::make_address(connection.source), 0), ec);
  connection.socket.async_connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port_),
                                  [this, &connection, epoch](boost::system::error_code error) {
                                    if (epoch != connection.epoch) return;
                                    if (error) return Reconnect(connection, epoch);
                                    ++connects_;
                                    static const std::string kStart =
                                        "GET /api/motions HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
                                    net::async_write(connection.socket, net::buffer(kStart),
                                                     [](boost::system::error_code, size_t) {});
                                    Watch(connection, epoch);
                                    Tick(connection, epoch);
                                  });
}

void SlowClients::Tick(Connection& connection, uint64_t epoch) {
  connection.timer.expires_after(interval_);
  connection.timer.async_wait([this, &connection, epoch](boost::system::error_code error) {
    if (error || epoch != connection.epoch) return;
    static const char kByte = 'a';
    net::async_write(connection.socket, net::buffer(&kByte, 1),
                     [](boost::system::error_code, size_t) {});
    Tick(connection, epoch);
  });
}

void SlowClients::Watch(Connection& connection, uint64_t epoch) {
  connection.socket.async_read_some(
      net::buffer(connection.sink),
      [this, &connection, epoch](boost::system::error_code error, size_t) {
        if (epoch != connection.epoch) return;
        if (!error) return Watch(connection, epoch);  // a 4xx before the close: read on
        ++closed_;
        Reconnect(connection, epoch);
      });
}

void SlowClients::Reconnect(Connection& connection, uint64_t epoch) {
  if (epoch != connection.epoch) return;
  // A new epoch first: a tick already due sees it and stops.
  const uint64_t waiting = ++connection.epoch;
  // Not at once: a server that refuses at accept is not hammered.
  connection.timer.expires_after(interval_);
  connection.timer.async_wait([this, &connection, waiting](boost::system::error_code error) {
    if (error || waiting != connection.epoch) return;
    Connect(connection);
  });
}

}  // namespace mocapdb::testing
