// What the remote-reading tests serve database files with: nginx on loopback
// (started and stopped by the test with a generated configuration) and a
// test-owned proxy in front of it that adds latency and injects faults.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>

namespace mocapdb::testing {

// Debian's nginx, or empty when it is not installed (the tests then skip).
std::string NginxBinary();

// nginx serving the files of `root` at http://127.0.0.1:port()/, for as long
// as the object lives. Its configuration, pid file, error log and temporary
// paths are in `work` (a directory the test owns).
class NginxServer {
 public:
  NginxServer(const std::filesystem::path& root, const std::filesystem::path& work);
  ~NginxServer();
  NginxServer(const NginxServer&) = delete;
  NginxServer& operator=(const NginxServer&) = delete;
  bool running() const { return pid_ > 0; }
  uint16_t port() const { return port_; }
  std::string UrlOf(const std::string& file) const;
  // Why it is not running (the error log), for a failure message.
  const std::string& failure() const { return failure_; }

 private:
  pid_t pid_ = -1;
  uint16_t port_ = 0;
  std::string failure_;
};

// What the proxy does to the requests it passes on.
enum class Fault {
  kNone,
  kServerError,  // answers 500 itself
  kIgnoreRange,  // drops the Range header: the server answers 200 with the whole file
  kShortBody,    // a well-formed answer whose body is half the bytes the Content-Range says
  kStopMidRead,  // sends the headers and half the body, then closes the connection
  kStall,        // answers nothing for 30 s (or until the proxy stops), then closes
};

// An HTTP proxy on 127.0.0.1 in front of 127.0.0.1:upstream_port: every
// request waits `delay_ms` first, then goes on (one request per connection).
class FaultProxy {
 public:
  FaultProxy(uint16_t upstream_port, int delay_ms);
  ~FaultProxy();
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;
  uint16_t port() const { return port_; }
  std::string UrlOf(const std::string& file) const;
  // The next `count` requests get `fault` (a large count: all of them).
  void Inject(Fault fault, int count);
  uint64_t requests() const { return requests_.load(); }

 private:
  void Serve(int client);
  int listener_ = -1;
  uint16_t port_ = 0;
  uint16_t upstream_port_;
  int delay_ms_;
  std::atomic<bool> stopping_{false};
  std::atomic<Fault> fault_{Fault::kNone};
  std::atomic<int> fault_count_{0};
  std::atomic<uint64_t> requests_{0};
  std::atomic<int> active_{0};
  std::thread accept_thread_;
};

}  // namespace mocapdb::testing
