#include "bench/baselines/basex_server.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace mocapdb::bench {
namespace {

// A port the kernel has just handed out for 127.0.0.1 (free now; the server
// binds it a moment later).
Result<int> FreeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Status::IOError("BaseX server: no socket for a free port");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  ::close(fd);
  if (!ok) return Status::IOError("BaseX server: cannot find a free loopback port");
  return static_cast<int>(ntohs(address.sin_port));
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

}  // namespace

Result<std::unique_ptr<BaseXServer>> BaseXServer::Start(const std::filesystem::path& folder) {
  if (!OnPath("basexserver") || !OnPath("java")) {
    return Status::IOError(
        "BaseX is not installed (no basexserver or java on PATH): run scripts/install-deps "
        "--bench (Debian packages basex, default-jre-headless)");
  }
  std::unique_ptr<BaseXServer> server(new BaseXServer());
  server->folder_ = folder;
  std::error_code error;
  std::filesystem::create_directories(folder / "basex", error);
  std::filesystem::create_directories(folder / "data", error);
  if (error) return Status::IOError(folder.string() + ": " + error.message());
  {
    // Debian's BaseX reads $HOME/basex/.basex; options not given keep their defaults.
    std::ofstream config(folder / "basex" / ".basex");
    config << "DBPATH = " << (folder / "data").string() << "\nSERVERHOST = 127.0.0.1\n"
           << "LOG = false\n";
    if (!config) return Status::IOError(folder.string() + ": cannot write the BaseX configuration");
  }
  auto port = FreeLoopbackPort();
  if (!port.ok()) return port.status();
  server->port_ = *port;

  std::vector<std::string> environment = {"HOME=" + folder.string()};
  for (char** variable = environ; *variable; ++variable) {
    if (std::string_view(*variable).substr(0, 5) != "HOME=") environment.emplace_back(*variable);
  }
  std::vector<char*> envp;
  for (std::string& variable : environment) envp.push_back(variable.data());
  envp.push_back(nullptr);
  std::string program = "basexserver", port_flag = "-p" + std::to_string(server->port_);
  char* argv[] = {program.data(), port_flag.data(), nullptr};
  const std::string log = (folder / "server.log").string();
  const pid_t parent = ::getpid();
  server->pid_ = ::fork();
  if (server->pid_ < 0) {
    server->pid_ = -1;
    return Status::IOError("BaseX server: cannot fork");
  }
  if (server->pid_ == 0) {
    // The child: the JVM dies with the benchmark even when the benchmark is
    // killed (bench/run's timeout), instead of outliving it on the port.
    // basexserver execs java, so the signal setting reaches the JVM.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int null_in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null_in < 0 || out < 0) ::_exit(127);
    ::dup2(null_in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    ::execvpe(program.c_str(), argv, envp.data());
    ::_exit(127);
  }

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    int exit_status = 0;
    if (::waitpid(server->pid_, &exit_status, WNOHANG) == server->pid_) {
      server->pid_ = -1;
      return Status::IOError("BaseX server exited at start-up: " + server->LogTail());
    }
    if (server->Connect().ok()) break;
    if (std::chrono::steady_clock::now() > deadline) {
      return Status::IOError("BaseX server did not answer on 127.0.0.1:" +
                             std::to_string(server->port_) + " within 60 s: " + server->LogTail());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::ifstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("BaseX ", 0) == 0) server->version_ = line;
  }
  return server;
}

std::string BaseXServer::LogTail() const {
  std::ifstream in(folder_ / "server.log");
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  return all.size() > 600 ? all.substr(all.size() - 600) : all;
}

BaseXServer::~BaseXServer() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int exit_status = 0;
    bool ended = false;
    for (int i = 0; i < 100 && !ended; ++i) {
      ended = ::waitpid(pid_, &exit_status, WNOHANG) == pid_;
      if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!ended) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &exit_status, 0);
    }
  }
  std::error_code error;
  std::filesystem::remove_all(folder_, error);
}

}  // namespace mocapdb::bench
