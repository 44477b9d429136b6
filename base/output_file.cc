#include "mocapdb/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <random>
#include <utility>

#include "base/fault_injection.h"
#include "base/file_kind.h"

namespace mocapdb {
namespace {

std::string Reason(int error) { return std::strerror(error); }

std::string DirectoryOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string BaseNameOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

Status SyncDirectory(const std::string& directory) {
  if (int error = FileFaultPoint(FileOp::kSync)) {
    return Status::IOError(directory + ": fsync: " + Reason(error));
  }
  int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Status::IOError(directory + ": cannot open directory: " + Reason(errno));
  int rc = ::fsync(fd);
  int error = errno;
  ::close(fd);
  if (rc != 0) return Status::IOError(directory + ": fsync: " + Reason(error));
  return Status::Ok();
}

}  // namespace

Result<OutputTarget> CheckOutputPath(const std::string& path, const OutputFileOptions& options) {
  if (path.empty()) return Status::InvalidArgument("empty output path");
  OutputTarget target;
  target.path = path;
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) return Status::IOError(path + ": " + Reason(errno));
    return target;  // a new file
  }
  if (S_ISLNK(st.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path.c_str(), resolved) == nullptr) {
      return Status::InvalidArgument(path + ": a symbolic link whose target cannot be resolved (" +
                                     Reason(errno) + "); not written");
    }
    target.path = resolved;
    if (::stat(target.path.c_str(), &st) != 0) return Status::IOError(path + ": " + Reason(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    return Status::InvalidArgument(path + ": is " + std::string(internal::FileKind(st.st_mode)) +
                                   ", not a regular file; refusing to write it");
  }
  for (const std::string& guarded : options.protected_files) {
    struct stat other;
    if (::stat(guarded.c_str(), &other) == 0 && other.st_dev == st.st_dev &&
        other.st_ino == st.st_ino) {
      return Status::InvalidArgument(path + ": is the database " + guarded +
                                     "; refusing to write over it");
    }
  }
  if (!options.overwrite) {
    return Status::InvalidArgument(path + ": exists; refusing to replace it (--force replaces it)");
  }
  target.exists = true;
  target.mode = st.st_mode & 07777;
  target.owner = st.st_uid;
  target.group = st.st_gid;
  return target;
}

Status WriteOutputFile(const std::string& path, std::string_view bytes,
                       const OutputFileOptions& options) {
  MOCAPDB_ASSIGN_OR_RETURN(OutputTarget target, CheckOutputPath(path, options));
  MOCAPDB_ASSIGN_OR_RETURN(TemporaryFile temporary, TemporaryFile::CreateBeside(target));
  size_t written = 0;
  while (written < bytes.size()) {
    ssize_t n;
    if (int error = FileFaultPoint(FileOp::kWrite)) {
      errno = error;
      n = -1;
    } else {
      n = ::write(temporary.fd(), bytes.data() + written, bytes.size() - written);
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Status::IOError(path + ": write failed: " + Reason(errno));
    written += static_cast<size_t>(n);
  }
  int error = FileFaultPoint(FileOp::kSync);
  if (error == 0 && ::fsync(temporary.fd()) != 0) error = errno;
  if (error != 0) return Status::IOError(path + ": fsync: " + Reason(error));
  return temporary.Commit(target, options.overwrite);
}

Result<TemporaryFile> TemporaryFile::CreateBeside(const OutputTarget& target) {
  const std::string directory = DirectoryOf(target.path);
  const std::string prefix = directory + "/." + BaseNameOf(target.path) + ".tmp-";
  const mode_t mode = target.exists ? target.mode : 0666;
  std::random_device entropy;
  std::mt19937_64 random((uint64_t{entropy()} << 32) ^ entropy() ^ uint64_t(::getpid()));
  for (int attempt = 0; attempt < 64; ++attempt) {
    std::string name = prefix + std::to_string(random() % 1000000000000ull);
    if (int error = FileFaultPoint(FileOp::kCreate)) {
      return Status::IOError(name + ": cannot create: " + Reason(error));
    }
    int fd = ::open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      return Status::IOError(name + ": cannot create a temporary file: " + Reason(errno));
    }
    TemporaryFile file;
    file.fd_ = fd;
    file.path_ = std::move(name);
    if (target.exists) {
      // open() applied the umask; the replaced file's bits come back exactly.
      if (::fchmod(fd, target.mode) != 0) {
        return Status::IOError(file.path_ + ": chmod: " + Reason(errno));
      }
      struct stat st;
      if (::fstat(fd, &st) == 0 && (st.st_uid != target.owner || st.st_gid != target.group)) {
        // Only the owner's group or root may change these; a user replacing
        // another's file keeps the new file as theirs.
        if (::fchown(fd, target.owner, target.group) != 0 && errno != EPERM) {
          return Status::IOError(file.path_ + ": chown: " + Reason(errno));
        }
      }
    }
    return file;
  }
  return Status::IOError(prefix + "*: cannot find a free temporary name");
}

TemporaryFile::~TemporaryFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!path_.empty()) ::unlink(path_.c_str());
}

TemporaryFile::TemporaryFile(TemporaryFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::exchange(other.path_, {})) {}

TemporaryFile& TemporaryFile::operator=(TemporaryFile&& other) noexcept {
  if (this != &other) {
    this->~TemporaryFile();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::exchange(other.path_, {});
  }
  return *this;
}

int TemporaryFile::ReleaseDescriptor() { return std::exchange(fd_, -1); }

Status TemporaryFile::Commit(const OutputTarget& target, bool overwrite) {
  int error = FileFaultPoint(FileOp::kRename);
  if (error == 0) {
    int rc = overwrite ? ::rename(path_.c_str(), target.path.c_str())
                       : ::link(path_.c_str(), target.path.c_str());
    if (rc != 0) error = errno;
  }
  if (error == EEXIST && !overwrite) {
    return Status::InvalidArgument(target.path +
                                   ": exists; refusing to replace it (--force replaces it)");
  }
  if (error != 0) {
    return Status::IOError(path_ + ": cannot " + (overwrite ? "rename" : "link") + " to " +
                           target.path + ": " + Reason(error));
  }
  if (overwrite) {
    path_.clear();  // the name is the target's now
  } else {
    ::unlink(path_.c_str());
    path_.clear();
  }
  return SyncDirectory(DirectoryOf(target.path));
}

}  // namespace mocapdb
