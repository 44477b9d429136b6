#include "engine/file_io.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "base/fault_injection.h"

namespace mocapdb::internal {
namespace {

std::string ErrnoText(int error) { return std::strerror(error); }

}  // namespace

File::~File() { Close(); }

File::File(File&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

void File::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status File::Error(const std::string& what) const {
  int error = errno;
  std::string message = path_ + ": " + what + ": " + ErrnoText(error);
  if (error == ENOENT) return Status::NotFound(message);
  return Status::IOError(message);
}

File File::Adopt(int fd, std::string path) { return File(fd, std::move(path)); }

Result<File> File::Open(const std::string& path, bool writable, bool create) {
  int flags = O_CLOEXEC | (writable ? O_RDWR : O_RDONLY);
  if (writable && create) flags |= O_CREAT;
  // O_NONBLOCK: a FIFO at the path is refused below instead of waiting for a writer.
  flags |= O_NONBLOCK;
  if (writable && create) {
    if (int error = FileFaultPoint(FileOp::kCreate)) {
      return Status::IOError(path + ": cannot open: " + ErrnoText(error));
    }
  }
  int fd = ::open(path.c_str(), flags, 0666);
  if (fd < 0) {
    int error = errno;
    std::string message = path + ": cannot open: " + ErrnoText(error);
    if (error == ENOENT) return Status::NotFound(message);
    return Status::IOError(message);
  }
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::InvalidArgument(path + ": not a regular file");
  }
  // Back to blocking I/O for the regular file (O_NONBLOCK has no effect on one, but keep it plain).
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return File(fd, path);
}

Result<uint64_t> File::Size() const {
  struct stat st;
  if (::fstat(fd_, &st) != 0) return Error("fstat");
  return static_cast<uint64_t>(st.st_size);
}

Result<uint64_t> File::Inode() const {
  struct stat st;
  if (::fstat(fd_, &st) != 0) return Error("fstat");
  return static_cast<uint64_t>(st.st_ino);
}

Result<size_t> File::ReadUpTo(uint64_t offset, void* buffer, size_t length) const {
  size_t done = 0;
  auto* out = static_cast<char*>(buffer);
  while (done < length) {
    ssize_t n = ::pread(fd_, out + done, length - done, static_cast<off_t>(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error("read at offset " + std::to_string(offset + done));
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  return done;
}

Status File::WriteAll(uint64_t offset, const void* data, size_t length) {
  size_t done = 0;
  const auto* in = static_cast<const char*>(data);
  while (done < length) {
    if (int error = FileFaultPoint(FileOp::kWrite)) {
      errno = error;
      return Error("write at offset " + std::to_string(offset + done));
    }
    ssize_t n = ::pwrite(fd_, in + done, length - done, static_cast<off_t>(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return Error("write at offset " + std::to_string(offset + done));
    }
    done += static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status File::SyncData() {
  if (int error = FileFaultPoint(FileOp::kSync)) {
    errno = error;
    return Error("fdatasync");
  }
  if (::fdatasync(fd_) != 0) return Error("fdatasync");
  return Status::Ok();
}

Status File::SyncAll() {
  if (int error = FileFaultPoint(FileOp::kSync)) {
    errno = error;
    return Error("fsync");
  }
  if (::fsync(fd_) != 0) return Error("fsync");
  return Status::Ok();
}

Status File::Truncate(uint64_t length) {
  if (int error = FileFaultPoint(FileOp::kTruncate)) {
    errno = error;
    return Error("ftruncate");
  }
  if (::ftruncate(fd_, static_cast<off_t>(length)) != 0) return Error("ftruncate");
  return Status::Ok();
}

Status File::TryLockExclusive() {
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    if (errno == EWOULDBLOCK) {
      return Status::Busy(path_ +
                          ": another writer has this database open (its write lock is held); "
                          "only one writer at a time");
    }
    return Error("flock");
  }
  return Status::Ok();
}

Result<uint64_t> InodeOfPath(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    int error = errno;
    std::string message = path + ": stat: " + ErrnoText(error);
    if (error == ENOENT) return Status::NotFound(message);
    return Status::IOError(message);
  }
  return static_cast<uint64_t>(st.st_ino);
}

Status SyncParentDirectory(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (int error = FileFaultPoint(FileOp::kSync)) {
    return Status::IOError(parent.string() + ": fsync: " + ErrnoText(error));
  }
  int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    return Status::IOError(parent.string() + ": cannot open directory: " + ErrnoText(errno));
  int rc = ::fsync(fd);
  int error = errno;
  ::close(fd);
  if (rc != 0) return Status::IOError(parent.string() + ": fsync: " + ErrnoText(error));
  return Status::Ok();
}

}  // namespace mocapdb::internal
