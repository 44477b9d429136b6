// `mocapdb serve`'s start through the real binary: bound to an address that
// is not loopback it warns that there is no authentication (spec/http.md,
// "Security"). A port held by the test makes the listen fail, so that the
// command ends by itself after its start.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::RunMocapdb;
using testing::TempDir;

// A TCP port this process listens on (on every address) while it lives.
class HeldPort {
 public:
  HeldPort() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_ANY);
    socklen_t length = sizeof(address);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), length) == 0 && ::listen(fd_, 1) == 0 &&
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
      port_ = ntohs(address.sin_port);
    }
  }
  ~HeldPort() { ::close(fd_); }
  uint16_t port() const { return port_; }

 private:
  int fd_ = -1;
  uint16_t port_ = 0;
};

TEST(ServeCommand, ANonLoopbackBindWarnsThatThereIsNoAuthentication) {
  TempDir dir;
  const std::string db = (dir / "motions.mocap").string();
  ASSERT_EQ(RunMocapdb({"generate", (dir / "corpus").string(), "--motions", "1"}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"import", db, (dir / "corpus").string()}).exit_code, 0);
  HeldPort held;
  ASSERT_NE(held.port(), 0);
  const std::string port = std::to_string(held.port());

  CommandResult open = RunMocapdb({"serve", db, "--bind", "0.0.0.0", "--port", port});
  EXPECT_EQ(open.exit_code, 1) << open.err;  // the port is ours
  EXPECT_NE(open.err.find("warning: 0.0.0.0 is not a loopback address: there is no "
                          "authentication"),
            std::string::npos)
      << open.err;
  CommandResult loopback = RunMocapdb({"serve", db, "--bind", "127.0.0.1", "--port", port});
  EXPECT_EQ(loopback.exit_code, 1) << loopback.err;
  EXPECT_EQ(loopback.err.find("warning"), std::string::npos) << loopback.err;
}

}  // namespace
}  // namespace mocapdb
