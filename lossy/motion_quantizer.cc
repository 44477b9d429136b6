#include "lossy/motion_quantizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lossy/vertex_error.h"

namespace mocapdb::lossy {
namespace ff = file_format;
namespace {

// The first guess of each column's rate leaves the other half of the bound to
// the columns above and below it on its chain.
constexpr double kOwnShare = 0.5;
// Steps down per column once the bound holds (each costs one measurement of
// the segment).
constexpr int kLowerSteps = 8;
constexpr uint32_t kHistogramBins = 4096;

struct ColumnInfo {
  uint32_t column = 0;
  uint32_t joint = 0;  // the joint the column belongs to
  ColumnSource source;
  double reach = 0.0;  // rotations: the farthest virtual vertex it moves
};

// The farthest virtual vertex a rotation of each joint moves: the shell plus
// the longest chain of its descendants' local translations over the motion.
std::vector<double> ReachOf(const Motion& motion, double shell) {
  const Skeleton& skeleton = *motion.skeleton;
  const size_t joints = skeleton.joint_count();
  std::vector<double> length(joints, 0.0);
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    const Vec3* translations = motion.translations.data() + size_t{f} * motion.translated_count();
    for (size_t j = 0; j < joints; ++j) {
      if (f > 0 && skeleton.joint(j).translation_slot < 0) continue;
      const Vec3 t = LocalTranslation(skeleton.joint(j), translations);
      length[j] =
          std::max(length[j], std::sqrt(double{t.x} * t.x + double{t.y} * t.y + double{t.z} * t.z));
    }
  }
  std::vector<double> reach(joints, shell);
  for (size_t j = joints; j-- > 0;) {
    const int32_t parent = skeleton.joint(j).parent;
    if (parent >= 0) reach[parent] = std::max(reach[parent], length[j] + reach[j]);
  }
  return reach;
}

// Does joint `a` descend from joint `b`?
bool IsBelow(const Skeleton& skeleton, size_t a, size_t b) {
  for (int64_t p = skeleton.joint(a).parent; p >= 0; p = skeleton.joint(p).parent) {
    if (static_cast<size_t>(p) == b) return true;
  }
  return false;
}

// Chord of the rotation between two quaternions (2 sin(theta / 2)), binary64.
double RotationChord(const Quat& source, const Quat& decoded) {
  const double a[4] = {source.w, source.x, source.y, source.z};
  const double b[4] = {decoded.w, decoded.x, decoded.y, decoded.z};
  const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
  const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
  const double dot = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) / (na * nb);
  return 2.0 * std::sqrt(std::max(0.0, 1.0 - std::min(1.0, dot * dot)));
}

// One segment's search: the decoded pose rows of its frames and the source's
// world poses, kept while the rates change.
class SegmentSearch {
 public:
  SegmentSearch(const Motion& motion, const std::vector<ColumnInfo>& columns,
                const LossyParameters& parameters)
      : motion_(motion),
        columns_(columns),
        parameters_(parameters),
        meter_(*motion.skeleton, parameters.shell) {
    const Skeleton& skeleton = *motion.skeleton;
    // Joints are in depth-first order: a subtree is the joint and the run of
    // joints after it that descend from it.
    subtree_end_.resize(skeleton.joint_count());
    for (size_t j = skeleton.joint_count(); j-- > 0;) {
      size_t end = j + 1;
      while (end < skeleton.joint_count() && IsBelow(skeleton, end, j)) end = subtree_end_[end];
      subtree_end_[j] = end;
    }
    chains_.resize(skeleton.joint_count());
    std::vector<int64_t> ordinal_of(motion.joint_count() + motion.translated_count(), -1);
    for (size_t o = 0; o < columns.size(); ++o) ordinal_of[columns[o].column] = int64_t(o);
    for (size_t j = 0; j < skeleton.joint_count(); ++j) {
      for (int64_t a = int64_t(j); a >= 0; a = skeleton.joint(a).parent) {
        if (ordinal_of[a] >= 0) chains_[j].push_back(uint32_t(ordinal_of[a]));
        const int32_t slot = skeleton.joint(a).translation_slot;
        if (slot >= 0 && ordinal_of[motion.joint_count() + slot] >= 0) {
          chains_[j].push_back(uint32_t(ordinal_of[motion.joint_count() + slot]));
        }
      }
    }
  }

