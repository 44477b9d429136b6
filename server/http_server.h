// HttpServer: the HTTP/1.1 transport of `mocapdb serve`, on Boost.Beast.
//
// One I/O thread (Run()) accepts connections and runs every request to
// completion in turn, so the Catalog is never used from two threads and the
// database may be refreshed between any two requests. Every connection is held
// to ServerLimits: header bytes and fields, body bytes, and a deadline for
// reading each request and writing each response (a slow client is dropped,
// the others are not held up by it, since all reads and writes are
// asynchronous). Connections are kept alive as the client asks.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "mocapdb/status.h"
#include "server/catalog.h"
#include "server/limits.h"

namespace mocapdb::server {

struct ServerOptions {
  std::string bind = "127.0.0.1";  // loopback unless the user says otherwise
  uint16_t port = 0;               // 0: the system chooses (see HttpServer::port())
  ServerLimits limits;
  bool stop_on_signals = false;  // SIGINT and SIGTERM end Run()
};

class HttpServer {
 public:
  // Binds and listens (requests are served once Run() is called).
  // InvalidArgument for an address that does not parse, IOError when the
  // address cannot be bound. REQUIRES: catalog outlives the server.
  static Result<std::unique_ptr<HttpServer>> Listen(Catalog* catalog, const ServerOptions& options);
  ~HttpServer();

  uint16_t port() const;
  // Serves until Stop() (or a signal, with stop_on_signals). Call once.
  void Run();
  // Ends Run(); safe to call from any thread, also before Run().
  void Stop();

  struct Impl;

 private:
  explicit HttpServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mocapdb::server
