#include "mocapdb/pose_index.h"

#include <algorithm>
#include <cmath>

#include "mocapdb/feature_store.h"
#include "search/pose_index_impl_internal.h"

namespace mocapdb {

PoseIndex::PoseIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseIndex::~PoseIndex() = default;

Result<std::unique_ptr<PoseIndex>> PoseIndex::Build(const FeatureSchema& schema,
                                                    std::vector<PoseIndexMotion> motions) {
  auto impl = std::make_unique<Impl>();
  impl->schema = schema;
  impl->dims = schema.dimensions();
  impl->stride = (impl->dims + 7) / 8 * 8;
  std::sort(motions.begin(), motions.end(),
            [](const PoseIndexMotion& a, const PoseIndexMotion& b) { return a.key < b.key; });
  for (size_t i = 0; i < motions.size(); ++i) {
    const PoseIndexMotion& m = motions[i];
    if (i > 0 && motions[i - 1].key == m.key) {
      return Status::InvalidArgument("pose index: key '" + m.key + "' given twice");
    }
    if (m.values.size() != size_t{m.complete_count} * impl->dims || m.stats.size() != impl->dims) {
      return Status::InvalidArgument("pose index: motion '" + m.key +
                                     "' has features of another size than the schema's");
    }
    impl->motions.push_back({m.key, impl->rows, m.first_complete, m.complete_count});
    impl->rows += m.complete_count;
  }
  impl->motion_by_key.Build(impl->motions.size(),
                            [&](size_t i) { return std::string_view(impl->motions[i].key); });
  // Exact combination of the per-motion statistics, in key order (section 5).
  std::vector<double> count(impl->dims, 0.0), mean(impl->dims, 0.0), m2(impl->dims, 0.0);
  for (const PoseIndexMotion& m : motions) {
    if (m.complete_count == 0) continue;
    const double nb = m.complete_count;
    for (uint32_t d = 0; d < impl->dims; ++d) {
      const double na = count[d];
      const double n = na + nb;
      const double delta = m.stats[d].mean - mean[d];
      mean[d] = mean[d] + delta * nb / n;
      m2[d] = m2[d] + m.stats[d].m2 + delta * delta * na * nb / n;
      count[d] = n;
    }
  }
  impl->mean = mean;
  impl->scale.assign(impl->dims, 1.0);
  impl->root_weight.assign(impl->stride, 0.0f);
  uint32_t d = 0;
  for (const FeatureSpec& f : schema.features()) {
    const uint32_t n = ValueCount(f.quantity);
    double variance = 0.0;
    for (uint32_t i = 0; i < n; ++i) {
      variance += count[d + i] > 0 ? m2[d + i] / count[d + i] : 0.0;
    }
    double s = std::sqrt(variance / n);
    if (!(s > 0.0) || !std::isfinite(s)) s = 1.0;
    for (uint32_t i = 0; i < n; ++i) {
      impl->scale[d + i] = s;
      impl->root_weight[d + i] = static_cast<float>(std::sqrt(f.weight));
    }
    d += n;
  }
  internal::IndexFloats values(impl->rows * impl->stride, 0.0f);
  for (size_t i = 0; i < motions.size(); ++i) {
    float* out = values.data() + impl->motions[i].first_row * impl->stride;
    const float* in = motions[i].values.data();
    for (uint32_t r = 0; r < motions[i].complete_count; ++r) {
      for (uint32_t k = 0; k < impl->dims; ++k) {
        out[k] =
            static_cast<float>((in[k] - impl->mean[k]) / impl->scale[k]) * impl->root_weight[k];
        // A NaN or infinity would make every bound and cost it touches meaningless.
        if (!std::isfinite(out[k])) {
          return Status::InvalidArgument("pose index: motion '" + motions[i].key + "' frame " +
                                         std::to_string(uint64_t{motions[i].first_complete} + r) +
                                         ": feature value " + std::to_string(k) +
                                         " is not finite (" + std::to_string(in[k]) +
                                         (std::isfinite(in[k]) ? ", normalised" : "") + ")");
        }
      }
      out += impl->stride;
      in += impl->dims;
    }
  }
  internal::IndexFloats lo16, hi16, lo64, hi64;
  internal::BuildBounds(values.data(), impl->rows, impl->stride, kSmallBlock, &lo16, &hi16);
  internal::BuildBounds(values.data(), impl->rows, impl->stride, kLargeBlock, &lo64, &hi64);
  impl->tree = internal::BuildBlockTree(lo16, hi16, impl->dims, impl->stride);
  impl->values = internal::IndexArray<float>(std::move(values));
  impl->lo64 = internal::IndexArray<float>(std::move(lo64));
  impl->hi64 = internal::IndexArray<float>(std::move(hi64));
  return std::unique_ptr<PoseIndex>(new PoseIndex(std::move(impl)));
}

Status PoseIndex::CollectMotions(const Database& db, const FeatureSchema& schema,
                                 std::vector<PoseIndexMotion>* motions,
                                 std::vector<LeftOutMotion>* left_out) {
  Status failure;
  Status listed = db.ForEachMotion([&](const MotionRef& ref) {
    if (!failure.ok()) return;
    Result<FeatureSectionView> view = ReadMotionFeatures(db, ref, schema);
    // Missing, stale or frameless features leave the motion out, said why; damage fails.
    Result<std::optional<std::string>> why = WhyNotSearchable(db, ref, schema, view);
    if (!why.ok()) {
      failure = why.status();
      return;
    }
    if (*why) {
      left_out->push_back({std::string(ref.key()), std::move(**why)});
      return;
    }
    const size_t first = size_t{view->first_complete} * view->dimensions;
    motions->push_back(
        {std::string(ref.key()), view->first_complete, view->complete_count,
         view->values.subspan(first, size_t{view->complete_count} * view->dimensions),
         view->stats});
  });
  if (!failure.ok()) return failure;
  return listed;
}

Result<std::unique_ptr<PoseIndex>> PoseIndex::Build(const FeatureSchema& schema,
                                                    std::vector<PoseIndexMotion> motions,
                                                    std::vector<LeftOutMotion> left_out,
                                                    std::optional<PhaseIndex> phases) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<PoseIndex> index, Build(schema, std::move(motions)));
  std::sort(left_out.begin(), left_out.end(),
            [](const LeftOutMotion& a, const LeftOutMotion& b) { return a.key < b.key; });
  index->impl_->left_out = std::move(left_out);
  index->impl_->phases = std::move(phases);
  return index;
}

