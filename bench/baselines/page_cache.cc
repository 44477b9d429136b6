#include "bench/baselines/page_cache.h"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace mocapdb::bench {
namespace {

Status ErrnoStatus(const std::string& file, std::string_view what) {
  return Status::IOError(file + ": " + std::string(what) + ": " + std::strerror(errno));
}

}  // namespace

Status DropPageCache(const std::vector<std::string>& files) {
  for (const std::string& file : files) {
    int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return ErrnoStatus(file, "open");
    bool ok = ::fdatasync(fd) == 0 && ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) == 0;
    Status status = ok ? Status::Ok() : ErrnoStatus(file, "fdatasync/posix_fadvise");
    ::close(fd);
    MOCAPDB_RETURN_IF_ERROR(status);
  }
  return Status::Ok();
}

Result<double> ResidentFraction(const std::vector<std::string>& files) {
  uint64_t pages = 0;
  uint64_t resident = 0;
  const long page = ::sysconf(_SC_PAGESIZE);
  for (const std::string& file : files) {
    int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return ErrnoStatus(file, "open");
    struct stat info {};
    if (::fstat(fd, &info) != 0 || info.st_size == 0) {
      ::close(fd);
      continue;
    }
    size_t length = size_t(info.st_size);
    void* map = ::mmap(nullptr, length, PROT_READ, MAP_SHARED, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) return ErrnoStatus(file, "mmap");
    std::vector<unsigned char> flags((length + page - 1) / page);
    int code = ::mincore(map, length, flags.data());
    ::munmap(map, length);
    if (code != 0) return ErrnoStatus(file, "mincore");
    pages += flags.size();
    for (unsigned char flag : flags) resident += flag & 1;
  }
  return pages == 0 ? 0.0 : double(resident) / double(pages);
}

Status CheckColdRunsPossible(const std::string& directory) {
  struct statfs info {};
  if (::statfs(directory.c_str(), &info) != 0) return ErrnoStatus(directory, "statfs");
  if (info.f_type == TMPFS_MAGIC || info.f_type == RAMFS_MAGIC) {
    return Status::NotSupported(directory +
                                " is on tmpfs/ramfs: its pages cannot be dropped (set "
                                "MOCAPDB_BENCH_DIR to a directory on disk)");
  }
  std::string probe = directory + "/cold-probe";
  {
    std::ofstream out(probe, std::ios::binary);
    std::string block(1 << 20, 'x');
    out.write(block.data(), std::streamsize(block.size()));
  }
  Status dropped = DropPageCache({probe});
  Result<double> resident = ResidentFraction({probe});
  std::error_code ignored;
  std::filesystem::remove(probe, ignored);
  MOCAPDB_RETURN_IF_ERROR(dropped);
  MOCAPDB_RETURN_IF_ERROR(resident.status());
  if (*resident > 0.1) {
    return Status::NotSupported("posix_fadvise(DONTNEED) left " +
                                std::to_string(int(*resident * 100)) +
                                "% of a probe file cached in " + directory);
  }
  return Status::Ok();
}

}  // namespace mocapdb::bench