  // Chooses the codes of frames [begin, end) (inside one block with clip
  // ranges `clips`) and adds every joint's error in every frame to *errors.
  void Run(uint32_t begin, uint32_t end, const ColumnBlockCode* const* cells_in,
           ColumnSegmentCode* const* out, std::vector<double>* errors) {
    const uint32_t frames = end - begin;
    const size_t m = motion_.joint_count();
    const size_t t = motion_.translated_count();
    rotations_.assign(motion_.rotations.begin() + begin * m, motion_.rotations.begin() + end * m);
    translations_.assign(motion_.translations.begin() + begin * t,
                         motion_.translations.begin() + end * t);
    source_world_.resize(frames);
    for (uint32_t i = 0; i < frames; ++i) {
      meter_.WorldPose(&motion_.rotations[(begin + i) * m], &motion_.translations[(begin + i) * t],
                       &source_world_[i]);
    }
    own_.assign(columns_.size(), 0.0);
    for (size_t o = 0; o < columns_.size(); ++o) {
      ColumnSegmentCode& code = *out[o];
      code.range = SegmentRangeOf(cells_in[o]->clip, columns_[o].source, begin, end);
      for (uint8_t c = 0;; c = NextCode(c)) {
        own_[o] = Apply(o, cells_in[o]->clip, begin, end, c, &code);
        if (own_[o] <= kOwnShare * parameters_.bound || c == ff::kLossyRawCode) break;
      }
    }
    per_joint_.resize(size_t{frames} * m);
    decoded_world_.resize(frames);
    Measure(frames);
    for (;;) {
      size_t worst = 0;
      for (size_t i = 1; i < per_joint_.size(); ++i) {
        if (per_joint_[i] > per_joint_[worst]) worst = i;
      }
      if (per_joint_.empty() || per_joint_[worst] <= parameters_.bound) break;
      int64_t pick = -1;
      for (uint32_t o : chains_[worst % m]) {
        if (out[o]->code == ff::kLossyRawCode) continue;
        if (pick < 0 || own_[o] > own_[pick]) pick = o;
      }
      if (pick < 0) break;  // every column on the chain exact: nothing left to raise
      own_[pick] = Apply(size_t(pick), cells_in[pick]->clip, begin, end, NextCode(out[pick]->code),
                         out[pick]);
      MeasureSubtree(frames, columns_[pick].joint);
    }
    // The raises went one column at a time and may have left others higher
    // than the bound needs: each column goes down while it still holds.
    for (size_t o = 0; o < columns_.size(); ++o) {
      for (int step = 0; step < kLowerSteps && out[o]->code > 0; ++step) {
        const uint8_t code = out[o]->code;
        const uint8_t lower = code == ff::kLossyRawCode ? ff::kMaxLossyBits : code - 1;
        const double own = Apply(o, cells_in[o]->clip, begin, end, lower, out[o]);
        MeasureSubtree(frames, columns_[o].joint);
        if (Worst() <= parameters_.bound) {
          own_[o] = own;
          continue;
        }
        Apply(o, cells_in[o]->clip, begin, end, code, out[o]);
        MeasureSubtree(frames, columns_[o].joint);
        break;
      }
    }
    errors->insert(errors->end(), per_joint_.begin(), per_joint_.end());
  }

