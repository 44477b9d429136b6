// MappedFile: the RAII owner of one read-only shared mapping of a database
// file. Internal to engine/.
//
// The mapping reserves more address space than the file has (spec 6.1):
// commits only append, so bytes a later commit writes become readable through
// the same mapping once the file has grown past them. Reading beyond the
// file's current size faults (SIGBUS), so callers read only below a committed
// file_end they checked against the size. The memory is read-only and stays
// valid until the MappedFile is destroyed, even after the descriptor is closed
// or the file renamed over. Thread-safe to read.
//
// The mapping does no read-around (MADV_RANDOM): a first touch of a page reads
// that page alone. A Get whose bytes are not mapped reads them with pread
// through the mapping's own descriptor of the file, or announces the ranges
// it reads first (engine/read_advice.h), so that they are read in few
// requests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include "engine/file_io.h"
#include "engine/remote_file.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

class MappedFile {
 public:
  // The least address space a mapping reserves.
  static constexpr uint64_t kMinReservedBytes = uint64_t{16} << 20;
  // Maps `file` (of current size `file_size` > 0) reserving twice its size
  // (at least kMinReservedBytes), rounded up to a power of two.
  static Result<std::shared_ptr<const MappedFile>> Map(const File& file, uint64_t file_size);
  // The region of a file read by URL (read-only; never grows).
  static std::shared_ptr<const MappedFile> OverRemote(std::shared_ptr<RemoteFile> remote);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const std::byte* data() const { return data_; }
  // Bytes of address space reserved; only bytes below the file size may be read.
  uint64_t reserved() const { return reserved_; }
  uint64_t inode() const { return inode_; }
  // The file read by URL behind the region, or null for a local file.
  RemoteFile* remote() const { return remote_.get(); }
  // Makes file bytes [offset, offset + length) readable: a no-op for a local
  // file; for a URL, fetches what is absent (RemoteFile::Fetch).
  Status Fetch(uint64_t offset, uint64_t length) const {
    return remote_ == nullptr ? Status::Ok() : remote_->Fetch(offset, length);
  }
  // A read-only descriptor of the mapped file, the mapping's own (a copy of
  // the one it was mapped from, so it names the same file after a rename
  // over it); not open if the copy was refused (EMFILE) or the region has no
  // local file behind it, which only leaves cold reads on the map. pread from
  // any thread.
  const File& file() const { return file_; }

 private:
  MappedFile(const std::byte* data, uint64_t reserved, uint64_t inode, File file = File())
      : data_(data), reserved_(reserved), inode_(inode), file_(std::move(file)) {}
  const std::byte* data_;
  uint64_t reserved_;
  uint64_t inode_;
  std::shared_ptr<RemoteFile> remote_;  // owns the region when set
  File file_;
};

}  // namespace mocapdb::internal
