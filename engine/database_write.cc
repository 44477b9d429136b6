// The writing half of Database: staging (Put, Delete, Relayout, sections) and
// Commit. Staged extents go to the end of the file at once; Commit makes them
// reachable (spec/format.md section 7).
#include <cstring>
#include <optional>

#include "engine/database_impl.h"
#include "engine/motion_encoder.h"
#include "engine/motion_geometry.h"
#include "format/skeleton_codec.h"
#include "mocapdb/database.h"

namespace mocapdb {
namespace ff = file_format;
namespace {

// Is `key` stored once the batch is applied? Damage counts as stored (a
// replace may overwrite it).
bool KeyExists(const internal::Snapshot& committed, const internal::WriteBatch& batch,
               std::string_view key) {
  auto staged = batch.motions.find(key);
  if (staged != batch.motions.end()) return staged->second.has_value();
  auto found = committed.Find(key, /*verify_entries=*/false);
  return found.ok() || !found.status().IsNotFound();
}

Status AppendExtent(internal::File& file, internal::WriteBatch& batch,
                    const std::vector<std::byte>& bytes, uint64_t* offset) {
  *offset = batch.tail;
  MOCAPDB_RETURN_IF_ERROR(file.WriteAll(batch.tail, bytes.data(), bytes.size()));
  batch.tail += ff::RoundUp64(bytes.size());
  return Status::Ok();
}

// The id of `skeleton`: an equal stored or staged one, or a new blob appended now.
Result<uint32_t> SkeletonId(const internal::Snapshot& committed, internal::File& file,
                            internal::WriteBatch& batch, const Skeleton& skeleton) {
  std::vector<std::byte> blob = internal::EncodeSkeleton(skeleton);
  uint64_t checksum = Checksum64(blob.data(), blob.size(), ChecksumSeed::kSkeleton);
  auto same = [&](const ff::SkeletonDesc& desc, std::span<const std::byte> bytes) {
    return desc.checksum == checksum && bytes.size() == blob.size() &&
           std::memcmp(bytes.data(), blob.data(), blob.size()) == 0;
  };
  for (uint32_t id = 0; id < committed.skeletons().size(); ++id) {
    if (same(committed.skeletons()[id], committed.SkeletonBlob(id))) return id;
  }
  for (size_t i = 0; i < batch.skeletons.size(); ++i) {
    if (same(batch.skeletons[i].desc, batch.skeletons[i].blob)) {
      return static_cast<uint32_t>(committed.skeletons().size() + i);
    }
  }
  internal::PendingSkeleton pending;
  pending.desc.length = blob.size();
  pending.desc.checksum = checksum;
  pending.desc.joint_count = static_cast<uint32_t>(skeleton.joint_count());
  pending.desc.translated_count = static_cast<uint32_t>(skeleton.translated_joints().size());
  std::vector<std::byte> padded = blob;
  padded.resize(ff::RoundUp64(padded.size()), std::byte{0});
  MOCAPDB_RETURN_IF_ERROR(AppendExtent(file, batch, padded, &pending.desc.offset));
  pending.blob = std::move(blob);
  batch.skeletons.push_back(std::move(pending));
  return static_cast<uint32_t>(committed.skeletons().size() + batch.skeletons.size() - 1);
}

// The layout as stored: no block size for unblocked modes, no level when uncompressed.
Layout Normalized(Layout layout) {
  bool blocked = internal::FrameBlocks(layout.mode);
  if (!blocked) layout.frames_per_block = 0;
  if (layout.compression == Compression::kNone) layout.zstd_level = 0;
  return layout;
}

bool SectionExists(const internal::Snapshot& committed, std::string_view name) {
  for (size_t i = 0; i < committed.sections().size(); ++i) {
    if (committed.SectionName(i) == name) return true;
  }
  return false;
}

}  // namespace

Status Database::Impl::StageMotion(std::string_view key, const Motion& motion, const Layout& layout,
                                   bool replace, std::span<const std::string> warnings,
                                   const ff::LossyRecord* inherited) {
  Impl& impl = *this;
  MOCAPDB_RETURN_IF_ERROR(impl.RequireWriter("Put"));
  MOCAPDB_RETURN_IF_ERROR(internal::ValidatePut(key, motion, layout));
  internal::WriteBatch& batch = *impl.batch;
  if (!replace && KeyExists(*impl.current(), batch, key)) {
    return Status::InvalidArgument(impl.path + ": motion '" + std::string(key) +
                                   "' already exists (replace it explicitly)");
  }
  MOCAPDB_ASSIGN_OR_RETURN(uint32_t skeleton_id,
                           SkeletonId(*impl.current(), impl.file, batch, *motion.skeleton));
  MOCAPDB_ASSIGN_OR_RETURN(
      internal::EncodedMotion encoded,
      internal::EncodeMotion(key, motion, layout, skeleton_id, warnings, inherited));
  uint64_t offset = 0;
  MOCAPDB_RETURN_IF_ERROR(AppendExtent(impl.file, batch, encoded.extent, &offset));
  internal::PlaceEntry(&encoded.entry, offset);
  batch.motions.insert_or_assign(std::string(key), encoded.entry);
  return Status::Ok();
}

Status Database::Put(std::string_view key, const Motion& motion, const Layout& layout, bool replace,
                     std::span<const std::string> warnings) {
  return impl_->StageMotion(key, motion, layout, replace, warnings, nullptr);
}

Status Database::Delete(std::string_view key) {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("Delete"));
  if (!KeyExists(*impl_->current(), *impl_->batch, key)) {
    return Status::NotFound(impl_->path + ": no motion '" + std::string(key) + "'");
  }
  impl_->batch->motions.insert_or_assign(std::string(key), std::nullopt);
  return Status::Ok();
}