const FeatureSchema& PoseIndex::schema() const { return impl_->schema; }
uint32_t PoseIndex::dimensions() const { return impl_->dims; }
uint64_t PoseIndex::frame_count() const { return impl_->rows; }
size_t PoseIndex::motion_count() const { return impl_->motions.size(); }
const std::vector<LeftOutMotion>& PoseIndex::left_out() const { return impl_->left_out; }
const std::string& PoseIndex::open_note() const { return impl_->open_note; }
double PoseIndex::mean(uint32_t d) const { return impl_->mean[d]; }
double PoseIndex::scale(uint32_t d) const { return impl_->scale[d]; }
uint64_t PoseIndex::feature_bytes() const { return impl_->values.size() * sizeof(float); }
uint64_t PoseIndex::bound_bytes() const {
  return (impl_->lo64.size() + impl_->hi64.size()) * sizeof(float) + impl_->tree.bytes();
}

Result<std::vector<float>> PoseIndex::StoredFeatures(std::string_view key, uint32_t frame) const {
  const internal::IndexedMotion* m = impl_->FindMotion(key);
  if (m == nullptr) {
    for (const LeftOutMotion& left : impl_->left_out) {
      if (left.key == key) return Status::NotFound("pose index: left out: " + left.reason);
    }
    return Status::NotFound("pose index: no motion '" + std::string(key) + "'");
  }
  if (frame < m->first_frame || frame - m->first_frame >= m->rows) {
    return Status::InvalidArgument(
        "pose index: frame " + std::to_string(frame) + " of '" + std::string(key) +
        "' is incomplete (its samples reach outside the motion); its complete frames are " +
        (m->rows == 0 ? std::string("none")
                      : std::to_string(m->first_frame) + " to " +
                            std::to_string(int64_t{m->first_frame} + m->rows - 1)));
  }
  const float* row = impl_->values.data() + (m->first_row + frame - m->first_frame) * impl_->stride;
  return std::vector<float>(row, row + impl_->dims);
}

std::vector<float> PoseIndex::Normalise(std::span<const float> raw) const {
  std::vector<float> out(impl_->dims, 0.0f);
  for (uint32_t d = 0; d < impl_->dims; ++d) {
    out[d] =
        static_cast<float>((raw[d] - impl_->mean[d]) / impl_->scale[d]) * impl_->root_weight[d];
  }
  return out;
}

}  // namespace mocapdb