 private:
  // Codes column o at `code` into *segment, writes its decoded values into the
  // pose rows and returns its own worst displacement.
  double Apply(size_t o, const ff::LossyClipRange& clip, uint32_t begin, uint32_t end, uint8_t code,
               ColumnSegmentCode* segment) {
    const ColumnInfo& info = columns_[o];
    const uint32_t frames = end - begin;
    const size_t m = motion_.joint_count();
    const size_t t = motion_.translated_count();
    CodeSegment(clip, info.source, begin, end, code, segment);
    double own = 0.0;
    if (info.source.rotation) {
      Quat* rows = rotations_.data() + info.column;
      DecodeSegment(clip, *segment, true, frames, rows, nullptr, m);
      for (uint32_t i = 0; i < frames; ++i) {
        own = std::max(own,
                       RotationChord(info.source.quats[(begin + i) * m], rows[i * m]) * info.reach);
      }
    } else {
      Vec3* rows = translations_.data() + (info.column - m);
      DecodeSegment(clip, *segment, false, frames, nullptr, rows, t);
      for (uint32_t i = 0; i < frames; ++i) {
        const Vec3& s = info.source.vecs[(begin + i) * t];
        const Vec3& d = rows[i * t];
        const double dx = double{s.x} - d.x, dy = double{s.y} - d.y, dz = double{s.z} - d.z;
        own = std::max(own, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
    return std::isnan(own) ? INFINITY : own;
  }

  double Worst() const {
    double worst = 0.0;
    for (double e : per_joint_) {
      if (std::isnan(e)) return INFINITY;
      worst = std::max(worst, e);
    }
    return worst;
  }

  void Measure(uint32_t frames) {
    const size_t m = motion_.joint_count();
    const size_t t = motion_.translated_count();
    for (uint32_t i = 0; i < frames; ++i) {
      meter_.WorldPose(&rotations_[i * m], &translations_[i * t], &decoded_world_[i]);
      meter_.JointErrors(source_world_[i], decoded_world_[i], &per_joint_[i * m]);
    }
  }

  // After a change of a column of `joint`: only its subtree moved.
  void MeasureSubtree(uint32_t frames, uint32_t joint) {
    const size_t m = motion_.joint_count();
    const size_t t = motion_.translated_count();
    const size_t end = subtree_end_[joint];
    for (uint32_t i = 0; i < frames; ++i) {
      meter_.WorldPose(&rotations_[i * m], &translations_[i * t], joint, end, &decoded_world_[i]);
      meter_.JointErrors(source_world_[i], decoded_world_[i], joint, end, &per_joint_[i * m]);
    }
  }

  const Motion& motion_;
  const std::vector<ColumnInfo>& columns_;
  LossyParameters parameters_;
  VertexErrorMeter meter_;
  std::vector<std::vector<uint32_t>> chains_;  // per joint: the ordinals moving it
  std::vector<Quat> rotations_;
  std::vector<Vec3> translations_;
  std::vector<std::vector<WorldJoint>> source_world_;
  std::vector<std::vector<WorldJoint>> decoded_world_;  // per frame
  std::vector<size_t> subtree_end_;
  std::vector<double> own_;
  std::vector<double> per_joint_;
};

Status CheckFinite(const Motion& motion, std::string_view key) {
  auto finite = [](float v) { return std::isfinite(v); };
  for (size_t i = 0; i < motion.rotations.size(); ++i) {
    const Quat& q = motion.rotations[i];
    if (!finite(q.w) || !finite(q.x) || !finite(q.y) || !finite(q.z)) {
      return Status::InvalidArgument("motion '" + std::string(key) + "': frame " +
                                     std::to_string(i / motion.joint_count()) + ", joint " +
                                     std::to_string(i % motion.joint_count()) +
                                     ": a rotation that is not finite cannot be "
                                     "encoded lossy");
    }
  }
  for (size_t i = 0; i < motion.translations.size(); ++i) {
    const Vec3& v = motion.translations[i];
    if (!finite(v.x) || !finite(v.y) || !finite(v.z)) {
      return Status::InvalidArgument("motion '" + std::string(key) + "': frame " +
                                     std::to_string(i / motion.translated_count()) +
                                     ", translation slot " +
                                     std::to_string(i % motion.translated_count()) +
                                     ": a position that is not finite cannot be encoded lossy");
    }
  }
  return Status::Ok();
}

// Max and nearest-rank 99th percentile; the percentile from a histogram over
// [0, bound] so that memory does not grow with the motion.
class ErrorStatistics {
 public:
  explicit ErrorStatistics(double bound) : bound_(bound), bins_(kHistogramBins + 1, 0) {}
  void Add(const std::vector<double>& errors) {
    for (double e : errors) {
      max_ = std::max(max_, e);
      const double at = e / bound_ * kHistogramBins;
      ++bins_[at >= kHistogramBins ? kHistogramBins : static_cast<size_t>(std::ceil(at))];
      ++count_;
    }
  }
  double max() const { return max_; }
  double p99() const {
    if (count_ == 0) return 0.0;
    const uint64_t rank = (count_ * 99 + 99) / 100;
    uint64_t seen = 0;
    for (size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen >= rank) return std::min(max_, bound_ * double(i) / kHistogramBins);
    }
    return max_;
  }

 private:
  double bound_;
  std::vector<uint64_t> bins_;
  uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace

Result<QuantizedMotion> QuantizeMotion(const Motion& motion, const std::vector<bool>& constant,
                                       uint32_t block_frames, const LossyParameters& parameters,
                                       std::string_view key) {
  if (!(parameters.bound > 0.0) || !(parameters.shell > 0.0) || !std::isfinite(parameters.bound) ||
      !std::isfinite(parameters.shell)) {
    return Status::InvalidArgument("motion '" + std::string(key) +
                                   "': the lossy bound and shell must be positive and finite");
  }
  MOCAPDB_RETURN_IF_ERROR(CheckFinite(motion, key));
  const uint32_t m = static_cast<uint32_t>(motion.joint_count());
  const uint32_t t = static_cast<uint32_t>(motion.translated_count());
  const std::vector<double> reach = ReachOf(motion, parameters.shell);
  QuantizedMotion out;
  out.block_frames = block_frames;
  out.block_count =
      static_cast<uint32_t>((uint64_t{motion.frame_count} + block_frames - 1) / block_frames);
  std::vector<ColumnInfo> columns;
  for (uint32_t c = 0; c < m + t; ++c) {
    if (constant[c]) continue;
    ColumnInfo info;
    info.column = c;
    if (c < m) {
      info.joint = c;
      info.source = ColumnSource{true, motion.rotations.data() + c, nullptr, m};
      info.reach = reach[c];
    } else {
      info.joint = motion.skeleton->translated_joints()[c - m];
      info.source = ColumnSource{false, nullptr, motion.translations.data() + (c - m), t};
    }
    out.varying.push_back(c);
    columns.push_back(info);
  }
  const size_t v = columns.size();
  out.cells.resize(size_t{out.block_count} * v);
  SegmentSearch search(motion, columns, parameters);
  ErrorStatistics statistics(parameters.bound);
  std::vector<double> errors;
  std::vector<const ColumnBlockCode*> cells_in(v);
  std::vector<ColumnSegmentCode*> segments(v);
  for (uint32_t b = 0; b < out.block_count; ++b) {
    const uint32_t first = b * block_frames;
    const uint32_t last = std::min(motion.frame_count, first + block_frames);
    const uint32_t count = (last - first + ff::kLossySegmentFrames - 1) / ff::kLossySegmentFrames;
    for (size_t o = 0; o < v; ++o) {
      ColumnBlockCode& cell = out.cells[size_t{b} * v + o];
      cell.clip = ClipRangeOf(columns[o].source, first, last);
      cell.segments.resize(count);
      cells_in[o] = &cell;
    }
    for (uint32_t s = 0; s < count; ++s) {
      const uint32_t begin = first + s * ff::kLossySegmentFrames;
      const uint32_t end = std::min(last, begin + ff::kLossySegmentFrames);
      for (size_t o = 0; o < v; ++o) segments[o] = &out.cells[size_t{b} * v + o].segments[s];
      errors.clear();
      if (v > 0) search.Run(begin, end, cells_in.data(), segments.data(), &errors);
      statistics.Add(errors);
    }
  }
  out.max_error = statistics.max();
  out.p99_error = statistics.p99();
  return out;
}

}  // namespace mocapdb::lossy
