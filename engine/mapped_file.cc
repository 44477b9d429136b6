#include "engine/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <utility>

namespace mocapdb::internal {

Result<std::shared_ptr<const MappedFile>> MappedFile::Map(const File& file, uint64_t file_size) {
  // In proportion to the file, so that a small database opens under a tight
  // address-space limit (ulimit -v); a file that outgrows the reservation is
  // mapped again (spec 6.2), at most once per doubling.
  uint64_t reserve = std::bit_ceil(std::max(kMinReservedBytes, 2 * file_size));
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t inode, file.Inode());
  void* address = ::mmap(nullptr, reserve, PROT_READ, MAP_SHARED, file.fd(), 0);
  if (address == MAP_FAILED) {
    return Status::IOError(file.path() + ": mmap of " + std::to_string(reserve) +
                           " bytes: " + std::strerror(errno));
  }
  // No read-around on a fault: the kernel would read the device's whole
  // read-ahead window around every cold page touched (8 MiB on this project's
  // disks), so a Find over a large file read megabytes for one 16-byte slot
  // and one 128-byte entry. Small structures fault in one page each, and a Get
  // whose bytes are not mapped reads them with pread or announces the exact
  // ranges it reads (engine/read_advice.h). Advice only: a refusal changes no
  // result.
  ::madvise(address, reserve, MADV_RANDOM);
  // A copy of the descriptor, so that a cold read can pread the very file
  // this maps for as long as the mapping lives (the database may close or
  // replace its own descriptor first).
  const int fd = ::fcntl(file.fd(), F_DUPFD_CLOEXEC, 0);
  File own = fd >= 0 ? File::Adopt(fd, file.path()) : File();
  return std::shared_ptr<const MappedFile>(
      new MappedFile(static_cast<const std::byte*>(address), reserve, inode, std::move(own)));
}

std::shared_ptr<const MappedFile> MappedFile::OverRemote(std::shared_ptr<RemoteFile> remote) {
  auto map = std::shared_ptr<MappedFile>(new MappedFile(remote->data(), remote->length(), 0));
  map->remote_ = std::move(remote);
  return map;
}

MappedFile::~MappedFile() {
  if (remote_ == nullptr) ::munmap(const_cast<std::byte*>(data_), reserved_);
}

}  // namespace mocapdb::internal
