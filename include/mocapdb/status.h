// Status and Result<T>: the one error vocabulary of mocapdb.
//
// Every fallible operation of the public API returns a Status or a Result<T>;
// no exception crosses the API. An ok Status holds no allocation, so returning
// one on a hot path is as cheap as returning a pointer. Messages say what is
// wrong and where: "006_02.bvh:41:17: expected 3 numbers after OFFSET" for
// text input, "db.mocap: offset 8192 (motion directory): checksum mismatch"
// for a damaged database.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace mocapdb {

class Status {
 public:
  enum class Code {
    kOk = 0,
    kNotFound,
    kCorruption,
    kInvalidArgument,
    kIOError,
    kNotSupported,
    kBusy,               // another writer holds the database lock
    kResourceExhausted,  // a configured budget (memory, time) ran out
  };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status NotFound(std::string_view msg) { return Status(Code::kNotFound, msg); }
  static Status Corruption(std::string_view msg) { return Status(Code::kCorruption, msg); }
  static Status InvalidArgument(std::string_view msg) {
    return Status(Code::kInvalidArgument, msg);
  }
  static Status IOError(std::string_view msg) { return Status(Code::kIOError, msg); }
  static Status NotSupported(std::string_view msg) { return Status(Code::kNotSupported, msg); }
  static Status Busy(std::string_view msg) { return Status(Code::kBusy, msg); }
  static Status ResourceExhausted(std::string_view msg) {
    return Status(Code::kResourceExhausted, msg);
  }

  bool ok() const { return state_ == nullptr; }
  Code code() const { return state_ ? state_->code : Code::kOk; }
  bool IsNotFound() const { return code() == Code::kNotFound; }
  bool IsCorruption() const { return code() == Code::kCorruption; }
  bool IsInvalidArgument() const { return code() == Code::kInvalidArgument; }
  bool IsIOError() const { return code() == Code::kIOError; }
  bool IsNotSupported() const { return code() == Code::kNotSupported; }
  bool IsBusy() const { return code() == Code::kBusy; }
  bool IsResourceExhausted() const { return code() == Code::kResourceExhausted; }

  // The message alone, without the code name; empty when ok.
  std::string_view message() const {
    return state_ ? std::string_view(state_->message) : std::string_view();
  }
  // "Corruption: <message>", or "OK".
  std::string ToString() const;

  // A copy of this status with "context: " put before the message.
  Status WithContext(std::string_view context) const;

 private:
  struct State {
    Code code;
    std::string message;
  };
  Status(Code code, std::string_view msg)
      : state_(std::make_shared<const State>(State{code, std::string(msg)})) {}

  std::shared_ptr<const State> state_;
};

// Result<T> holds either a value or a non-ok Status.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  // The value made in place, for a large T filled through operator* (no copy).
  template <typename... Args>
  explicit Result(std::in_place_t, Args&&... args)
      : value_(std::in_place, std::forward<Args>(args)...) {}
  Result(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
    if (status_.ok()) status_ = Status::InvalidArgument("Result built from an ok Status");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }

  // REQUIRES: ok().
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace mocapdb

// Returns the Status of an expression from the enclosing function when it is not ok.
#define MOCAPDB_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::mocapdb::Status mocapdb_status_ = (expr);        \
    if (!mocapdb_status_.ok()) return mocapdb_status_; \
  } while (0)

#define MOCAPDB_CONCAT_INNER(a, b) a##b
#define MOCAPDB_CONCAT(a, b) MOCAPDB_CONCAT_INNER(a, b)
// MOCAPDB_ASSIGN_OR_RETURN(auto x, Foo()); declares x from an ok Result or returns its Status.
#define MOCAPDB_ASSIGN_OR_RETURN(decl, expr)                   \
  auto MOCAPDB_CONCAT(mocapdb_result_, __LINE__) = (expr);     \
  if (!MOCAPDB_CONCAT(mocapdb_result_, __LINE__).ok())         \
    return MOCAPDB_CONCAT(mocapdb_result_, __LINE__).status(); \
  decl = std::move(MOCAPDB_CONCAT(mocapdb_result_, __LINE__)).value()
