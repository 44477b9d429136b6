#include "engine/mapped_file.h"

#include <sys/mman.h>

#include <bit>
#include <cerrno>
#include <cstring>

namespace mocapdb::internal {

Result<std::shared_ptr<const MappedFile>> MappedFile::Map(const File& file, uint64_t file_size) {
  constexpr uint64_t kMinReserve = uint64_t{1} << 30;
  uint64_t reserve = std::bit_ceil(file_size < kMinReserve / 2 ? kMinReserve : 2 * file_size);
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t inode, file.Inode());
  void* address = ::mmap(nullptr, reserve, PROT_READ, MAP_SHARED, file.fd(), 0);
  if (address == MAP_FAILED) {
    return Status::IOError(file.path() + ": mmap of " + std::to_string(reserve) +
                           " bytes: " + std::strerror(errno));
  }
  return std::shared_ptr<const MappedFile>(
      new MappedFile(static_cast<const std::byte*>(address), reserve, inode));
}

MappedFile::~MappedFile() { ::munmap(const_cast<std::byte*>(data_), reserved_); }

}  // namespace mocapdb::internal
