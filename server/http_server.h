// HttpServer: the HTTP/1.1 transport of `mocapdb serve`, on Boost.Beast.
//
// One I/O thread (Run()) accepts connections, reads every request and writes
// every response, all asynchronously. Light routes run on it, to completion
// in turn, with the I/O thread's Catalog; the routes that evaluate queries or
// search run on RouteWorkers (each worker with a Catalog of its own), so that
// a heavy request never holds the others. Every connection is held to
// ServerLimits: header bytes and fields, body bytes, a deadline for receiving
// each request, for waiting between kept-alive requests and for writing each
// response, and a ConnectionRegistry that caps connections per client address
// and evicts idle and slow ones first when the server is full. A server bound
// to a loopback address answers only a Host naming the loopback (421
// otherwise: DNS rebinding, host_check.h).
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
  // Binds and listens (requests are served once Run() is called) and opens
  // the workers' readers of the catalog's database. InvalidArgument for an
  // address that does not parse, IOError when the address cannot be bound.
  // REQUIRES: catalog outlives the server.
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
