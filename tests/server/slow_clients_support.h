// SlowClients: connections that hold a server the way a slowloris attack
// does, for the server's resilience tests. Each sends the start of a request,
// then one more header byte every `interval` and never ends it; when the
// server closes one, it connects again, so that `count` stay held until the
// object is destroyed. All run on one thread of their own.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "server/beast.h"

namespace mocapdb::testing {

class SlowClients {
 public:
  // `count` connections to 127.0.0.1:port, spread over the source addresses
  // `sources` in turn (addresses of 127.0.0.0/8, so the server sees several
  // clients).
  SlowClients(uint16_t port, size_t count, std::vector<std::string> sources,
              std::chrono::milliseconds interval);
  ~SlowClients();

  // Connections established so far, reconnections included.
  uint64_t connects() const { return connects_.load(); }
  // Connections the server closed (or refused once connected).
  uint64_t closed_by_server() const { return closed_.load(); }

 private:
  struct Connection;
  void Connect(Connection& connection);
  void Tick(Connection& connection, uint64_t epoch);
  void Watch(Connection& connection, uint64_t epoch);
  void Reconnect(Connection& connection, uint64_t epoch);

  uint16_t port_;
  std::chrono::milliseconds interval_;
  boost::asio::io_context io_;
  std::vector<std::unique_ptr<Connection>> connections_;
  std::atomic<uint64_t> connects_{0};
  std::atomic<uint64_t> closed_{0};
  std::thread thread_;
};

}  // namespace mocapdb::testing