Status Database::Relayout(std::string_view key, const Layout& layout) {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("Relayout"));
  if (impl_->batch->motions.count(key) > 0) {
    return Status::InvalidArgument(impl_->path + ": motion '" + std::string(key) +
                                   "' has uncommitted changes; Commit before Relayout");
  }
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef ref, Find(key));
  // A lossy layout is always encoded again: its bound may differ (spec 7.3).
  const bool from_lossy = ref.layout().compression == Compression::kLossy;
  const bool to_lossy = layout.compression == Compression::kLossy;
  if (!from_lossy && !to_lossy && Normalized(ref.layout()) == Normalized(layout)) {
    return Status::Ok();
  }
  MOCAPDB_ASSIGN_OR_RETURN(Motion motion, ReadMotion(ref, FrameRange{0, ref.frame_count()}));
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<std::string> warnings, Warnings(ref));
  std::optional<ff::LossyRecord> inherited;
  if (from_lossy && to_lossy) {
    MOCAPDB_ASSIGN_OR_RETURN(std::optional<LossyErrorInfo> old, LossyError(ref));
    if (old) {
      inherited.emplace();
      inherited->max_error = static_cast<float>(old->max_error);
      inherited->p99_error = static_cast<float>(old->p99_error);
    }
  }
  return impl_->StageMotion(key, motion, layout, /*replace=*/true, warnings,
                            inherited ? &*inherited : nullptr);
}

Status Database::PutSection(std::string_view name, std::span<const std::byte> bytes) {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("PutSection"));
  if (name.empty() || name.size() > ff::kMaxSectionNameLength) {
    return Status::InvalidArgument("a section name must have 1 to 256 bytes");
  }
  std::vector<std::byte> extent(ff::RoundUp64(name.size()) + bytes.size());
  std::memcpy(extent.data(), name.data(), name.size());
  if (!bytes.empty())
    std::memcpy(extent.data() + ff::RoundUp64(name.size()), bytes.data(), bytes.size());
  extent.resize(ff::RoundUp64(extent.size()), std::byte{0});
  ff::SectionDesc desc;
  MOCAPDB_RETURN_IF_ERROR(AppendExtent(impl_->file, *impl_->batch, extent, &desc.name_offset));
  desc.name_length = static_cast<uint32_t>(name.size());
  desc.data_offset = desc.name_offset + ff::RoundUp64(name.size());
  desc.data_length = bytes.size();
  desc.data_checksum = Checksum64(bytes.data(), bytes.size(), ChecksumSeed::kSection);
  desc.name_hash = Checksum64(name.data(), name.size(), ChecksumSeed::kKey);
  impl_->batch->sections.insert_or_assign(std::string(name), desc);
  return Status::Ok();
}

Status Database::DeleteSection(std::string_view name) {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("DeleteSection"));
  auto staged = impl_->batch->sections.find(name);
  bool exists = staged != impl_->batch->sections.end() ? staged->second.has_value()
                                                       : SectionExists(*impl_->current(), name);
  if (!exists) return Status::NotFound(impl_->path + ": no section '" + std::string(name) + "'");
  impl_->batch->sections.insert_or_assign(std::string(name), std::nullopt);
  return Status::Ok();
}

Status Database::Commit() {
  MOCAPDB_RETURN_IF_ERROR(impl_->RequireWriter("Commit"));
  internal::WriteBatch& batch = *impl_->batch;
  if (batch.empty()) return Status::Ok();
  MOCAPDB_ASSIGN_OR_RETURN(ff::Superblock sb,
                           internal::WriteCommit(impl_->file, *impl_->current(), batch));
  MOCAPDB_ASSIGN_OR_RETURN(auto snapshot,
                           internal::LoadSnapshot(impl_->file, impl_->current(), /*writer=*/true));
  if (snapshot->superblock().generation != sb.generation) {
    return Status::IOError(impl_->path + ": the commit of generation " +
                           std::to_string(sb.generation) + " did not read back");
  }
  impl_->Adopt(std::move(snapshot));
  batch = internal::WriteBatch{};
  batch.tail = sb.file_end;
  return Status::Ok();
}

}  // namespace mocapdb
