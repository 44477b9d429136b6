// ConnectionRegistry: the server's open connections by client address and
// state, and which one gives way when the server is full (spec/http.md,
// "Limits"). Without it, 64 silent or kept-alive connections from one client
// locked every other client out.
//
// The rules: a client address holds at most max_connections_per_client
// connections; at max_connections a new connection takes the place of an
// idle one (waiting for a request, the oldest first), else of the oldest one
// still sending its request from the address with the most connections;
// connections being answered are never evicted. From keep_alive_below
// connections on, responses close their connection.
//
// Thread safety: none; the server uses it from its I/O thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "server/limits.h"

namespace mocapdb::server {

class ConnectionRegistry {
 public:
  enum class State {
    kWaiting,    // no byte of a request yet (a new or a kept-alive connection)
    kReading,    // a request is arriving
    kAnswering,  // a request is being routed or its response written
  };
  // A registered connection. Evict() closes it at once and calls Remove.
  class Connection {
   public:
    virtual void Evict() = 0;

   protected:
    ~Connection() = default;
  };

  explicit ConnectionRegistry(const ServerLimits& limits) : limits_(limits) {}

  // Whether a connection from `address` may be accepted; when the server is
  // full, evicts the connection that gives way first. False: close the new one.
  bool MakeRoom(const std::string& address);
  // REQUIRES: MakeRoom(address) was true just before.
  void Add(Connection* connection, const std::string& address);
  void SetState(Connection* connection, State state);
  // Idempotent: a connection not registered (any more) is ignored.
  void Remove(Connection* connection);

  size_t size() const { return entries_.size(); }
  size_t CountFrom(const std::string& address) const;
  // Whether a response may keep its connection open.
  bool KeepAlive() const { return entries_.size() < limits_.keep_alive_below; }

 private:
  struct Entry {
    std::string address;
    State state = State::kWaiting;
    uint64_t order = 0;  // accept order: lower is older
  };
  // The connection to evict for a new one, or nullptr when all are answering.
  Connection* Victim() const;

  ServerLimits limits_;
  std::unordered_map<Connection*, Entry> entries_;
  std::unordered_map<std::string, size_t> per_address_;
  uint64_t next_order_ = 0;
};

}  // namespace mocapdb::server
