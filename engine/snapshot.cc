#include "engine/snapshot.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "engine/directory.h"
#include "format/skeleton_codec.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

template <typename T>
Status ReadTable(const std::byte* base, const ff::TableRef& ref, const std::string& path,
                 const char* name, std::vector<T>* out) {
  if (ref.count == 0) return Status::Ok();
  if (Checksum64(base + ref.offset, ref.length, ChecksumSeed::kTable) != ref.checksum) {
    return Status::Corruption(path + ": offset " + std::to_string(ref.offset) + " (" + name +
                              " table): checksum mismatch");
  }
  out->resize(ref.count);
  std::memcpy(out->data(), base + ref.offset, ref.length);
  return Status::Ok();
}

bool InsideFile(uint64_t offset, uint64_t length, uint64_t file_end) {
  return offset >= ff::kDataStart && offset <= file_end && length <= file_end - offset;
}

}  // namespace

Result<std::unique_ptr<Snapshot>> Snapshot::Create(const std::string& path,
                                                   std::shared_ptr<const MappedFile> map,
                                                   const ff::Superblock& sb,
                                                   std::vector<std::string> superblock_notes,
                                                   bool newer_state_rejected,
                                                   const Snapshot* previous) {
  std::unique_ptr<Snapshot> snapshot(new Snapshot());
  snapshot->path_ = path;
  snapshot->map_ = std::move(map);
  snapshot->sb_ = sb;
  snapshot->superblock_notes_ = std::move(superblock_notes);
  snapshot->newer_state_rejected_ = newer_state_rejected;
  if (sb.file_end > snapshot->map_->reserved()) {
    return Status::IOError(path + ": the mapping is smaller than the committed file");
  }
  const std::byte* base = snapshot->map_->data();
  MOCAPDB_RETURN_IF_ERROR(ReadTable(base, sb.skeletons, path, "skeleton", &snapshot->skeletons_));
  MOCAPDB_RETURN_IF_ERROR(ReadTable(base, sb.sections, path, "section", &snapshot->sections_));
  for (size_t i = 0; i < snapshot->skeletons_.size(); ++i) {
    const ff::SkeletonDesc& desc = snapshot->skeletons_[i];
    if (!InsideFile(desc.offset, desc.length, sb.file_end)) {
      return Status::Corruption(
          path + ": offset " + std::to_string(sb.skeletons.offset + i * sizeof(desc)) +
          " (skeleton table): skeleton " + std::to_string(i) + " lies outside the committed file");
    }
  }
  for (size_t i = 0; i < snapshot->sections_.size(); ++i) {
    const ff::SectionDesc& desc = snapshot->sections_[i];
    if (!InsideFile(desc.name_offset, desc.name_length, sb.file_end) ||
        !InsideFile(desc.data_offset, desc.data_length, sb.file_end) ||
        desc.data_offset % ff::kAlignment != 0 || desc.name_length == 0 ||
        desc.name_length > ff::kMaxSectionNameLength) {
      return Status::Corruption(
          path + ": offset " + std::to_string(sb.sections.offset + i * sizeof(desc)) +
          " (section table): section " + std::to_string(i) + " lies outside the committed file");
    }
  }
  // The directory and the entry table are not read here: a Find reads the
  // one slot page and the one entry page it needs (each checked on its own,
  // spec 6.1), so an open costs the same at 100 motions as at 100,000.
  snapshot->skeleton_cache_.resize(snapshot->skeletons_.size());
  if (previous != nullptr && previous->map_->inode() == snapshot->map_->inode()) {
    std::lock_guard<std::mutex> lock(previous->skeleton_mutex_);
    size_t shared = std::min(previous->skeletons_.size(), snapshot->skeletons_.size());
    for (size_t i = 0; i < shared; ++i) {
      if (std::memcmp(&previous->skeletons_[i], &snapshot->skeletons_[i],
                      sizeof(ff::SkeletonDesc)) == 0) {
        snapshot->skeleton_cache_[i] = previous->skeleton_cache_[i];
      }
    }
  }
  snapshot->section_state_.reset(new std::atomic<uint8_t>[snapshot->sections_.size()]);
  for (size_t i = 0; i < snapshot->sections_.size(); ++i) snapshot->section_state_[i] = 0;
  const uint64_t words = (sb.entries.count + 63) / 64;
  snapshot->entry_good_.reset(new std::atomic<uint64_t>[words]);
  for (uint64_t i = 0; i < words; ++i) snapshot->entry_good_[i] = 0;
  return snapshot;
}

