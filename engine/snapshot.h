// Snapshot: one committed generation of a database file as seen through a
// mapping: the chosen superblock, the (verified) skeleton and section tables,
// and lookups in the mapped directory and entry table. Internal to engine/.
//
// Lifetime: counted (SnapshotHolders, include/mocapdb/database_snapshot.h).
// The Database holds its current Snapshot; MotionRefs, views, Samplers,
// DatabaseSnapshots and PhaseIndexes hold the one they came from. The last
// holder to go deletes it, which drops its share of the mapping (unmapped
// when no Snapshot uses it). A Snapshot needs nothing from the Database or
// its descriptor. Thread safety: every method is const and safe from any
// number of threads (the skeleton cache takes a mutex; section verification
// uses atomics).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/file_io.h"
#include "engine/mapped_file.h"
#include "engine/motion_access.h"
#include "format/file_format.h"
#include "mocapdb/database_snapshot.h"
#include "mocapdb/skeleton.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

class Snapshot : public SnapshotHolders {
 public:
  // Builds the snapshot of `sb` (already validated against the file size)
  // over `map`; verifies the skeleton and section tables. `previous` (may be
  // null) lends its decoded skeletons when blobs are shared.
  static Result<std::unique_ptr<Snapshot>> Create(const std::string& path,
                                                  std::shared_ptr<const MappedFile> map,
                                                  const file_format::Superblock& sb,
                                                  std::vector<std::string> superblock_notes,
                                                  bool newer_state_rejected,
                                                  const Snapshot* previous);

  const std::string& path() const { return path_; }
  const file_format::Superblock& superblock() const { return sb_; }
  const std::shared_ptr<const MappedFile>& map() const { return map_; }
  const std::byte* base() const { return map_->data(); }
  uint64_t motion_count() const { return sb_.entries.count; }
  // Superblock slots that were not used, with their reasons.
  const std::vector<std::string>& superblock_notes() const { return superblock_notes_; }
  bool newer_state_rejected() const { return newer_state_rejected_; }

  // The motion stored under `key`: NotFound, or Corruption if a damaged slot
  // or entry was in the way. Without verify_entries an entry whose checksum
  // fails but whose key is readable is still found (to let Delete remove it).
  Result<MotionAccess> Find(std::string_view key, bool verify_entries = true) const;
  // Find for a reader, as the entry's index (Database::Find runs this on every
  // lookup: nothing to copy out, and ResolveMappedEntry inlines into the
  // caller). The entry is verified in full the first time, and known good
  // after an Ok.
  Status FindIndex(std::string_view key, uint32_t* index) const;
  // *access for entry `index`, read from the map. REQUIRES: the entry is
  // known good (ReaderAccess or FindIndex accepted it).
  void ResolveMappedEntry(uint32_t index, MotionAccess* access) const {
    std::memcpy(&access->entry, base() + EntryFileOffset(index), sizeof(access->entry));
    ResolveCheckedEntryInPlace(index, base(), path_, access);
  }
  // The checked motion at `index`; REQUIRES index < motion_count().
  Result<MotionAccess> Access(uint32_t index, bool verify_checksum) const;
  // The motion at `index` for a reader: checked in full (checksum included)
  // the first time, then remembered as good for the life of this snapshot
  // (committed entries are never rewritten in place), so later reads of it
  // skip the checks. REQUIRES index < motion_count().
  Result<MotionAccess> ReaderAccess(uint32_t index) const;
  // The same into *access, for the calls made per read (Get, Sample): a known
  // good entry is copied from the map straight into place, no Result filled
  // and copied out.
  Status ReaderAccess(uint32_t index, MotionAccess* access) const {
    if (!EntryKnownGood(index)) return FirstReaderAccess(index, access);
    ResolveMappedEntry(index, access);
    return Status::Ok();
  }
  // The raw entry bytes at `index` (unchecked), for copying forward at commit.
  file_format::MotionEntry RawEntry(uint32_t index) const;
  uint64_t EntryFileOffset(uint32_t index) const {
    return sb_.entries.offset + uint64_t{index} * sizeof(file_format::MotionEntry);
  }

