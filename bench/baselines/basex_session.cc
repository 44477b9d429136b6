#include "bench/baselines/basex_session.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/uuid/detail/md5.hpp>
#include <cerrno>
#include <cstring>

namespace mocapdb::bench {
namespace {

// Protocol codes of the query commands (a plain command has none).
constexpr char kQuery = 0x00;
constexpr char kClose = 0x02;
constexpr char kExecute = 0x05;
constexpr char kNoCode = 0x7f;  // marks "send no code byte"

std::string Md5Hex(std::string_view text) {
  boost::uuids::detail::md5 hash;
  hash.process_bytes(text.data(), text.size());
  boost::uuids::detail::md5::digest_type digest;
  hash.get_digest(digest);
  // Boost 1.74 keeps the digest as four 32-bit words, most significant byte first.
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned word : digest) {
    for (int shift = 24; shift >= 0; shift -= 8) {
      const unsigned byte = (word >> shift) & 0xff;
      hex += kHex[byte >> 4];
      hex += kHex[byte & 15];
    }
  }
  return hex;
}

void AppendEscaped(std::string_view text, std::string* out) {
  for (char c : text) {
    if (c == '\0' || c == '\xff') *out += '\xff';
    *out += c;
  }
  *out += '\0';
}

Status SocketError(const char* what) {
  return Status::IOError(std::string("BaseX server: ") + what + ": " + std::strerror(errno));
}

}  // namespace

Result<std::unique_ptr<BaseXSession>> BaseXSession::Connect(int port, const std::string& user,
                                                            const std::string& password) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return SocketError("socket");
  std::unique_ptr<BaseXSession> session(new BaseXSession(fd));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    return SocketError(("connect to 127.0.0.1:" + std::to_string(port)).c_str());
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  std::string greeting;
  if (Status status = session->ReadString(&greeting); !status.ok()) return status;
  // "realm:nonce" asks for digest authentication; a bare nonce is BaseX 7's
  // cram-md5 (md5(md5(password) + nonce)).
  const size_t colon = greeting.find(':');
  const std::string hash =
      colon == std::string::npos
          ? Md5Hex(Md5Hex(password) + greeting)
          : Md5Hex(Md5Hex(user + ":" + greeting.substr(0, colon) + ":" + password) +
                   greeting.substr(colon + 1));
  if (Status status = session->Send(kNoCode, user, hash); !status.ok()) return status;
  char answer = 1;
  if (Status status = session->ReadByte(&answer); !status.ok()) return status;
  if (answer != 0) return Status::IOError("BaseX server: login as '" + user + "' refused");
  return session;
}

BaseXSession::~BaseXSession() {
  if (socket_ >= 0) {
    Send(kNoCode, "exit");
    ::close(socket_);
  }
}

Status BaseXSession::Send(char code, std::string_view first, std::string_view second) {
  std::string message;
  if (code != kNoCode) message += code;
  AppendEscaped(first, &message);
  if (!second.empty()) AppendEscaped(second, &message);
  size_t sent = 0;
  while (sent < message.size()) {
    const ssize_t n = ::send(socket_, message.data() + sent, message.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return SocketError("send");
    sent += static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status BaseXSession::ReadByte(char* byte) {
  if (begin_ == end_) {
    ssize_t n;
    do {
      n = ::recv(socket_, buffer_.get(), kBufferSize, 0);
    } while (n < 0 && errno == EINTR);
    if (n < 0) return SocketError("receive");
    if (n == 0) return Status::IOError("BaseX server: the connection was closed");
    begin_ = 0;
    end_ = static_cast<size_t>(n);
  }
  *byte = buffer_[begin_++];
  return Status::Ok();
}

Status BaseXSession::ReadString(std::string* out) {
  out->clear();
  for (;;) {
    // Copy the run up to the next 0x00 or 0xFF in one piece.
    const char* data = buffer_.get() + begin_;
    size_t run = 0;
    while (begin_ + run < end_ && data[run] != '\0' && data[run] != '\xff') ++run;
    out->append(data, run);
    begin_ += run;
    char byte;
    if (Status status = ReadByte(&byte); !status.ok()) return status;
    if (byte == '\0') return Status::Ok();
    if (byte == '\xff') {
      if (Status status = ReadByte(&byte); !status.ok()) return status;
      *out += byte;
    } else {
      *out += byte;  // a run ended at the buffer's end: byte is ordinary data
    }
  }
}

Result<std::string> BaseXSession::Command(std::string_view command) {
  if (Status status = Send(kNoCode, command); !status.ok()) return status;
  std::string result, info;
  if (Status status = ReadString(&result); !status.ok()) return status;
  if (Status status = ReadString(&info); !status.ok()) return status;
  char ok = 1;
  if (Status status = ReadByte(&ok); !status.ok()) return status;
  if (ok != 0) return Status::InvalidArgument("BaseX: " + info);
  return result;
}

Status BaseXSession::QueryStatus() {
  char ok = 1;
  if (Status status = ReadByte(&ok); !status.ok()) return status;
  if (ok == 0) return Status::Ok();
  std::string error;
  if (Status status = ReadString(&error); !status.ok()) return status;
  return Status::InvalidArgument("BaseX: " + error);
}

Result<std::string> BaseXSession::Prepare(std::string_view query) {
  if (Status status = Send(kQuery, query); !status.ok()) return status;
  std::string id;
  if (Status status = ReadString(&id); !status.ok()) return status;
  if (Status status = QueryStatus(); !status.ok()) return status;
  return id;
}

Status BaseXSession::Execute(const std::string& id, std::string* result) {
  if (Status status = Send(kExecute, id); !status.ok()) return status;
  if (Status status = ReadString(result); !status.ok()) return status;
  return QueryStatus();
}

Status BaseXSession::CloseQuery(const std::string& id) {
  if (Status status = Send(kClose, id); !status.ok()) return status;
  std::string empty;
  if (Status status = ReadString(&empty); !status.ok()) return status;
  return QueryStatus();
}

}  // namespace mocapdb::bench