void DestroySnapshot(const SnapshotHolders* snapshot) noexcept {
  delete static_cast<const Snapshot*>(snapshot);
}

ff::MotionEntry Snapshot::RawEntry(uint32_t index) const {
  ff::MotionEntry entry;
  std::memcpy(&entry, base() + EntryFileOffset(index), sizeof(entry));
  return entry;
}

Result<MotionAccess> Snapshot::Access(uint32_t index, bool verify_checksum) const {
  return CheckEntry(RawEntry(index), index, EntryFileOffset(index), base(), Limits(), path_,
                    verify_checksum);
}

Result<MotionAccess> Snapshot::FirstReaderAccess(uint32_t index) const {
  MOCAPDB_ASSIGN_OR_RETURN(MotionAccess access, Access(index, /*verify_checksum=*/true));
  RememberEntryGood(index);
  return access;
}

Status Snapshot::FirstReaderAccess(uint32_t index, MotionAccess* access) const {
  MOCAPDB_ASSIGN_OR_RETURN(*access, FirstReaderAccess(index));
  return Status::Ok();
}

Result<MotionAccess> Snapshot::ReaderAccess(uint32_t index) const {
  if (!EntryKnownGood(index)) return FirstReaderAccess(index);
  // Filled in place and returned by name: every Get runs this, and a
  // MotionAccess built on the stack and copied into the Result stalled on the
  // copy's loads.
  Result<MotionAccess> known(std::in_place);
  ResolveMappedEntry(index, &*known);
  return known;
}

Result<MotionAccess> Snapshot::Find(std::string_view key, bool verify_entries) const {
  uint32_t index = 0;
  MOCAPDB_RETURN_IF_ERROR(FindWith(key, verify_entries, &index));
  if (EntryKnownGood(index)) {
    Result<MotionAccess> known(std::in_place);
    ResolveMappedEntry(index, &*known);
    return known;
  }
  return CheckEntry(RawEntry(index), index, EntryFileOffset(index), base(), Limits(), path_,
                    verify_entries, &key);
}

Status Snapshot::FindIndex(std::string_view key, uint32_t* index) const {
  return FindWith(key, /*verify_entries=*/true, index);
}

