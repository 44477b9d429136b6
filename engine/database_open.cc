// Database::Open and Refresh: choosing a committed state and mapping it
// (spec/format.md sections 6.1, 6.2 and 7.1).
#include <algorithm>
#include <utility>
#include <vector>

#include "engine/database_impl.h"
#include "engine/http_range_client.h"
#include "engine/remote_open.h"
#include "engine/stale_temporaries.h"
#include "engine/superblock.h"
#include "mocapdb/database.h"

namespace mocapdb {
namespace internal {
namespace ff = file_format;

Result<std::unique_ptr<Snapshot>> LoadSnapshot(const File& file, const Snapshot* previous,
                                               bool writer, bool repair) {
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t size, file.Size());
  if (size == 0) {
    return Status::Corruption(file.path() + ": the file is empty (not a mocapdb database)");
  }
  SuperblockChoice choice = ChooseSuperblock(file, size);
  if (!choice.chosen) return choice.error.WithContext(file.path());
  if (writer && choice.newer_state_rejected && !repair) {
    std::string reasons;
    for (const std::string& note : choice.rejections) reasons += "; " + note;
    return Status::Corruption(
        file.path() +
        ": a newer committed state is damaged; refusing to write over it (reading works; "
        "`mocapdb check --repair` gives the newer state up and continues from generation " +
        std::to_string(choice.chosen->generation) + ")" + reasons);
  }
  const ff::Superblock& sb = *choice.chosen;
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t inode, file.Inode());
  std::shared_ptr<const MappedFile> map;
  if (previous != nullptr && previous->map()->inode() == inode &&
      sb.file_end <= previous->map()->reserved()) {
    map = previous->map();
  } else {
    // The size was taken before the superblocks were read; a commit may have grown the file since.
    MOCAPDB_ASSIGN_OR_RETURN(map, MappedFile::Map(file, std::max(size, sb.file_end)));
  }
  return Snapshot::Create(file.path(), std::move(map), sb, std::move(choice.rejections),
                          choice.newer_state_rejected, previous);
}

Status InitializeDatabase(File& file) {
  ff::Superblock sb;
  sb.generation = 1;
  sb.file_end = ff::kDataStart;
  sb.live_bytes = ff::kDataStart;
  SealSuperblock(&sb);
  std::vector<unsigned char> zeros(ff::kDataStart, 0);
  MOCAPDB_RETURN_IF_ERROR(file.WriteAll(0, zeros.data(), zeros.size()));
  MOCAPDB_RETURN_IF_ERROR(WriteSuperblock(file, sb));
  MOCAPDB_RETURN_IF_ERROR(file.SyncData());
  return SyncParentDirectory(file.path());
}

Status RewriteOtherSuperblock(File& file, const ff::Superblock& chosen) {
  ff::Superblock twin = chosen;
  twin.generation += 1;
  SealSuperblock(&twin);
  MOCAPDB_RETURN_IF_ERROR(WriteSuperblock(file, twin));
  return file.SyncData();
}

namespace {

// Opens `path` for writing and takes its lock, making sure the lock is on the
// inode the path names (compaction renames a new file over the old one).
Result<File> OpenLocked(const std::string& path, bool create) {
  constexpr int kAttempts = 8;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    MOCAPDB_ASSIGN_OR_RETURN(File file, File::Open(path, /*writable=*/true, create));
    MOCAPDB_RETURN_IF_ERROR(file.TryLockExclusive());
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t locked, file.Inode());
    auto named = InodeOfPath(path);
    if (named.ok() && *named == locked) return file;
  }
  return Status::Busy(path + ": the file keeps being replaced while opening it for writing");
}

// Whether `file` holds nothing but the zeros InitializeDatabase writes before
// the first superblock: a creation that was killed (or never begun).
Result<bool> NeverInitialized(const File& file) {
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t size, file.Size());
  if (size > ff::kDataStart) return false;
  std::vector<unsigned char> bytes(size);
  MOCAPDB_ASSIGN_OR_RETURN(size_t got, file.ReadUpTo(0, bytes.data(), bytes.size()));
  return std::all_of(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(got),
                     [](unsigned char b) { return b == 0; });
}

}  // namespace

}  // namespace internal

