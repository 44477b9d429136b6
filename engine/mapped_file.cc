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
  // No read-around: a fault reads its own page, not the device's readahead
  // window around it (8 MiB on some disks, all of it waited for). Reads that
  // know their bytes ask for them (engine/read_advice.h; the directory is
  // populated at open). Advice only: a refusal changes no result.
  ::madvise(address, reserve, MADV_RANDOM);
  return std::shared_ptr<const MappedFile>(
      new MappedFile(static_cast<const std::byte*>(address), reserve, inode));
}

namespace {

#ifndef MADV_POPULATE_READ
constexpr int MADV_POPULATE_READ = 22;  // Linux 5.14
#endif

// madvise wants a page-aligned start.
int Advise(const std::byte* data, uint64_t offset, uint64_t length, int advice) {
  static const uint64_t page = uint64_t(::sysconf(_SC_PAGESIZE));
  uint64_t start = offset / page * page;
  return ::madvise(const_cast<std::byte*>(data) + start, length + (offset - start), advice);
}

}  // namespace

void MappedFile::Populate(uint64_t offset, uint64_t length) const {
  if (length == 0) return;
  if (Advise(data_, offset, length, MADV_POPULATE_READ) != 0) WillNeed(offset, length);
}

void MappedFile::WillNeed(uint64_t offset, uint64_t length) const {
  if (length > 0) Advise(data_, offset, length, MADV_WILLNEED);
}

MappedFile::~MappedFile() { ::munmap(const_cast<std::byte*>(data_), reserved_); }

}  // namespace mocapdb::internal
