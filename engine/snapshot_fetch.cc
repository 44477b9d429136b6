// Snapshot's fetches for a file read by URL (spec/remote.md): the bytes a
// lookup or a pass over the entries will read, fetched before they are read,
// together. Every method is a no-op over a local file.
#include <algorithm>
#include <cstring>
#include <vector>

#include "engine/snapshot.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// A motion extent up to this long is fetched whole when a lookup first reads
// its entry: a Get then needs no further round trip. Longer ones fetch the part
// before the data (key, constants, fragment table) and the Get fetches the
// data it plans.
constexpr uint64_t kWholeExtentBytes = uint64_t{512} << 10;

// The first probes of a lookup: a slot and its next neighbours.
constexpr uint64_t kProbedSlots = 4;

}  // namespace

Status Snapshot::FetchSlotsFor(uint64_t key_hash) const {
  if (map_->remote() == nullptr || sb_.directory.count == 0) return Status::Ok();
  const uint64_t first = key_hash & (sb_.directory.count - 1);
  const uint64_t count = std::min(kProbedSlots, sb_.directory.count - first);
  return map_->Fetch(sb_.directory.offset + first * sizeof(ff::DirectorySlot),
                     count * sizeof(ff::DirectorySlot));
}

Status Snapshot::FetchEntries(uint32_t begin, uint32_t end, bool whole_small_extents) const {
  RemoteFile* remote = map_->remote();
  if (remote == nullptr || begin >= end) return Status::Ok();
  MOCAPDB_RETURN_IF_ERROR(
      remote->Fetch(EntryFileOffset(begin), uint64_t{end - begin} * sizeof(ff::MotionEntry)));
  std::vector<RemoteFile::Range> extents;
  for (uint32_t index = begin; index < end; ++index) {
    if (EntryKnownGood(index)) continue;
    ff::MotionEntry entry;
    std::memcpy(&entry, base() + EntryFileOffset(index), sizeof(entry));
    // An entry naming bytes outside the file is damage its check reports.
    const uint64_t length = whole_small_extents && entry.extent_length <= kWholeExtentBytes
                                ? entry.extent_length
                                : entry.data_offset;
    if (entry.extent_offset > remote->length() || length > remote->length() - entry.extent_offset) {
      continue;
    }
    extents.push_back({entry.extent_offset, length});
  }
  return remote->Fetch(extents);
}

Status Snapshot::FetchSections() const {
  RemoteFile* remote = map_->remote();
  if (remote == nullptr) return Status::Ok();
  std::vector<RemoteFile::Range> names;
  for (const ff::SectionDesc& desc : sections_)
    names.push_back({desc.name_offset, desc.name_length});
  return remote->Fetch(names);
}

}  // namespace mocapdb::internal
