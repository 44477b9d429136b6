// The reading half of Database (see database.h); writes are in
// database_write.cc, Open/Refresh in database_open.cc, Check in check.cc.
#include "mocapdb/database.h"

#include <algorithm>
#include <new>

#include "engine/compressed_read.h"
#include "engine/database_impl.h"
#include "engine/lossy_read.h"
#include "engine/motion_ref_access.h"
#include "engine/motion_warnings.h"
#include "engine/read_advice.h"
#include "engine/read_plan.h"
#include "engine/uncompressed_read.h"

namespace mocapdb {
namespace {

using internal::MotionRefAccess;

MotionRef MakeRef(const internal::MotionAccess& access, const internal::Snapshot* snapshot) {
  return MotionRefAccess::Make(access, snapshot);
}

// The state a snapshot handle holds, or InvalidArgument naming the database.
Result<const internal::Snapshot*> HeldState(const DatabaseSnapshot& snapshot,
                                            const std::string& path) {
  const internal::Snapshot* held = MotionRefAccess::snapshot(snapshot);
  if (held == nullptr) {
    return Status::InvalidArgument(path + ": a DatabaseSnapshot that holds no state");
  }
  return held;
}

// The ref of `key`, filled in place in the Result (MotionRefAccess::Point).
// One named result on every path, so that it is built in the caller's slot
// (with a second return of the Status it was built on the stack and copied).
Result<MotionRef> FindIn(const internal::Snapshot& snapshot, std::string_view key) {
  Result<MotionRef> found(std::in_place);
  uint32_t index = 0;
  if (Status status = snapshot.FindIndex(key, &index); !status.ok()) {
    found = std::move(status);
  } else {
    MotionRefAccess::Point(snapshot, index, &*found);
  }
  return found;
}

Status ForEachMotionIn(const internal::Snapshot* snapshot, const std::string& path,
                       const std::function<void(const MotionRef&)>& fn) {
  uint64_t damaged = 0;
  Status first;
  MotionRef ref;  // one hold for the whole iteration
  // Over a URL, the entries and extent heads of a stretch are fetched together.
  constexpr uint32_t kFetchStretch = 1024;
  for (uint64_t i = 0; i < snapshot->motion_count(); ++i) {
    if (i % kFetchStretch == 0) {
      const uint32_t end =
          static_cast<uint32_t>(std::min<uint64_t>(snapshot->motion_count(), i + kFetchStretch));
      MOCAPDB_RETURN_IF_ERROR(
          snapshot->FetchEntries(static_cast<uint32_t>(i), end, /*whole_small_extents=*/false));
    }
    auto access = snapshot->ReaderAccess(static_cast<uint32_t>(i));
    if (access.ok()) {
      if (ref.valid()) {
        MotionRefAccess::SetMotion(*access, &ref);
      } else {
        ref = MakeRef(*access, snapshot);
      }
      fn(ref);
    } else if (damaged++ == 0) {
      first = access.status();
    }
  }
  if (damaged == 0) return Status::Ok();
  return Status::Corruption(
      path + ": " + std::to_string(damaged) + " of " + std::to_string(snapshot->motion_count()) +
      " motion entries are damaged and were skipped (the first: " + std::string(first.message()) +
      ")");
}

}  // namespace

uint64_t DatabaseSnapshot::generation() const {
  const internal::Snapshot* held = MotionRefAccess::snapshot(*this);
  return held == nullptr ? 0 : held->superblock().generation;
}

Database::Database(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Database::~Database() = default;

const std::string& Database::path() const { return impl_->path; }
bool Database::read_only() const { return impl_->read_only; }

Status Database::Impl::RequireWriter(const char* operation) const {
  if (read_only) {
    return Status::InvalidArgument(path + ": " + operation +
                                   " needs a database opened for writing");
  }
  return Status::Ok();
}

Status Database::Impl::AccessOf(const MotionRef& motion, internal::MotionAccess* access) const {
  const internal::Snapshot* snapshot = MotionRefAccess::snapshot(motion);
  const uint32_t entry = MotionRefAccess::entry_index(motion);
  if (snapshot == nullptr || entry >= snapshot->motion_count()) {
    return Status::InvalidArgument(path + ": a MotionRef that did not come from Find");
  }
  return snapshot->ReaderAccess(entry, access);
}

DatabaseSnapshot Database::GetSnapshot() const {
  return MotionRefAccess::MakeSnapshot(impl_->current());
}

Result<MotionRef> Database::Find(std::string_view key) const {
  return FindIn(*impl_->current(), key);
}

Result<MotionRef> Database::Find(std::string_view key, const DatabaseSnapshot& snapshot) const {
  MOCAPDB_ASSIGN_OR_RETURN(const internal::Snapshot* held, HeldState(snapshot, impl_->path));
  return FindIn(*held, key);
}

Status Database::ForEachMotion(const std::function<void(const MotionRef&)>& fn) const {
  return ForEachMotionIn(impl_->current(), impl_->path, fn);
}

Status Database::ForEachMotion(const std::function<void(const MotionRef&)>& fn,
                               const DatabaseSnapshot& snapshot) const {
  MOCAPDB_ASSIGN_OR_RETURN(const internal::Snapshot* held, HeldState(snapshot, impl_->path));
  return ForEachMotionIn(held, impl_->path, fn);
}

std::vector<std::string> Database::Keys() const {
  std::vector<std::string> keys;
  ForEachMotion([&](const MotionRef& motion) { keys.emplace_back(motion.key()); });
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> Database::RejectedNewerState() const {
  const internal::Snapshot* snapshot = impl_->current();
  if (!snapshot->newer_state_rejected()) return {};
  return snapshot->superblock_notes();
}

RemoteReadStats Database::RemoteStats() const {
  return impl_->remote_counters == nullptr ? RemoteReadStats{} : impl_->remote_counters->Read();
}

DatabaseStats Database::Stats() const {
  const internal::Snapshot* snapshot = impl_->current();
  DatabaseStats stats;
  stats.motion_count = snapshot->motion_count();
  stats.skeleton_count = snapshot->skeletons().size();
  stats.file_bytes = snapshot->superblock().file_end;
  stats.live_bytes = snapshot->superblock().live_bytes;
  stats.generation = snapshot->superblock().generation;
  uint64_t readable = 0;
  Status damage = ForEachMotion([&](const MotionRef& motion) {
    ++readable;
    stats.fragment_count +=
        FragmentCount(motion.layout(), motion.frame_count(), motion.joint_count());
  });
  if (!damage.ok()) stats.damaged_motion_count = stats.motion_count - readable;
  return stats;
}

Result<std::shared_ptr<const Skeleton>> Database::GetSkeleton(const MotionRef& motion) const {
  const internal::Snapshot* snapshot = MotionRefAccess::snapshot(motion);
  if (snapshot == nullptr) {
    return Status::InvalidArgument(impl_->path + ": a MotionRef that did not come from Find");
  }
  return snapshot->GetSkeleton(motion.skeleton_id());
}

// Views read only the MotionRef and the column's descriptor: the entry was
// checked when the motion was found.
Status Database::Impl::ViewColumn(const MotionRef& motion, uint32_t index, bool translation,
                                  FrameRange frames, internal::ColumnRef* ref) const {
  const internal::ColumnSpace& space = MotionRefAccess::columns(motion);
  const internal::Snapshot* snapshot = MotionRefAccess::snapshot(motion);
  if (snapshot == nullptr || space.extent == nullptr) {
    return Status::InvalidArgument(path + ": a MotionRef that did not come from Find");
  }
  if (space.compressed) {
    const bool lossy = motion.layout().compression == Compression::kLossy;
    return Status::NotSupported(path + ": motion '" + std::string(motion.key()) + "' is " +
                                (lossy ? "lossy-coded" : "compressed") +
                                ": use Get (views need uncompressed fragments)");
  }
  const uint32_t count = translation ? motion.translated_count() : motion.joint_count();
  const char* what = translation ? "translation slot" : "joint";
  if (index >= count || frames.begin > frames.end || frames.end > motion.frame_count()) {
    return Status::InvalidArgument(path + ": motion '" + std::string(motion.key()) + "': " + what +
                                   " " + std::to_string(index) + " or frames " +
                                   std::to_string(frames.begin) + ":" + std::to_string(frames.end) +
                                   " out of range");
  }
  // The counts are the checked entry's own (MotionRef is opaque), so the
  // column lies inside the entry's column table and blocks.
  const uint64_t column = translation ? uint64_t{motion.joint_count()} + index : index;
  if (const char* why = internal::CheckColumn(space, static_cast<uint32_t>(column), ref)) {
    uint64_t offset = static_cast<uint64_t>(space.extent - snapshot->base()) +
                      uint64_t{column} * sizeof(file_format::ColumnDesc);
    return Status::Corruption(path + ": offset " + std::to_string(offset) + " (motion '" +
                              std::string(motion.key()) + "', column " + std::to_string(column) +
                              "): " + why);
  }
  return Status::Ok();
}

Result<RotationView> Database::Rotations(const MotionRef& motion, uint32_t joint,
                                         FrameRange frames) const {
  internal::ColumnRef column;
  MOCAPDB_RETURN_IF_ERROR(impl_->ViewColumn(motion, joint, /*translation=*/false, frames, &column));
  return RotationView(column.base, frames.begin, frames.size(),
                      MotionRefAccess::columns(motion).block_frames, column.block_stride,
                      column.constant ? 0 : sizeof(Quat), MotionRefAccess::holder(motion));
}

Result<PositionView> Database::Translations(const MotionRef& motion, uint32_t slot,
                                            FrameRange frames) const {
  internal::ColumnRef column;
  MOCAPDB_RETURN_IF_ERROR(impl_->ViewColumn(motion, slot, /*translation=*/true, frames, &column));
  return PositionView(column.base, frames.begin, frames.size(),
                      MotionRefAccess::columns(motion).block_frames, column.block_stride,
                      column.constant ? 0 : sizeof(Vec3), MotionRefAccess::holder(motion));
}

Status Database::Get(const MotionRef& motion, const GetRequest& request,
                     const PoseBuffer& out) const {
  internal::ReadScratch& scratch = internal::ThreadReadScratch();
  internal::MotionAccess& access = scratch.motion;
  MOCAPDB_RETURN_IF_ERROR(impl_->AccessOf(motion, &access));
  MOCAPDB_RETURN_IF_ERROR(internal::CheckRead(access, request, out));
  // A plan (which bytes of which stored units hold the asked frames and
  // joints), then the executor of the motion's storage kind.
  Status status = internal::PlanRead(access, request, out, &scratch.plan);
  if (status.ok() && !scratch.plan.empty()) {
    const internal::MappedFile& map = *MotionRefAccess::snapshot(motion)->map();
    if (map.remote() != nullptr) {
      status = internal::FetchPlannedRead(access, scratch, *map.remote());
    } else {
      internal::PrepareColdRead(map, scratch);
    }
  }
  if (status.ok() && !scratch.plan.empty()) {
    status = access.lossy()        ? internal::ReadLossy(access, scratch)
             : access.compressed() ? internal::ReadCompressed(access, scratch)
                                   : internal::ReadUncompressed(access, scratch);
  }
  if (!status.ok()) internal::PoisonOutput(out);
  return status;
}

Result<Motion> Database::ReadMotion(const MotionRef& motion, FrameRange frames) const {
  MOCAPDB_ASSIGN_OR_RETURN(std::shared_ptr<const Skeleton> skeleton, GetSkeleton(motion));
  if (frames.begin > frames.end || frames.end > motion.frame_count()) {
    return Status::InvalidArgument(impl_->path + ": motion '" + std::string(motion.key()) +
                                   "': frames " + std::to_string(frames.begin) + ":" +
                                   std::to_string(frames.end) + " outside its " +
                                   std::to_string(motion.frame_count()) + " frames");
  }
  // The counts come from the file: a few bytes of constant columns may
  // legally declare 2^32 - 1 frames. The product is formed in 64 bits from
  // 32-bit counts and checked before anything is allocated.
  const uint64_t bytes =
      uint64_t{frames.size()} * (uint64_t{motion.joint_count()} * sizeof(Quat) +
                                 uint64_t{motion.translated_count()} * sizeof(Vec3));
  if (bytes > kMaxReadMotionBytes) {
    return Status::InvalidArgument(
        impl_->path + ": motion '" + std::string(motion.key()) + "': frames " +
        std::to_string(frames.begin) + ":" + std::to_string(frames.end) + " of " +
        std::to_string(motion.joint_count()) + " joints are " + std::to_string(bytes) +
        " bytes decoded, more than the " + std::to_string(kMaxReadMotionBytes) +
        " one read materializes; read a smaller frame range");
  }
  Motion out;
  out.skeleton = std::move(skeleton);
  out.frame_time = motion.frame_time();
  out.frame_count = frames.size();
  try {
    out.rotations.resize(size_t{out.frame_count} * out.joint_count());
    out.translations.resize(size_t{out.frame_count} * out.translated_count());
  } catch (const std::bad_alloc&) {
    return Status::IOError(impl_->path + ": motion '" + std::string(motion.key()) +
                           "': out of memory for " + std::to_string(bytes) + " bytes");
  }
  GetRequest request;
  request.frames = frames;
  PoseBuffer buffer;
  buffer.rotations = out.rotations;
  buffer.translations = out.translations;
  MOCAPDB_RETURN_IF_ERROR(Get(motion, request, buffer));
  return out;
}

Result<std::vector<std::string>> Database::Warnings(const MotionRef& motion) const {
  internal::MotionAccess access;
  MOCAPDB_RETURN_IF_ERROR(impl_->AccessOf(motion, &access));
  MOCAPDB_RETURN_IF_ERROR(internal::VerifyHeaderRegion(access));
  return internal::DecodeWarnings(access);
}

Result<std::optional<LossyErrorInfo>> Database::LossyError(const MotionRef& motion) const {
  internal::MotionAccess access;
  MOCAPDB_RETURN_IF_ERROR(impl_->AccessOf(motion, &access));
  if (!access.lossy()) return std::optional<LossyErrorInfo>();
  MOCAPDB_RETURN_IF_ERROR(internal::VerifyHeaderRegion(access));
  MOCAPDB_ASSIGN_OR_RETURN(file_format::LossyRecord record, internal::ReadLossyRecord(access));
  LossyErrorInfo info;
  info.bound = record.bound;
  info.shell = record.shell;
  info.max_error = record.max_error;
  info.p99_error = record.p99_error;
  info.metres_per_unit = record.metres_per_unit;
  info.inherited = record.inherited != 0;
  return std::optional<LossyErrorInfo>(info);
}

Result<std::span<const std::byte>> Database::Section(std::string_view name) const {
  return impl_->current()->Section(name);
}

Result<std::span<const std::byte>> Database::Section(std::string_view name,
                                                     const DatabaseSnapshot& snapshot) const {
  MOCAPDB_ASSIGN_OR_RETURN(const internal::Snapshot* held, HeldState(snapshot, impl_->path));
  return held->Section(name);
}

Result<std::span<const std::byte>> Database::SectionUnverified(
    std::string_view name, const DatabaseSnapshot& snapshot) const {
  MOCAPDB_ASSIGN_OR_RETURN(const internal::Snapshot* held, HeldState(snapshot, impl_->path));
  return held->Section(name, /*verify=*/false);
}

}  // namespace mocapdb
