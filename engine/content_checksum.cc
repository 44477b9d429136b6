// What a stored pose index (spec/features.md section 7) asks of the engine to
// know, without reading any frame, that the motions are still the ones it
// indexed: the generation of a state, whether motion changes are staged, and
// a per-motion stamp of the stored content.
#include <array>
#include <cstring>

#include "engine/database_impl.h"
#include "engine/motion_ref_access.h"

namespace mocapdb {
namespace ff = file_format;

Result<uint64_t> Database::Generation(const DatabaseSnapshot& snapshot) const {
  const internal::Snapshot* held = internal::MotionRefAccess::snapshot(snapshot);
  if (held == nullptr) {
    return Status::InvalidArgument(impl_->path + ": a DatabaseSnapshot that holds no state");
  }
  return held->superblock().generation;
}

bool Database::HasStagedMotionChanges() const {
  return impl_->batch != nullptr && !impl_->batch->motions.empty();
}

Result<uint64_t> Database::StoredContentChecksum(const MotionRef& motion) const {
  internal::MotionAccess access;
  MOCAPDB_RETURN_IF_ERROR(impl_->AccessOf(motion, &access));
  // The entry without its extent offset (the only absolute field): Compact
  // moves an extent and copies its bytes, which keeps this checksum.
  ff::MotionEntry entry = access.entry;
  entry.extent_offset = 0;
  entry.entry_checksum = 0;
  // The table region holds the chunk checksums (or the fragments' checksums),
  // so it changes with the data; the entry's checks bound it by the extent.
  const uint64_t table_length = entry.data_offset - entry.table_offset;
  const std::array<uint64_t, 2> parts = {
      Checksum64(&entry, sizeof entry, ChecksumSeed::kEntry),
      Checksum64(access.table(), table_length, ChecksumSeed::kChunk)};
  return Checksum64(parts.data(), sizeof parts, ChecksumSeed::kEntry);
}

}  // namespace mocapdb