Result<std::unique_ptr<Database>> Database::Open(const std::string& path,
                                                 const OpenOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = options.read_only;
  if (internal::IsDatabaseUrl(path)) {
    if (!options.read_only) {
      return Status::NotSupported(path +
                                  ": a database read by URL is read-only; write to its local "
                                  "file and put that on the server");
    }
    impl->remote = true;
    impl->remote_options = options.remote;
    impl->remote_counters = std::make_shared<internal::RemoteCounters>();
    MOCAPDB_ASSIGN_OR_RETURN(
        auto remote, internal::RemoteFile::Open(path, options.remote, impl->remote_counters));
    MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                             internal::LoadRemoteSnapshot(std::move(remote), nullptr));
    impl->Adopt(std::move(snapshot));
    return std::unique_ptr<Database>(new Database(std::move(impl)));
  }
  if (options.read_only) {
    MOCAPDB_ASSIGN_OR_RETURN(impl->file, internal::File::Open(path, false, false));
  } else {
    MOCAPDB_ASSIGN_OR_RETURN(impl->file, internal::OpenLocked(path, options.create_if_missing));
    // Under the write lock no compaction of this file is running: what one
    // left behind is stale (a killed compaction leaves a file the database's size).
    internal::RemoveStaleTemporaries(path);
    MOCAPDB_ASSIGN_OR_RETURN(bool never_initialized, internal::NeverInitialized(impl->file));
    if (never_initialized && options.create_if_missing) {
      MOCAPDB_RETURN_IF_ERROR(internal::InitializeDatabase(impl->file));
    }
  }
  MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                           internal::LoadSnapshot(impl->file, nullptr, !options.read_only));
  if (!options.read_only) {
    uint64_t file_end = snapshot->superblock().file_end;
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t size, impl->file.Size());
    // Bytes after the committed end belong to a write that never committed.
    if (size > file_end) MOCAPDB_RETURN_IF_ERROR(impl->file.Truncate(file_end));
    impl->batch = std::make_unique<internal::WriteBatch>();
    impl->batch->tail = file_end;
  }
  impl->Adopt(std::move(snapshot));
  return std::unique_ptr<Database>(new Database(std::move(impl)));
}

Status Database::RepairSuperblocks(const std::string& path, std::vector<std::string>* repaired) {
  MOCAPDB_ASSIGN_OR_RETURN(internal::File file, internal::OpenLocked(path, /*create=*/false));
  MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                           internal::LoadSnapshot(file, nullptr, /*writer=*/true, /*repair=*/true));
  if (snapshot->superblock_notes().empty()) return Status::Ok();
  // The slot that is not the chosen one is damaged (or names a state the file
  // cannot back): the chosen state, one generation on, replaces it. Bytes
  // after the chosen state's end are left for the next writer to cut.
  MOCAPDB_RETURN_IF_ERROR(internal::RewriteOtherSuperblock(file, snapshot->superblock()));
  if (repaired != nullptr) {
    for (const std::string& note : snapshot->superblock_notes()) {
      repaired->push_back(note + "; rewritten with generation " +
                          std::to_string(snapshot->superblock().generation + 1) +
                          " of the intact state");
    }
  }
  return Status::Ok();
}

Status Database::Refresh() {
  if (!impl_->read_only) return Status::Ok();  // the writer's state is always the latest
  if (impl_->remote) {
    // A new version on the server (another validator) is opened afresh; the
    // same one keeps the current state and its cached blocks. One round trip.
    MOCAPDB_ASSIGN_OR_RETURN(
        auto remote,
        internal::RemoteFile::Open(impl_->path, impl_->remote_options, impl_->remote_counters));
    const internal::RemoteFile* open = impl_->current()->map()->remote();
    if (open != nullptr && open->validator() == remote->validator()) return Status::Ok();
    MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                             internal::LoadRemoteSnapshot(std::move(remote), impl_->current()));
    impl_->Adopt(std::move(snapshot));
    return Status::Ok();
  }
  auto named = internal::InodeOfPath(impl_->path);
  if (!named.ok()) return named.status();
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t open_inode, impl_->file.Inode());
  if (*named != open_inode) {
    MOCAPDB_ASSIGN_OR_RETURN(internal::File file, internal::File::Open(impl_->path, false, false));
    MOCAPDB_ASSIGN_OR_RETURN(auto snapshot, internal::LoadSnapshot(file, impl_->current(), false));
    impl_->file = std::move(file);
    impl_->Adopt(std::move(snapshot));
    return Status::Ok();
  }
  MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                           internal::LoadSnapshot(impl_->file, impl_->current(), false));
  if (snapshot->superblock().generation == impl_->current()->superblock().generation &&
      snapshot->map() == impl_->current()->map()) {
    return Status::Ok();
  }
  impl_->Adopt(std::move(snapshot));
  return Status::Ok();
}

}  // namespace mocapdb
