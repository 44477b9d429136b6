// A client of the BaseX server over its TCP protocol (BaseX 9, "Server
// Protocol" in the BaseX documentation), from C++: connect and authenticate
// (digest: md5(md5(user:realm:password) + nonce)), run database commands, and
// prepare a query once and execute it as often as wanted. Strings travel
// 0-terminated, with 0x00 and 0xFF inside them escaped by a 0xFF.
//
// Every call is one request and its whole answer on a blocking socket; the
// answer is read through a buffer, so a result of megabytes costs one copy.
// Errors (refused connection, failed login, a BaseX error message, a closed
// socket) come back as Status with the server's message. Not thread-safe.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb::bench {

class BaseXSession {
 public:
  static Result<std::unique_ptr<BaseXSession>> Connect(int port, const std::string& user,
                                                       const std::string& password);
  ~BaseXSession();
  BaseXSession(const BaseXSession&) = delete;
  BaseXSession& operator=(const BaseXSession&) = delete;

  // A database command ("CREATE DB ...", "INFO DB", "XQUERY ..."); its result.
  Result<std::string> Command(std::string_view command);

  // Prepares `query` on the server (protocol QUERY); the id for Execute.
  Result<std::string> Prepare(std::string_view query);
  // Evaluates a prepared query and writes its serialized result into *result
  // (protocol EXECUTE; the server parses, compiles and evaluates it each time).
  Status Execute(const std::string& id, std::string* result);
  Status CloseQuery(const std::string& id);

 private:
  explicit BaseXSession(int socket) : socket_(socket) {}
  Status Send(char code, std::string_view first, std::string_view second = {});
  Status ReadString(std::string* out);
  Status ReadByte(char* byte);
  // After a query request's result: the status byte, and the error on failure.
  Status QueryStatus();

  int socket_ = -1;
  std::unique_ptr<char[]> buffer_ = std::make_unique<char[]>(kBufferSize);
  size_t begin_ = 0, end_ = 0;
  static constexpr size_t kBufferSize = 1 << 16;
};

}  // namespace mocapdb::bench
