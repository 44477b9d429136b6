// A BaseX server (Debian's `basexserver`, a JVM) started for a benchmark and
// stopped with it: its own home folder (configuration and databases under
// `folder`, nothing read from or written to the user's ~/basex), listening on
// 127.0.0.1 only, on a free port, with query logging off (the log would write
// a line per query).
//
// Start() waits until the server accepts a login, so the JVM's start-up is
// never inside a measurement. The destructor stops it (SIGTERM, then SIGKILL
// after 10 s) and removes `folder`.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>

#include "bench/baselines/basex_session.h"
#include "mocapdb/status.h"

namespace mocapdb::bench {

class BaseXServer {
 public:
  // The server's built-in administrator (BaseX 9 creates it with this password).
  static constexpr const char* kUser = "admin";
  static constexpr const char* kPassword = "admin";

  // IOError naming the reason (no `basexserver` on PATH, no Java runtime, the
  // server exited or did not answer within 60 s, with the end of its output).
  static Result<std::unique_ptr<BaseXServer>> Start(const std::filesystem::path& folder);
  ~BaseXServer();
  BaseXServer(const BaseXServer&) = delete;
  BaseXServer& operator=(const BaseXServer&) = delete;

  int port() const { return port_; }
  // The version line the server printed ("BaseX 9.7.2 [Server]").
  const std::string& version() const { return version_; }
  Result<std::unique_ptr<BaseXSession>> Connect() const {
    return BaseXSession::Connect(port_, kUser, kPassword);
  }

 private:
  BaseXServer() = default;
  std::string LogTail() const;

  std::filesystem::path folder_;
  pid_t pid_ = -1;
  int port_ = 0;
  std::string version_;
};

}  // namespace mocapdb::bench
