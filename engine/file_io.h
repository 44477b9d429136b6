// File: an owned POSIX file descriptor with the few operations the database
// needs, each returning a Status that names the file. Internal to engine/.
// Every call that changes the file passes a fault-injection point
// (format/fault_injection.h) first.
//
// Ownership: a File closes its descriptor on destruction (closing releases an
// flock held through it). Not thread-safe for concurrent writes; pread may be
// called from any thread.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "mocapdb/status.h"

namespace mocapdb::internal {

class File {
 public:
  File() = default;
  ~File();
  File(File&& other) noexcept;
  File& operator=(File&& other) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  // Opens read-only, or read-write (creating it if `create`, mode 0666 minus
  // the umask). A missing file is NotFound; anything but a regular file
  // (a FIFO is not waited on) is InvalidArgument.
  static Result<File> Open(const std::string& path, bool writable, bool create);
  // Takes ownership of an open descriptor of a regular file named `path`.
  static File Adopt(int fd, std::string path);

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

  Result<uint64_t> Size() const;
  Result<uint64_t> Inode() const;
  // Reads up to `length` bytes; returns how many there were.
  Result<size_t> ReadUpTo(uint64_t offset, void* buffer, size_t length) const;
  Status WriteAll(uint64_t offset, const void* data, size_t length);
  Status SyncData();  // fdatasync
  Status SyncAll();   // fsync
  Status Truncate(uint64_t length);
  // flock(LOCK_EX | LOCK_NB): Busy if another open file description holds it.
  Status TryLockExclusive();
  void Close();
  // Records that the file is now named `path` (after a rename).
  void Renamed(std::string path) { path_ = std::move(path); }

 private:
  File(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  Status Error(const std::string& what) const;
  int fd_ = -1;
  std::string path_;
};

// The inode `path` names now (NotFound if it names nothing).
Result<uint64_t> InodeOfPath(const std::string& path);
// fsync of the directory holding `path`, so that a create or rename in it is durable.
Status SyncParentDirectory(const std::string& path);

}  // namespace mocapdb::internal
