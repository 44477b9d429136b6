// What the server tests share: a server on its own thread, and the generated
// corpus they serve, imported and annotated by the real command.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "server/catalog.h"
#include "server/http_server.h"

namespace mocapdb::testing {

// A server on its own thread for as long as the object lives.
class RunningServer {
 public:
  // The options' read timeout is 400 ms unless given (short, for the
  // slow-client tests).
  explicit RunningServer(const std::filesystem::path& db);
  RunningServer(const std::filesystem::path& db, const server::ServerOptions& options);
  ~RunningServer();
  uint16_t port() const { return http_->port(); }

 private:
  std::unique_ptr<server::Catalog> catalog_;
  std::unique_ptr<server::HttpServer> http_;
  std::thread thread_;
};

// `mocapdb ARGS...`, failing the test unless it exits 0.
void RunOrFail(const std::vector<std::string>& args);

// generate + import + annotate under `dir`: four motions of 240 frames, keys
// synth_0001 to synth_0004, with their phases.
void MakeDatabase(const std::filesystem::path& dir, const std::filesystem::path& db);

}  // namespace mocapdb::testing
