// Database::Sample and Sampler (sample.h; spec/sampling.md).
#include "mocapdb/sample.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "engine/database_impl.h"
#include "engine/motion_access.h"
#include "engine/read_plan.h"
#include "engine/sample_kernel.h"

namespace mocapdb {
namespace internal {

Status CheckSampleRequest(const SampleShape& shape, const SampleOptions& options,
                          const PoseBuffer& out, const std::string& path, std::string_view key) {
  auto what = [&] { return path + ": motion '" + std::string(key) + "': "; };
  for (uint32_t joint : options.joints) {
    if (joint >= shape.joint_count) {
      return Status::InvalidArgument(what() + "joint " + std::to_string(joint) + " of " +
                                     std::to_string(shape.joint_count));
    }
  }
  const size_t joints = options.joints.empty() ? shape.joint_count : options.joints.size();
  if ((!out.rotations.empty() && out.rotations.size() != joints) ||
      (!out.root_positions.empty() && out.root_positions.size() != 1) ||
      (!out.translations.empty() && out.translations.size() != shape.translated_count)) {
    return Status::InvalidArgument(what() + "a sample buffer has the wrong size (rotations " +
                                   std::to_string(joints) + ", root positions 1, translations " +
                                   std::to_string(shape.translated_count) + " wanted)");
  }
  return Status::Ok();
}

namespace {

SampleShape ShapeOf(const MotionAccess& access) {
  return SampleShape{access.entry.joint_count, access.entry.translated_count,
                     (access.entry.flags & file_format::kFlagRootTranslated) != 0};
}

Result<SamplePoint> Locate(uint32_t frame_count, double frame_time, double t,
                           const SampleOptions& options, const std::string& path,
                           std::string_view key) {
  Result<SamplePoint> point =
      LocateSample(frame_count, frame_time, t, options.rounding, options.looping);
  if (!point.ok()) {
    return Status::InvalidArgument(path + ": motion '" + std::string(key) +
                                   "': " + std::string(point.status().message()));
  }
  return point;
}

// Does frames[1] need its own row (it is neither frames[0] nor the frame after)?
bool Adjacent(const SamplePoint& point) {
  return point.frames[1] == point.frames[0] || point.frames[1] == point.frames[0] + 1;
}

// Uncompressed: every element is arithmetic on the map. A column descriptor
// that fails its check is reported after the pose is written (then poisoned).
Status SampleMapped(const MotionAccess& access, const SamplePoint& point,
                    const SampleOptions& options, const PoseBuffer& out) {
  const SampleShape shape = ShapeOf(access);
  const ColumnSpace space = access.space();
  const FrameInBlock place[2] = {LocateFrame(point.frames[0], space.block_frames),
                                 LocateFrame(point.frames[1], space.block_frames)};
  static const Quat kNanQuat{std::numeric_limits<float>::quiet_NaN()};
  static const Vec3 kNanVec{std::numeric_limits<float>::quiet_NaN()};
  int64_t bad_column = -1;
  auto element = [&](uint32_t column, int k, uint32_t bytes) -> const std::byte* {
    ColumnRef ref;
    if (CheckColumn(space, column, &ref) != nullptr) {
      bad_column = column;
      return nullptr;
    }
    if (ref.constant) return ref.base;
    return ref.base + uint64_t{place[k].block} * ref.block_stride +
           uint64_t{place[k].offset} * bytes;
  };
  WritePose(
      shape, point, options, out,
      [&](uint32_t, uint32_t joint, int k) {
        const std::byte* at = element(joint, k, sizeof(Quat));
        return at == nullptr ? &kNanQuat : reinterpret_cast<const Quat*>(at);
      },
      [&](uint32_t slot, int k) {
        const std::byte* at = element(shape.joint_count + slot, k, sizeof(Vec3));
        return at == nullptr ? &kNanVec : reinterpret_cast<const Vec3*>(at);
      });
  if (bad_column < 0) return Status::Ok();
  PoisonOutput(out);
  return ResolveColumn(access, static_cast<uint32_t>(bad_column)).status();
}

// Compressed: the frames come through a verified Get into per-thread rows.
struct CompressedRows {
  std::vector<Quat> rotations;
  std::vector<Vec3> translations;
};

Status SampleCompressed(const Database& database, const MotionRef& motion,
                        const MotionAccess& access, const SamplePoint& point,
                        const SampleOptions& options, const PoseBuffer& out) {
  const SampleShape shape = ShapeOf(access);
  const size_t joints = options.joints.empty() ? shape.joint_count : options.joints.size();
  thread_local CompressedRows rows;
  rows.rotations.resize(2 * joints);
  rows.translations.resize(2 * size_t{shape.translated_count});
  const bool adjacent = Adjacent(point);
  const uint32_t first_rows = adjacent ? point.frames[1] - point.frames[0] + 1 : 1;
  auto read = [&](uint32_t frame, uint32_t count, size_t row) {
    GetRequest request;
    request.frames = {frame, frame + count};
    request.joints = options.joints;
    PoseBuffer buffer;
    buffer.rotations = std::span<Quat>(rows.rotations).subspan(row * joints, count * joints);
    buffer.translations =
        std::span<Vec3>(rows.translations)
            .subspan(row * shape.translated_count, count * shape.translated_count);
    return database.Get(motion, request, buffer);
  };
  Status status = read(point.frames[0], first_rows, 0);
  if (status.ok() && !adjacent) status = read(point.frames[1], 1, 1);
  if (!status.ok()) {
    PoisonOutput(out);
    return status;
  }
  const size_t row1 = point.frames[1] == point.frames[0] ? 0 : 1;
  WritePose(
      shape, point, options, out,
      [&](uint32_t i, uint32_t, int k) {
        return &rows.rotations[(k == 0 ? 0 : row1) * joints + i];
      },
      [&](uint32_t slot, int k) {
        return &rows.translations[(k == 0 ? 0 : row1) * shape.translated_count + slot];
      });
  return Status::Ok();
}

}  // namespace
}  // namespace internal

Status Database::Sample(const MotionRef& motion, double t, const SampleOptions& options,
                        const PoseBuffer& out) const {
  internal::MotionAccess access;
  MOCAPDB_RETURN_IF_ERROR(impl_->AccessOf(motion, &access));
  MOCAPDB_RETURN_IF_ERROR(internal::CheckSampleRequest(internal::ShapeOf(access), options, out,
                                                       impl_->path, access.key));
  MOCAPDB_ASSIGN_OR_RETURN(SamplePoint point,
                           internal::Locate(access.entry.frame_count, access.entry.frame_time, t,
                                            options, impl_->path, access.key));
  if (access.compressed()) {
    return internal::SampleCompressed(*this, motion, access, point, options, out);
  }
  return internal::SampleMapped(access, point, options, out);
}

// --- Sampler -----------------------------------------------------------------

struct Sampler::Column {
  const std::byte* base = nullptr;  // the value of a constant column
  uint64_t block_stride = 0;
  uint32_t element_stride = 0;  // 0 for a constant column
};

struct Sampler::CachedBlock {
  uint32_t block = UINT32_MAX;  // none
  uint32_t frames = 0;
  std::vector<Quat> rotations;     // joint-major: [joint * frames + f]
  std::vector<Vec3> translations;  // frame-major: [f * translated_count + slot]
};

Sampler::Sampler(Sampler&&) noexcept = default;
Sampler& Sampler::operator=(Sampler&&) noexcept = default;
Sampler::~Sampler() = default;

Result<Sampler> Sampler::Create(const Database& database, const MotionRef& motion) {
  internal::MotionAccess access;
  MOCAPDB_RETURN_IF_ERROR(database.impl_->AccessOf(motion, &access));
  Sampler sampler;
  sampler.database_ = &database;
  sampler.motion_ = motion;
  sampler.path_ = &database.impl_->path;
  sampler.frame_count_ = access.entry.frame_count;
  sampler.frame_time_ = access.entry.frame_time;
  sampler.joint_count_ = access.entry.joint_count;
  sampler.translated_count_ = access.entry.translated_count;
  sampler.root_translated_ = (access.entry.flags & file_format::kFlagRootTranslated) != 0;
  sampler.compressed_ = access.compressed();
  sampler.block_frames_ = access.entry.block_frames;
  // A lossy motion decodes by 16-frame segments (spec/format.md 5.3.3): its
  // cache holds segments, not whole blocks.
  sampler.cached_frames_ = access.lossy()
                               ? std::min(sampler.block_frames_, file_format::kLossySegmentFrames)
                               : sampler.block_frames_;
  if (sampler.compressed_) {
    sampler.blocks_.resize(2);
    for (CachedBlock& cached : sampler.blocks_) {
      cached.rotations.resize(size_t{sampler.cached_frames_} * sampler.joint_count_);
      cached.translations.resize(size_t{sampler.cached_frames_} * sampler.translated_count_);
    }
    return sampler;
  }
  for (uint32_t c = 0; c < access.columns(); ++c) {
    MOCAPDB_ASSIGN_OR_RETURN(internal::ColumnRef ref, internal::ResolveColumn(access, c));
    sampler.columns_.push_back(
        Column{ref.base, ref.block_stride, ref.constant ? 0u : ref.element_bytes});
  }
  return sampler;
}

// Unit u of the cache: part u % per_block (cached_frames_ frames) of block
// u / per_block.
Sampler::CacheUnit Sampler::UnitOf(uint32_t frame) const {
  const uint32_t per_block = (block_frames_ + cached_frames_ - 1) / cached_frames_;
  const FrameInBlock place = LocateFrame(frame, block_frames_);
  const uint32_t part = place.offset / cached_frames_;
  return CacheUnit{place.block * per_block + part,
                   internal::FirstFrameOfBlock(place.block, block_frames_) + part * cached_frames_,
                   internal::FirstFrameOfBlock(place.block + 1, block_frames_)};
}

Status Sampler::LoadBlock(uint32_t frame, const CachedBlock** loaded) {
  const CacheUnit unit = UnitOf(frame);
  for (uint32_t slot = 0; slot < blocks_.size(); ++slot) {
    if (blocks_[slot].block == unit.index) {
      next_victim_ = slot ^ 1;
      *loaded = &blocks_[slot];
      return Status::Ok();
    }
  }
  CachedBlock& cached = blocks_[next_victim_];
  next_victim_ ^= 1;
  const uint32_t first = unit.first_frame;
  const uint32_t block_end = std::min(frame_count_, unit.block_end);
  cached.block = UINT32_MAX;
  cached.frames = std::min(cached_frames_, block_end - first);
  GetRequest request;
  request.frames = {first, first + cached.frames};
  request.order = PoseOrder::kJointMajor;
  PoseBuffer buffer;
  buffer.rotations = std::span<Quat>(cached.rotations).first(size_t{cached.frames} * joint_count_);
  buffer.translations =
      std::span<Vec3>(cached.translations).first(size_t{cached.frames} * translated_count_);
  MOCAPDB_RETURN_IF_ERROR(database_->Get(motion_, request, buffer));
  cached.block = unit.index;
  *loaded = &cached;
  return Status::Ok();
}

// Playback moves by about the same step every call: ask the caches for the
// rotations the next call would read if it does (one line per column). A
// seek elsewhere costs what it would without this (the hint is a few dozen
// instructions); the next frames' loads are what a sample otherwise waits on.
void Sampler::PrefetchPredicted(uint32_t frame, const SampleOptions& options) {
  const int64_t step = int64_t{frame} - int64_t{last_frame_};
  last_frame_ = frame;
  if (step == 0 || step > kMaxPredictedStep || step < -kMaxPredictedStep) return;
  const int64_t next = int64_t{frame} + step;
  if (next < 0 || next + 1 >= int64_t{frame_count_}) return;
  const FrameInBlock place = LocateFrame(static_cast<uint32_t>(next), block_frames_);
  const uint32_t joints =
      options.joints.empty() ? joint_count_ : static_cast<uint32_t>(options.joints.size());
  for (uint32_t i = 0; i < joints; ++i) {
    const Column& c = columns_[options.joints.empty() ? i : options.joints[i]];
    __builtin_prefetch(c.base + uint64_t{place.block} * c.block_stride +
                       uint64_t{place.offset} * c.element_stride);
  }
}

Status Sampler::Sample(double t, const SampleOptions& options, const PoseBuffer& out) {
  const internal::SampleShape shape{joint_count_, translated_count_, root_translated_};
  MOCAPDB_RETURN_IF_ERROR(internal::CheckSampleRequest(shape, options, out, *path_, motion_.key()));
  MOCAPDB_ASSIGN_OR_RETURN(SamplePoint point, internal::Locate(frame_count_, frame_time_, t,
                                                               options, *path_, motion_.key()));
  const FrameInBlock place[2] = {LocateFrame(point.frames[0], block_frames_),
                                 LocateFrame(point.frames[1], block_frames_)};
  if (!compressed_) {
    auto element = [&](uint32_t column, int k) {
      const Column& c = columns_[column];
      return c.base + uint64_t{place[k].block} * c.block_stride +
             uint64_t{place[k].offset} * c.element_stride;
    };
    internal::WritePose(
        shape, point, options, out,
        [&](uint32_t, uint32_t joint, int k) {
          return reinterpret_cast<const Quat*>(element(joint, k));
        },
        [&](uint32_t slot, int k) {
          return reinterpret_cast<const Vec3*>(element(joint_count_ + slot, k));
        });
    PrefetchPredicted(point.frames[0], options);
    return Status::Ok();
  }
  const CachedBlock* cached[2] = {nullptr, nullptr};
  Status status = LoadBlock(point.frames[0], &cached[0]);
  if (status.ok()) status = LoadBlock(point.frames[1], &cached[1]);
  if (!status.ok()) {
    internal::PoisonOutput(out);
    return status;
  }
  const uint32_t in_unit[2] = {point.frames[0] - UnitOf(point.frames[0]).first_frame,
                               point.frames[1] - UnitOf(point.frames[1]).first_frame};
  internal::WritePose(
      shape, point, options, out,
      [&](uint32_t, uint32_t joint, int k) {
        return &cached[k]->rotations[size_t{joint} * cached[k]->frames + in_unit[k]];
      },
      [&](uint32_t slot, int k) {
        return &cached[k]->translations[size_t{in_unit[k]} * translated_count_ + slot];
      });
  return Status::Ok();
}

}  // namespace mocapdb
