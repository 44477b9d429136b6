// Database::Compact (spec/format.md section 7.4): a new file with only the
// live extents, made durable, locked, then renamed over the database.
//
// The new file is a temporary made by format/output_file.h in the directory
// of the file the database path resolves to (a symbolic link at the path is
// kept and its target replaced), created with O_EXCL | O_NOFOLLOW (nothing
// planted at a predictable name can be followed), with the database's mode,
// owner and group; any error (ENOSPC included) removes it.
#include <cstring>
#include <map>

#include "engine/database_impl.h"
#include "engine/motion_encoder.h"
#include "engine/superblock.h"
#include "mocapdb/database.h"
#include "mocapdb/output_file.h"

namespace mocapdb {
namespace ff = file_format;
namespace {

// Appends bytes of the old map to the new file, 64-aligned.
class ExtentCopier {
 public:
  explicit ExtentCopier(internal::File& file) : file_(file) {}
  Result<uint64_t> Copy(const std::byte* data, uint64_t length) {
    uint64_t at = tail_;
    MOCAPDB_RETURN_IF_ERROR(file_.WriteAll(at, data, length));
    uint64_t padded = ff::RoundUp64(length);
    if (padded > length) {
      static constexpr std::byte kZeros[64] = {};
      MOCAPDB_RETURN_IF_ERROR(file_.WriteAll(at + length, kZeros, padded - length));
    }
    tail_ += padded;
    return at;
  }
  uint64_t tail() const { return tail_; }

 private:
  internal::File& file_;
  uint64_t tail_ = ff::kDataStart;
};

}  // namespace

Status Database::Compact() {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("Compact"));
  MOCAPDB_RETURN_IF_ERROR(Commit());
  std::vector<std::string> problems;
  Status check = Check(&problems);
  if (!check.ok()) {
    return Status::Corruption(
        "compaction refused, the database has damage (delete the damaged "
        "motions first): " +
        std::string(check.message()));
  }
  const internal::Snapshot& old = *impl_->current();
  const std::byte* base = old.base();
  MOCAPDB_ASSIGN_OR_RETURN(
      OutputTarget target,
      CheckOutputPath(impl_->path, {.overwrite = true, .protected_files = {}}));
  MOCAPDB_ASSIGN_OR_RETURN(TemporaryFile temporary, TemporaryFile::CreateBeside(target));
  internal::File file = internal::File::Adopt(temporary.ReleaseDescriptor(), temporary.path());
  MOCAPDB_RETURN_IF_ERROR(file.TryLockExclusive());
  MOCAPDB_RETURN_IF_ERROR(file.Truncate(0));
  std::vector<unsigned char> zeros(ff::kDataStart, 0);
  MOCAPDB_RETURN_IF_ERROR(file.WriteAll(0, zeros.data(), zeros.size()));
  ExtentCopier copier(file);

  std::map<uint32_t, uint32_t> skeleton_ids;
  std::vector<ff::SkeletonDesc> skeletons;
  std::vector<ff::MotionEntry> entries;
  for (uint64_t i = 0; i < old.motion_count(); ++i) {
    MOCAPDB_ASSIGN_OR_RETURN(internal::MotionAccess access,
                             old.Access(static_cast<uint32_t>(i), /*verify_checksum=*/true));
    ff::MotionEntry entry = access.entry;
    auto [it, added] =
        skeleton_ids.emplace(entry.skeleton_id, static_cast<uint32_t>(skeletons.size()));
    if (added) {
      ff::SkeletonDesc desc = old.skeletons()[entry.skeleton_id];
      MOCAPDB_ASSIGN_OR_RETURN(desc.offset, copier.Copy(base + desc.offset, desc.length));
      skeletons.push_back(desc);
    }
    entry.skeleton_id = it->second;
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t offset,
                             copier.Copy(base + entry.extent_offset, entry.extent_length));
    internal::PlaceEntry(&entry, offset);
    entries.push_back(entry);
  }
  std::vector<ff::SectionDesc> sections;
  for (const ff::SectionDesc& section : old.sections()) {
    ff::SectionDesc desc = section;
    MOCAPDB_ASSIGN_OR_RETURN(desc.name_offset,
                             copier.Copy(base + section.name_offset, section.name_length));
    MOCAPDB_ASSIGN_OR_RETURN(desc.data_offset,
                             copier.Copy(base + section.data_offset, section.data_length));
    sections.push_back(desc);
  }
  MOCAPDB_ASSIGN_OR_RETURN(
      ff::Superblock written,
      internal::WriteMetadata(file, copier.tail(), old.superblock().generation + 1, entries,
                              skeletons, sections));
  // The other slot gets the same state one generation on (spec 7.4): a
  // compacted file has two sound superblocks, as a committed one does.
  MOCAPDB_RETURN_IF_ERROR(internal::RewriteOtherSuperblock(file, written));
  MOCAPDB_RETURN_IF_ERROR(file.SyncAll());
  MOCAPDB_RETURN_IF_ERROR(temporary.Commit(target, /*overwrite=*/true));
  // The new file is locked and named by the path; closing the old one releases its lock.
  file.Renamed(impl_->path);
  MOCAPDB_ASSIGN_OR_RETURN(auto snapshot, internal::LoadSnapshot(file, impl_->current(), true));
  impl_->file = std::move(file);
  impl_->Adopt(std::move(snapshot));
  impl_->batch = std::make_unique<internal::WriteBatch>();
  impl_->batch->tail = impl_->current()->superblock().file_end;
  return Status::Ok();
}

}  // namespace mocapdb
