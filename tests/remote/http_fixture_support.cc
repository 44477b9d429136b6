#include "tests/remote/http_fixture_support.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace mocapdb::testing {
namespace {

uint16_t FreeLoopbackPort() {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t length = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length);
  ::close(fd);
  return ntohs(addr.sin_port);
}

int ConnectLoopback(uint16_t port) {
  int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool SendAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t sent = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (sent <= 0) return false;
    bytes.remove_prefix(static_cast<size_t>(sent));
  }
  return true;
}

std::string ReadFileText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A header line of `head` (CRLF separated) whose name is `name` (any case), removed.
std::string WithoutHeader(const std::string& head, std::string_view name) {
  std::string out;
  size_t at = 0;
  while (at < head.size()) {
    size_t end = head.find("\r\n", at);
    if (end == std::string::npos) end = head.size();
    std::string_view line(head.data() + at, end - at);
    const bool match = line.size() > name.size() && line[name.size()] == ':' &&
                       strncasecmp(line.data(), name.data(), name.size()) == 0;
    if (!match) {
      out.append(line);
      out += "\r\n";
    }
    at = end + 2;
  }
  return out;
}

}  // namespace

std::string NginxBinary() {
  for (const char* candidate : {"/usr/sbin/nginx", "/usr/bin/nginx"}) {
    if (::access(candidate, X_OK) == 0) return candidate;
  }
  return "";
}

NginxServer::NginxServer(const std::filesystem::path& root, const std::filesystem::path& work) {
  const std::string nginx = NginxBinary();
  if (nginx.empty()) {
    failure_ = "nginx is not installed";
    return;
  }
  std::filesystem::create_directories(work / "temp");
  // As root, nginx's workers would switch to `nobody`; keep them the test's user.
  std::string user;
  if (::getuid() == 0) user = "user root root;\n";
  for (int attempt = 0; attempt < 5; ++attempt) {
    port_ = FreeLoopbackPort();
    const std::filesystem::path conf = work / "nginx.conf";
    std::ofstream(conf) << user << "daemon off;\nworker_processes 1;\n"
                        << "pid " << (work / "nginx.pid").string() << ";\n"
                        << "error_log " << (work / "error.log").string() << " warn;\n"
                        << "events { worker_connections 256; }\n"
                        << "http {\n  access_log off;\n  default_type application/octet-stream;\n"
                        << "  client_body_temp_path " << (work / "temp").string() << "/body;\n"
                        << "  proxy_temp_path " << (work / "temp").string() << "/proxy;\n"
                        << "  fastcgi_temp_path " << (work / "temp").string() << "/fastcgi;\n"
                        << "  uwsgi_temp_path " << (work / "temp").string() << "/uwsgi;\n"
                        << "  scgi_temp_path " << (work / "temp").string() << "/scgi;\n"
                        << "  server {\n    listen 127.0.0.1:" << port_ << ";\n"
                        << "    root " << root.string() << ";\n  }\n}\n";
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl(nginx.c_str(), nginx.c_str(), "-p", work.c_str(), "-c", conf.c_str(), nullptr);
      ::_exit(127);
    }
    for (int wait = 0; wait < 200; ++wait) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) break;  // exited: port taken, or broken
      const int fd = ConnectLoopback(port_);
      if (fd >= 0) {
        ::close(fd);
        pid_ = pid;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    failure_ = "nginx did not start: " + ReadFileText(work / "error.log");
  }
}

NginxServer::~NginxServer() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  ::waitpid(pid_, nullptr, 0);
}

std::string NginxServer::UrlOf(const std::string& file) const {
  return "http://127.0.0.1:" + std::to_string(port_) + "/" + file;
}

FaultProxy::FaultProxy(uint16_t upstream_port, int delay_ms)
    : upstream_port_(upstream_port), delay_ms_(delay_ms) {
  listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int on = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(listener_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  ::listen(listener_, 64);
  socklen_t length = sizeof(addr);
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &length);
  port_ = ntohs(addr.sin_port);
  accept_thread_ = std::thread([this] {
    while (!stopping_.load()) {
      pollfd pfd{listener_, POLLIN, 0};
      if (::poll(&pfd, 1, 50) <= 0) continue;
      const int client = ::accept4(listener_, nullptr, nullptr, SOCK_CLOEXEC);
      if (client < 0) continue;
      active_.fetch_add(1);
      std::thread([this, client] {
        Serve(client);
        ::close(client);
        active_.fetch_sub(1);
      }).detach();
    }
  });
}

FaultProxy::~FaultProxy() {
  stopping_.store(true);
  accept_thread_.join();
  ::close(listener_);
  while (active_.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

std::string FaultProxy::UrlOf(const std::string& file) const {
  return "http://127.0.0.1:" + std::to_string(port_) + "/" + file;
}

void FaultProxy::Inject(Fault fault, int count) {
  fault_count_.store(count);
  fault_.store(fault);
}

void FaultProxy::Serve(int client) {
  // Each connection carries requests until the client closes it (curl keeps
  // connections alive); each request goes upstream on its own connection.
  std::string buffer;
  for (;;) {
    size_t head_end;
    while ((head_end = buffer.find("\r\n\r\n")) == std::string::npos) {
      char chunk[4096];
      const ssize_t got = ::recv(client, chunk, sizeof(chunk), 0);
      if (got <= 0) return;
      buffer.append(chunk, static_cast<size_t>(got));
    }
    std::string request = buffer.substr(0, head_end + 2);
    buffer.erase(0, head_end + 4);
    requests_.fetch_add(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms_));
    Fault fault = Fault::kNone;
    if (fault_count_.fetch_sub(1) > 0) fault = fault_.load();
    if (fault == Fault::kStall) {
      for (int waited = 0; waited < 3000 && !stopping_.load(); ++waited) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      return;
    }
    if (fault == Fault::kServerError) {
      if (!SendAll(client, "HTTP/1.1 500 Internal Server Error\r\nContent-Length: 0\r\n\r\n")) {
        return;
      }
      continue;
    }
    request = WithoutHeader(WithoutHeader(request, "Connection"), "Keep-Alive");
    if (fault == Fault::kIgnoreRange) request = WithoutHeader(request, "Range");
    request += "Connection: close\r\n\r\n";
    const int upstream = ConnectLoopback(upstream_port_);
    if (upstream < 0) return;
    std::string answer;
    if (SendAll(upstream, request)) {
      char chunk[65536];
      ssize_t got;
      while ((got = ::recv(upstream, chunk, sizeof(chunk), 0)) > 0) {
        answer.append(chunk, static_cast<size_t>(got));
      }
    }
    ::close(upstream);
    const size_t body_at = answer.find("\r\n\r\n");
    if (body_at == std::string::npos) return;
    std::string head = WithoutHeader(answer.substr(0, body_at + 2), "Connection");
    std::string body = answer.substr(body_at + 4);
    if (fault == Fault::kStopMidRead) {
      SendAll(client, head + "\r\n" + body.substr(0, body.size() / 2));
      return;
    }
    if (fault == Fault::kShortBody) {
      body.resize(body.size() / 2);
      head = WithoutHeader(head, "Content-Length") +
             "Content-Length: " + std::to_string(body.size()) + "\r\n";
    }
    if (!SendAll(client, head + "\r\n" + body)) return;
  }
}

}  // namespace mocapdb::testing
