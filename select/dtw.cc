#include "mocapdb/dtw.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "mocapdb/frame_distance.h"
#include "motion/euler.h"
#include "select/angle_kernel_internal.h"

namespace mocapdb {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The cost of cell (i, k): sum over joints of weight * angle, the joints in
// kLanes independent partial sums (one vector) added in a fixed order at the
// end, so the compiler vectorises without reassociating anything.
template <typename Kernel>
inline float CellCost(const float* __restrict q, const float* __restrict c,
                      const float* __restrict weights, size_t stride) {
  constexpr size_t kLanes = MotionWindow::kLanes;
  // Separate pointers with size_t indices: with 32-bit index arithmetic the
  // compiler cannot prove the loads contiguous and emulates gathers.
  const float *qw = q, *qx = q + stride, *qy = q + 2 * stride, *qz = q + 3 * stride;
  const float *cw = c, *cx = c + stride, *cy = c + 2 * stride, *cz = c + 3 * stride;
  float partial[kLanes] = {};
  for (size_t j0 = 0; j0 < stride; j0 += kLanes) {
    for (size_t l = 0; l < kLanes; ++l) {
      const size_t j = j0 + l;
      partial[l] +=
          weights[j] * Kernel::Apply(qw[j], qx[j], qy[j], qz[j], cw[j], cx[j], cy[j], cz[j]);
    }
  }
  float sum = 0.0f;
  for (size_t l = 0; l < kLanes; ++l) sum += partial[l];
  return sum;
}

// costs[k] for k in [first, last] of row i: the hot loop of selection, built for
// AVX2 as well as the baseline ISA where the compiler supports function
// multi-versioning (chosen once at load time).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void CostRow(JointDistance metric, const MotionWindow& query, uint32_t i,
             const MotionWindow& candidate, const float* weights, uint32_t first, uint32_t last,
             float* costs) {
  const float* q = query.frame(i);
  const size_t stride = candidate.stride();
  // The metric is chosen here, once per row; each loop is vectorised on its own.
  switch (metric) {
    case JointDistance::kGeodesicAngle:
      for (uint32_t k = first; k <= last; ++k) {
        costs[k] =
            CellCost<select_internal::GeodesicAngleKernel>(q, candidate.frame(k), weights, stride);
      }
      return;
    case JointDistance::kQuaternionChord:
      for (uint32_t k = first; k <= last; ++k) {
        costs[k] = CellCost<select_internal::QuaternionChordKernel>(q, candidate.frame(k), weights,
                                                                    stride);
      }
      return;
  }
}

// The band's columns [first, last] of row i; first > last when none.
struct BandRow {
  int64_t first;
  int64_t last;
};

BandRow BandOf(uint32_t i, uint32_t n, uint32_t m, const DtwOptions& options) {
  if (!options.band_radius || n == 1) return BandRow{0, int64_t{m} - 1};
  const int64_t rows = n - 1, cols = m - 1;
  const int64_t reach = int64_t{*options.band_radius} * std::max(rows, cols);
  const int64_t center = int64_t{i} * cols;
  // k * rows in [center - reach, center + reach], k in [0, m-1].
  int64_t low = center - reach;
  int64_t first = low <= 0 ? 0 : (low + rows - 1) / rows;
  int64_t last = std::min(cols, (center + reach) / rows);
  return BandRow{first, last};
}

}  // namespace

double ReferenceJointDistance(JointDistance metric, const Quat& a, const Quat& b) {
  switch (metric) {
    case JointDistance::kGeodesicAngle:
      return GeodesicAngleD(ToQuatD(a), ToQuatD(b));
    case JointDistance::kQuaternionChord: {
      const double dot =
          std::fabs(double{a.w} * b.w + double{a.x} * b.x + double{a.y} * b.y + double{a.z} * b.z);
      return std::sqrt(std::max(2.0 - 2.0 * dot, 0.0));
    }
  }
  return GeodesicAngleD(ToQuatD(a), ToQuatD(b));
}

DtwResult DtwComputer::Run(const MotionWindow& query, const MotionWindow& candidate,
                           std::span<const float> weights, const DtwOptions& options,
                           double abandon_above) {
  const uint32_t n = query.frames(), m = candidate.frames();
  if (n == 0 || m == 0) return DtwResult{};
  // Padding joints hold identity in both windows; weight 0 keeps them out.
  weights_.assign(candidate.stride(), 0.0f);
  std::copy(weights.begin(), weights.end(), weights_.begin());
  costs_.resize(m);
  CostRow(options.joint_distance, query, n - 1, candidate, weights_.data(), m - 1, m - 1,
          costs_.data());
  const double last_cell = n == 1 && m == 1 ? 0.0 : costs_[m - 1];
  CostRow(options.joint_distance, query, 0, candidate, weights_.data(), 0, 0, costs_.data());
  const double bound = costs_[0] + last_cell;
  if (bound > abandon_above) return DtwResult{bound, true};

  previous_.assign(m, kInfinity);
  current_.assign(m, kInfinity);
  for (uint32_t i = 0; i < n; ++i) {
    BandRow band = BandOf(i, n, m, options);
    if (band.first <= band.last) {
      CostRow(options.joint_distance, query, i, candidate, weights_.data(),
              static_cast<uint32_t>(band.first), static_cast<uint32_t>(band.last), costs_.data());
    }
    std::fill(current_.begin(), current_.end(), kInfinity);
    double row_min = kInfinity;
    for (int64_t k = band.first; k <= band.last; ++k) {
      double best;
      if (i == 0) {
        best = k == 0 ? 0.0 : current_[k - 1];
      } else {
        best = previous_[k];
        if (k > 0) best = std::min({best, current_[k - 1], previous_[k - 1]});
      }
      current_[k] = costs_[k] + best;
      row_min = std::min(row_min, current_[k]);
    }
    if (i + 1 < n && row_min + last_cell > abandon_above) {
      return DtwResult{row_min + last_cell, true};
    }
    std::swap(previous_, current_);
  }
  double distance = previous_[m - 1];
  return DtwResult{std::isnan(distance) ? kInfinity : distance, false};
}

double ReferenceDtw(const MotionWindow& query, const MotionWindow& candidate,
                    std::span<const float> weights, const DtwOptions& options) {
  const uint32_t n = query.frames(), m = candidate.frames();
  if (n == 0 || m == 0) return kInfinity;
  std::vector<double> table(size_t{n} * m, kInfinity);
  auto at = [&](uint32_t i, uint32_t k) -> double& { return table[size_t{i} * m + k]; };
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t k = 0; k < m; ++k) {
      if (options.band_radius) {
        int64_t skew = int64_t{i} * (m - 1) - int64_t{k} * (n - 1);
        int64_t reach = int64_t{*options.band_radius} * std::max(n - 1, m - 1);
        if (std::llabs(skew) > reach) continue;
      }
      double cost = 0.0;
      for (uint32_t j = 0; j < query.joints(); ++j) {
        cost += weights[j] * ReferenceJointDistance(options.joint_distance, query.Get(j, i),
                                                    candidate.Get(j, k));
      }
      double best = 0.0;
      if (i > 0 || k > 0) {
        best = kInfinity;
        if (i > 0) best = std::min(best, at(i - 1, k));
        if (k > 0) best = std::min(best, at(i, k - 1));
        if (i > 0 && k > 0) best = std::min(best, at(i - 1, k - 1));
      }
      at(i, k) = cost + best;
    }
  }
  double distance = at(n - 1, m - 1);
  return std::isnan(distance) ? kInfinity : distance;
}

}  // namespace mocapdb
