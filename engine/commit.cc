// The commit protocol of spec/format.md section 7.2: new metadata appended
// after the staged extents, fdatasync, the next superblock, fdatasync.
#include <algorithm>
#include <cstring>
#include <string_view>

#include "engine/database_impl.h"
#include "engine/directory.h"
#include "engine/superblock.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// Appends tables 64-aligned to one buffer that is written at `base`.
class MetadataWriter {
 public:
  explicit MetadataWriter(uint64_t base) : base_(base) {}
  template <typename T>
  ff::TableRef Add(const std::vector<T>& items, bool checksummed) {
    ff::TableRef ref;
    if (items.empty()) return ref;
    bytes_.resize(ff::RoundUp64(bytes_.size()), std::byte{0});
    ref.offset = base_ + bytes_.size();
    ref.length = items.size() * sizeof(T);
    ref.count = items.size();
    size_t at = bytes_.size();
    bytes_.resize(at + ref.length);
    std::memcpy(bytes_.data() + at, items.data(), ref.length);
    if (checksummed)
      ref.checksum = Checksum64(bytes_.data() + at, ref.length, ChecksumSeed::kTable);
    return ref;
  }
  const std::vector<std::byte>& Finish() {
    bytes_.resize(ff::RoundUp64(bytes_.size()), std::byte{0});
    return bytes_;
  }

 private:
  uint64_t base_;
  std::vector<std::byte> bytes_;
};

std::string_view LenientKey(const Snapshot& snapshot, uint32_t index) {
  auto access = snapshot.Access(index, /*verify_checksum=*/false);
  return access.ok() ? access->key : std::string_view();
}

}  // namespace

Result<ff::Superblock> WriteCommit(File& file, const Snapshot& committed, const WriteBatch& batch) {
  // Entries: the committed ones not replaced or deleted, byte for byte
  // (damaged ones too: they stay damaged, never laundered), then the new ones.
  std::vector<ff::MotionEntry> entries;
  entries.reserve(committed.motion_count() + batch.motions.size());
  for (uint64_t i = 0; i < committed.motion_count(); ++i) {
    std::string_view key = LenientKey(committed, static_cast<uint32_t>(i));
    if (!key.empty() && batch.motions.count(key) > 0) continue;
    entries.push_back(committed.RawEntry(static_cast<uint32_t>(i)));
  }
  for (const auto& [key, entry] : batch.motions) {
    if (entry) entries.push_back(*entry);
  }
  std::vector<ff::SkeletonDesc> skeletons(committed.skeletons().begin(),
                                          committed.skeletons().end());
  for (const PendingSkeleton& pending : batch.skeletons) skeletons.push_back(pending.desc);

  std::vector<std::pair<std::string, ff::SectionDesc>> named;
  for (size_t i = 0; i < committed.sections().size(); ++i) {
    std::string name(committed.SectionName(i));
    if (batch.sections.count(name) == 0) named.emplace_back(name, committed.sections()[i]);
  }
  for (const auto& [name, desc] : batch.sections) {
    if (desc) named.emplace_back(name, *desc);
  }
  std::sort(named.begin(), named.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ff::SectionDesc> sections;
  for (const auto& item : named) sections.push_back(item.second);

  return WriteMetadata(file, batch.tail, committed.superblock().generation + 1, entries, skeletons,
                       sections);
}

Result<ff::Superblock> WriteMetadata(File& file, uint64_t base, uint64_t generation,
                                     const std::vector<ff::MotionEntry>& entries,
                                     const std::vector<ff::SkeletonDesc>& skeletons,
                                     const std::vector<ff::SectionDesc>& sections) {
  std::vector<DirectoryItem> items(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    items[i] = DirectoryItem{entries[i].key_hash, static_cast<uint32_t>(i)};
  }
  std::vector<ff::DirectorySlot> directory = BuildDirectory(items);
  MetadataWriter metadata(base);
  ff::Superblock sb;
  sb.generation = generation;
  sb.directory = metadata.Add(directory, false);
  sb.entries = metadata.Add(entries, false);
  sb.skeletons = metadata.Add(skeletons, true);
  sb.sections = metadata.Add(sections, true);
  const std::vector<std::byte>& bytes = metadata.Finish();
  sb.file_end = base + bytes.size();
  uint64_t live = ff::kDataStart + bytes.size();
  for (const ff::MotionEntry& entry : entries) live += entry.extent_length;
  for (const ff::SkeletonDesc& skeleton : skeletons) live += ff::RoundUp64(skeleton.length);
  for (const ff::SectionDesc& section : sections) {
    live += ff::RoundUp64(section.name_length) + ff::RoundUp64(section.data_length);
  }
  sb.live_bytes = live;
  SealSuperblock(&sb);

  MOCAPDB_RETURN_IF_ERROR(file.WriteAll(base, bytes.data(), bytes.size()));
  MOCAPDB_RETURN_IF_ERROR(file.SyncData());
  MOCAPDB_RETURN_IF_ERROR(WriteSuperblock(file, sb));
  MOCAPDB_RETURN_IF_ERROR(file.SyncData());
  return sb;
}

}  // namespace mocapdb::internal
