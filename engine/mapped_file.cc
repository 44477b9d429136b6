#include "engine/mapped_file.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>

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
  // and one 128-byte entry. The engine knows what it reads: small structures
  // fault in one page each, and bulk reads announce their ranges
  // (WillNeed). Best effort: without it reads are only slower when cold.
  ::madvise(address, reserve, MADV_RANDOM);
  return std::shared_ptr<const MappedFile>(
      new MappedFile(static_cast<const std::byte*>(address), reserve, inode));
}

namespace {

// madvise wants a page-aligned start.
int Advise(const std::byte* data, uint64_t offset, uint64_t length, int advice) {
  static const uint64_t page = uint64_t(::sysconf(_SC_PAGESIZE));
  uint64_t start = offset / page * page;
  return ::madvise(const_cast<std::byte*>(data) + start, length + (offset - start), advice);
}

}  // namespace

void MappedFile::WillNeed(uint64_t offset, uint64_t length) const {
  if (length > 0) Advise(data_, offset, length, MADV_WILLNEED);
}

MappedFile::~MappedFile() { ::munmap(const_cast<std::byte*>(data_), reserved_); }

}  // namespace mocapdb::internal