Status Snapshot::FindWith(std::string_view key, bool verify_entries, uint32_t* found) const {
  if (sb_.entries.count == 0)
    return Status::NotFound(path_ + ": no motion '" + std::string(key) + "'");
  uint64_t hash = Checksum64(key.data(), key.size(), ChecksumSeed::kKey);
  MOCAPDB_RETURN_IF_ERROR(FetchSlotsFor(hash));
  DirectoryProbe probe(base() + sb_.directory.offset, sb_.directory.count, hash);
  Status damaged;
  uint32_t index = 0;
  while (probe.Next(&index)) {
    if (index >= sb_.entries.count) {
      damaged = Status::Corruption(path_ + ": directory slot names entry " + std::to_string(index) +
                                   " of " + std::to_string(sb_.entries.count));
      continue;
    }
    MOCAPDB_RETURN_IF_ERROR(FetchEntries(index, index + 1, /*whole_small_extents=*/true));
    // Only the two fields that tell a match are read before the entry is
    // known to be this key's (a probe may pass other keys' entries).
    const std::byte* mapped = base() + EntryFileOffset(index);
    uint32_t key_length = 0;
    uint64_t key_hash = 0;
    std::memcpy(&key_length, mapped + offsetof(ff::MotionEntry, key_length), sizeof(key_length));
    std::memcpy(&key_hash, mapped + offsetof(ff::MotionEntry, key_hash), sizeof(key_hash));
    if (key_length != key.size() || key_hash != hash) {
      // The slot (self-checked) carries this key's full 64-bit hash: an entry
      // that disagrees is damaged, not another key (damage is never absence).
      damaged = Status::Corruption(path_ + ": offset " + std::to_string(EntryFileOffset(index)) +
                                   " (motion entry " + std::to_string(index) +
                                   "): damaged; its key hash or length does not match the "
                                   "directory slot that names it for '" +
                                   std::string(key) + "'");
      continue;
    }
    if (EntryKnownGood(index)) {
      if (KnownGoodKey(mapped) != key) continue;
      *found = index;
      return Status::Ok();
    }
    auto access = CheckEntry(RawEntry(index), index, EntryFileOffset(index), base(), Limits(),
                             path_, verify_entries, &key);
    if (access.ok()) {
      if (verify_entries) RememberEntryGood(index);
      *found = index;
      return Status::Ok();
    }
    // A damaged entry may still be this key's: report it rather than NotFound.
    if (!access.status().IsNotFound()) damaged = access.status();
  }
  if (!damaged.ok()) return damaged;
  if (probe.damaged_slots() > 0) {
    uint64_t slot = probe.first_damaged_slot();
    return Status::Corruption(
        path_ + ": offset " +
        std::to_string(sb_.directory.offset + slot * sizeof(ff::DirectorySlot)) +
        " (motion directory slot " + std::to_string(slot) + "): damaged; '" + std::string(key) +
        "' may be stored there");
  }
  return Status::NotFound(path_ + ": no motion '" + std::string(key) + "'");
}

std::span<const std::byte> Snapshot::SkeletonBlob(uint32_t id) const {
  const ff::SkeletonDesc& desc = skeletons_[id];
  return std::span<const std::byte>(base() + desc.offset, desc.length);
}

Result<std::shared_ptr<const Skeleton>> Snapshot::GetSkeleton(uint32_t id) const {
  if (id >= skeletons_.size()) {
    return Status::Corruption(path_ + ": skeleton id " + std::to_string(id) + " does not exist");
  }
  {
    std::lock_guard<std::mutex> lock(skeleton_mutex_);
    if (skeleton_cache_[id] != nullptr) return skeleton_cache_[id];
  }
  const ff::SkeletonDesc& desc = skeletons_[id];
  std::string where =
      path_ + ": offset " + std::to_string(desc.offset) + " (skeleton " + std::to_string(id) + ")";
  MOCAPDB_RETURN_IF_ERROR(map_->Fetch(desc.offset, desc.length));
  std::span<const std::byte> blob = SkeletonBlob(id);
  if (Checksum64(blob.data(), blob.size(), ChecksumSeed::kSkeleton) != desc.checksum) {
    return Status::Corruption(where + ": checksum mismatch");
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::shared_ptr<const Skeleton> skeleton, DecodeSkeleton(blob, where));
  if (skeleton->joint_count() != desc.joint_count ||
      skeleton->translated_joints().size() != desc.translated_count) {
    return Status::Corruption(where + ": joint counts disagree with the skeleton table");
  }
  std::lock_guard<std::mutex> lock(skeleton_mutex_);
  if (skeleton_cache_[id] == nullptr) skeleton_cache_[id] = std::move(skeleton);
  return skeleton_cache_[id];
}

std::string_view Snapshot::SectionName(size_t index) const {
  const ff::SectionDesc& desc = sections_[index];
  return std::string_view(reinterpret_cast<const char*>(base() + desc.name_offset),
                          desc.name_length);
}

