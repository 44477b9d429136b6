// Database::Impl: the state behind a Database handle. Internal to engine/;
// see database.h for the contract and spec/format.md for the file.
//
// Readers hold a read-only descriptor and their current snapshot (one hold
// among its counted holders: refs, views and snapshot handles keep older ones,
// and an older one no one holds is freed when Refresh moves on). A writer
// also holds the write lock (flock on its descriptor) and a WriteBatch of
// staged changes whose extents are already appended past the committed end of
// the file.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/file_io.h"
#include "engine/mapped_file.h"
#include "engine/snapshot.h"
#include "format/file_format.h"
#include "mocapdb/database.h"

namespace mocapdb {
namespace internal {

struct PendingSkeleton {
  file_format::SkeletonDesc desc;
  std::vector<std::byte> blob;
};

// Staged changes, keyed by motion key / section name; nullopt = delete.
struct WriteBatch {
  std::map<std::string, std::optional<file_format::MotionEntry>, std::less<>> motions;
  std::map<std::string, std::optional<file_format::SectionDesc>, std::less<>> sections;
  std::vector<PendingSkeleton> skeletons;  // ids follow the committed ones
  uint64_t tail = 0;                       // where the next extent goes

  bool empty() const { return motions.empty() && sections.empty() && skeletons.empty(); }
};

// Reads both superblocks of `file` and builds the snapshot of the newest
// usable one, reusing `previous`'s mapping when it covers the committed end
// of the same inode. A writer refuses a state older than a damaged newer one
// unless `repair`.
Result<std::unique_ptr<Snapshot>> LoadSnapshot(const File& file, const Snapshot* previous,
                                               bool writer, bool repair = false);

// Writes the state of `chosen` as generation chosen.generation + 1 into the
// other slot and syncs: both slots then hold sound superblocks of one state
// (compaction's second superblock; an explicit repair of a damaged slot).
Status RewriteOtherSuperblock(File& file, const file_format::Superblock& chosen);

// Writes the metadata of `committed` + `batch` after batch.tail, syncs, and
// writes the next superblock (spec 7.2). Returns the new superblock.
Result<file_format::Superblock> WriteCommit(File& file, const Snapshot& committed,
                                            const WriteBatch& batch);

// Writes the directory, entry, skeleton and section tables at `base` (a
// multiple of 64 at or after every extent they name), syncs, and writes the
// superblock of `generation`.
Result<file_format::Superblock> WriteMetadata(
    File& file, uint64_t base, uint64_t generation,
    const std::vector<file_format::MotionEntry>& entries,
    const std::vector<file_format::SkeletonDesc>& skeletons,
    const std::vector<file_format::SectionDesc>& sections);

// A fresh, empty database in `file` (of size 0): generation 1.
Status InitializeDatabase(File& file);

}  // namespace internal

struct Database::Impl {
  std::string path;
  bool read_only = true;
  bool remote = false;  // path is a URL (spec/remote.md); `file` stays closed
  RemoteOptions remote_options;
  std::shared_ptr<internal::RemoteCounters> remote_counters;  // for a URL
  internal::File file;
  internal::SnapshotPin current_state;          // never empty once opened
  std::unique_ptr<internal::WriteBatch> batch;  // writers only

  const internal::Snapshot* current() const { return internal::SnapshotOf(current_state); }
  // Makes `snapshot` the current state; the one before is dropped by this
  // Database (freed now if no one else holds it).
  void Adopt(std::unique_ptr<internal::Snapshot> snapshot) {
    current_state = internal::SnapshotPin(snapshot.release());
  }
  Status RequireWriter(const char* operation) const;
  // The checked entry behind a MotionRef, into *access (see
  // Snapshot::ReaderAccess).
  Status AccessOf(const MotionRef& motion, internal::MotionAccess* access) const;
  // The checked column behind a view of joint `index` (or of translation
  // slot `index`) over `frames`.
  Status ViewColumn(const MotionRef& motion, uint32_t index, bool translation, FrameRange frames,
                    internal::ColumnRef* ref) const;
  // Put, with the record of the lossy motion `motion` was decoded from when a
  // relayout encodes it lossy again (else null).
  Status StageMotion(std::string_view key, const Motion& motion, const Layout& layout, bool replace,
                     std::span<const std::string> warnings,
                     const file_format::LossyRecord* inherited);
};

}  // namespace mocapdb
