// Sampling: the pose of a stored motion at a time t in seconds, written into a
// caller's buffer, as an animation runtime asks for it (spec/sampling.md).
//
// Time: frame i of a motion is at t = i * frame_time. A time within 1e-6
// frames of a frame time is that frame exactly. Rounding picks the frame
// before t (kFloor), the closest one (kNearest, ties go up) or blends the two
// around t (kInterpolate): rotations by slerp along the shorter arc (q and -q
// are one rotation), positions by lerp. Looping clamps t to [0, last frame]
// (kClamp) or repeats the motion with period frame_count * frame_time
// (kWrap), where the frame after the last is frame 0: the loop's seam blends
// the last frame into the first over one frame time. A t that is NaN or
// infinite is InvalidArgument, as is a motion with no frames or a frame time
// that is not positive.
//
// Output: a PoseBuffer (database.h) for one frame: rotations has one Quat per
// joint of options.joints (or of every joint when it is empty), in that
// order; root_positions has 1 element; translations has translated_count.
// Any of them may be empty to skip it; a wrong size is InvalidArgument. On an
// error the buffers are left as they were (uncompressed) or NaN (compressed).
//
// Cost: uncompressed motions are read straight from the map (no allocation, no
// lock, no checksum: a sample is like a view, see motion_view.h); the frame's
// place is arithmetic, so a random seek costs what the next frame costs. A
// compressed motion is stored as zstd fragments that decode only whole, so a
// sample first decodes, verifies and caches the frame block that holds each
// frame it needs (a Sampler keeps two blocks; Database::Sample keeps none and
// decodes per call): inside a cached block a seek is as cheap as uncompressed,
// a seek into another block costs one block's decode (all its fragments). A
// lossy motion (spec/format.md 5.3) decodes by segments of 16 frames: a
// Sampler caches two segments, Database::Sample decodes only the one or two
// frames it needs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class SampleRounding : uint8_t { kFloor, kNearest, kInterpolate };
enum class SampleLooping : uint8_t { kClamp, kWrap };

struct SampleOptions {
  SampleRounding rounding = SampleRounding::kInterpolate;
  SampleLooping looping = SampleLooping::kClamp;
  std::span<const uint32_t> joints;  // joint indices in the order wanted; empty = all
};

// Where time t falls: the pose is (1 - alpha) * frames[0] + alpha * frames[1]
// (a slerp for rotations). alpha is 0 unless rounding is kInterpolate.
struct SamplePoint {
  uint32_t frames[2] = {0, 0};
  double alpha = 0.0;
};

// The frame time a time axis uses (spec/sampling.md 1.1): 1/N exactly when
// `frame_time` is within the rounding of its last written decimal of 1/N for
// exactly one integer N (0.016667 is 1/60), else of one NTSC rate N * 1000/1001
// frames per second; `frame_time` itself otherwise. The stored frame time is
// kept as the file wrote it; every time-to-frame conversion goes through here.
double NominalFrameTime(double frame_time);

// The frames and blend weight of time t for a motion of frame_count frames of
// frame_time seconds. Pure arithmetic; InvalidArgument as described above.
Result<SamplePoint> LocateSample(uint32_t frame_count, double frame_time, double t,
                                 SampleRounding rounding, SampleLooping looping);

// Samples one motion many times. Built once (it resolves every column, and for
// a compressed motion owns a cache of two decoded frame blocks), then each
// Sample() allocates nothing and takes no lock; a random seek costs the same
// as the next frame (compressed: inside the cached blocks).
//
// Lifetime: holds the motion's committed state as its MotionRef does (it
// samples that state across Refresh, Commit and Compact) and borrows the
// Database, which must stay open (compressed motions are read through it). Thread safety: one
// Sampler per thread (Sample() updates the block cache); many Samplers may share a Database.
class Sampler {
 public:
  static Result<Sampler> Create(const Database& database, const MotionRef& motion);

  Sampler(Sampler&&) noexcept;
  Sampler& operator=(Sampler&&) noexcept;
  ~Sampler();

  const MotionRef& motion() const { return motion_; }

  // The pose at time t (see the top of this file).
  Status Sample(double t, const SampleOptions& options, const PoseBuffer& out);

 private:
  struct Column;
  struct CachedBlock;
  struct CacheUnit {
    uint32_t index = 0;
    uint32_t first_frame = 0;
    uint32_t block_end = 0;  // the frame after its block's last (past the motion's end too)
  };
  Sampler() = default;
  CacheUnit UnitOf(uint32_t frame) const;
  Status LoadBlock(uint32_t frame, const CachedBlock** loaded);
  void PrefetchPredicted(uint32_t frame, const SampleOptions& options);
  static constexpr int64_t kMaxPredictedStep = 16;  // frames

  const Database* database_ = nullptr;
  MotionRef motion_;
  const std::string* path_ = nullptr;  // the Database's, for messages
  // From the checked entry (not MotionRef's public copy).
  uint32_t frame_count_ = 0;
  double frame_time_ = 0.0;
  uint32_t joint_count_ = 0;
  uint32_t translated_count_ = 0;
  bool root_translated_ = false;
  bool compressed_ = false;
  uint32_t block_frames_ = 1;
  uint32_t cached_frames_ = 1;   // compressed: frames per cached unit (a block, or a lossy segment)
  std::vector<Column> columns_;  // uncompressed: joints, then translation slots
  std::vector<CachedBlock> blocks_;  // compressed: two slots
  uint32_t next_victim_ = 0;
  uint32_t last_frame_ = 0;  // uncompressed: frames[0] of the last sample
};

}  // namespace mocapdb