Status Snapshot::VerifySection(size_t index) const {
  const ff::SectionDesc& desc = sections_[index];
  std::string_view name = SectionName(index);
  if (Checksum64(name.data(), name.size(), ChecksumSeed::kKey) != desc.name_hash ||
      Checksum64(base() + desc.data_offset, desc.data_length, ChecksumSeed::kSection) !=
          desc.data_checksum) {
    section_state_[index] = 2;
    return Status::Corruption(path_ + ": offset " + std::to_string(desc.data_offset) +
                              " (section " + std::to_string(index) + " '" + std::string(name) +
                              "'): checksum mismatch");
  }
  section_state_[index] = 1;
  return Status::Ok();
}

Result<std::span<const std::byte>> Snapshot::Section(std::string_view name, bool verify) const {
  MOCAPDB_RETURN_IF_ERROR(FetchSections());
  auto it = std::lower_bound(sections_.begin(), sections_.end(), name,
                             [&](const ff::SectionDesc& desc, std::string_view wanted) {
                               return SectionName(&desc - sections_.data()) < wanted;
                             });
  size_t index = static_cast<size_t>(it - sections_.begin());
  if (it == sections_.end() || SectionName(index) != name) {
    // Names are compared before they are verified: a damaged name must not
    // make a stored section look absent (readers treat absent as empty).
    for (size_t i = 0; i < sections_.size(); ++i) {
      const std::string_view stored = SectionName(i);
      if (Checksum64(stored.data(), stored.size(), ChecksumSeed::kKey) != sections_[i].name_hash) {
        return Status::Corruption(path_ + ": offset " + std::to_string(sections_[i].name_offset) +
                                  " (name of section " + std::to_string(i) +
                                  "): checksum mismatch; '" + std::string(name) +
                                  "' may be stored there");
      }
    }
    return Status::NotFound(path_ + ": no section '" + std::string(name) + "'");
  }
  if (!verify) {
    MOCAPDB_RETURN_IF_ERROR(map_->Fetch(it->data_offset, it->data_length));
    return std::span<const std::byte>(base() + it->data_offset, it->data_length);
  }
  uint8_t state = section_state_[index].load();
  if (state == 0) {
    MOCAPDB_RETURN_IF_ERROR(map_->Fetch(it->data_offset, it->data_length));
    MOCAPDB_RETURN_IF_ERROR(VerifySection(index));
  } else if (state == 2) {
    return Status::Corruption(path_ + ": offset " + std::to_string(it->data_offset) +
                              " (section '" + std::string(name) + "'): checksum mismatch");
  }
  return std::span<const std::byte>(base() + it->data_offset, it->data_length);
}

Status Snapshot::CheckDirectory(std::vector<std::string>* problems) const {
  Status first;
  uint64_t capacity = sb_.directory.count;
  const std::byte* slots = base() + sb_.directory.offset;
  uint64_t occupied = 0;
  for (uint64_t i = 0; i < capacity; ++i) {
    ff::DirectorySlot slot;
    std::memcpy(&slot, slots + i * sizeof(slot), sizeof(slot));
    if (slot.entry_plus_one == 0 && slot.key_hash == 0 && slot.check == 0) continue;
    std::string where = path_ + ": offset " +
                        std::to_string(sb_.directory.offset + i * sizeof(slot)) +
                        " (motion directory slot " + std::to_string(i) + "): ";
    std::string problem;
    if (slot.entry_plus_one == 0 ||
        slot.check != ff::SlotCheck(slot.key_hash, slot.entry_plus_one, i)) {
      problem = where + "damaged";
    } else if (slot.entry_plus_one > sb_.entries.count) {
      problem = where + "names a missing entry";
    } else {
      ++occupied;
    }
    if (!problem.empty()) {
      if (first.ok()) first = Status::Corruption(problem);
      if (problems != nullptr) problems->push_back(problem);
    }
  }
  if (first.ok() && occupied != sb_.entries.count) {
    std::string problem = path_ + ": offset " + std::to_string(sb_.directory.offset) +
                          " (motion directory): " + std::to_string(occupied) + " slots for " +
                          std::to_string(sb_.entries.count) + " motions";
    first = Status::Corruption(problem);
    if (problems != nullptr) problems->push_back(problem);
  }
  return first;
}

}  // namespace mocapdb::internal