  std::span<const file_format::SkeletonDesc> skeletons() const { return skeletons_; }
  std::span<const file_format::SectionDesc> sections() const { return sections_; }
  // The decoded skeleton `id`, cached; Corruption if its blob is damaged.
  Result<std::shared_ptr<const Skeleton>> GetSkeleton(uint32_t id) const;
  std::span<const std::byte> SkeletonBlob(uint32_t id) const;

  // The section named `name`: NotFound, or its bytes, verified unless `verify`
  // is false (a section that checks its own parts).
  Result<std::span<const std::byte>> Section(std::string_view name, bool verify = true) const;
  std::string_view SectionName(size_t index) const;
  // Verifies section `index` now (whatever its cached state).
  Status VerifySection(size_t index) const;

  // Verifies the directory slots: every occupied slot's check and entry index.
  Status CheckDirectory(std::vector<std::string>* problems) const;

  // For a file read by URL (engine/snapshot_fetch.cc; no-ops for a local
  // file), fetched before they are read so that a failure is a Status:
  // the first directory slots a lookup of `key_hash` probes; the entries
  // [begin, end) and their extents' heads (key, constants, fragment table;
  // with whole_small_extents, the whole extent of a motion of up to 512 KiB,
  // for a lookup that a Get is likely to follow); the section names.
  Status FetchSlotsFor(uint64_t key_hash) const;
  Status FetchEntries(uint32_t begin, uint32_t end, bool whole_small_extents) const;
  Status FetchSections() const;

 private:
  Snapshot() = default;
  Status FindWith(std::string_view key, bool verify_entries, uint32_t* found) const;
  // ReaderAccess of an entry not yet known good: checked in full, remembered.
  Result<MotionAccess> FirstReaderAccess(uint32_t index) const;
  Status FirstReaderAccess(uint32_t index, MotionAccess* access) const;
  // The key of a known-good entry at `mapped` (its bytes in the map).
  std::string_view KnownGoodKey(const std::byte* mapped) const {
    uint64_t extent_offset = 0;
    uint32_t key_offset = 0;
    uint32_t key_length = 0;
    std::memcpy(&extent_offset, mapped + offsetof(file_format::MotionEntry, extent_offset), 8);
    std::memcpy(&key_offset, mapped + offsetof(file_format::MotionEntry, key_offset), 4);
    std::memcpy(&key_length, mapped + offsetof(file_format::MotionEntry, key_length), 4);
    return std::string_view(reinterpret_cast<const char*>(base() + extent_offset + key_offset),
                            key_length);
  }
  EntryLimits Limits() const {
    return EntryLimits{sb_.file_end, skeletons_.size(), skeletons_.data()};
  }

  std::string path_;
  std::shared_ptr<const MappedFile> map_;
  file_format::Superblock sb_;
  std::vector<std::string> superblock_notes_;
  bool newer_state_rejected_ = false;
  std::vector<file_format::SkeletonDesc> skeletons_;
  std::vector<file_format::SectionDesc> sections_;
  mutable std::mutex skeleton_mutex_;
  mutable std::vector<std::shared_ptr<const Skeleton>> skeleton_cache_;
  // Per section: 0 not yet verified, 1 good, 2 damaged.
  mutable std::unique_ptr<std::atomic<uint8_t>[]> section_state_;
  // One bit per entry: checked in full and found good.
  bool EntryKnownGood(uint32_t index) const {
    return (entry_good_[index / 64].load(std::memory_order_relaxed) >> (index % 64)) & 1;
  }
  void RememberEntryGood(uint32_t index) const {
    entry_good_[index / 64].fetch_or(uint64_t{1} << (index % 64), std::memory_order_relaxed);
  }
  mutable std::unique_ptr<std::atomic<uint64_t>[]> entry_good_;
};

// The Snapshot a pin holds (null for none).
inline const Snapshot* SnapshotOf(const SnapshotPin& pin) {
  return static_cast<const Snapshot*>(pin.get());
}

}  // namespace mocapdb::internal
