#include "scene_import/animation_tracks.h"

#include <algorithm>
#include <cmath>

namespace mocapdb::scene_internal {
namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

template <typename Value>
void SortByTime(std::vector<Key<Value>>* keys) {
  std::stable_sort(keys->begin(), keys->end(),
                   [](const Key<Value>& a, const Key<Value>& b) { return a.time < b.time; });
}

Status NotFinite(const aiNodeAnim& channel, const char* what, const std::string& source_name) {
  return Status::InvalidArgument(source_name + ": node '" + channel.mNodeName.C_Str() + "': a " +
                                 what + " key that is not finite");
}

Result<std::vector<Key<Eigen::Vector3d>>> ReadVectors(const aiVectorKey* keys, unsigned count,
                                                      const aiNodeAnim& channel, const char* what,
                                                      const std::string& source_name) {
  std::vector<Key<Eigen::Vector3d>> out;
  out.reserve(count);
  for (unsigned i = 0; i < count; ++i) {
    const aiVector3D& v = keys[i].mValue;
    Key<Eigen::Vector3d> key{keys[i].mTime, Eigen::Vector3d(v.x, v.y, v.z)};
    if (!std::isfinite(key.time) || !Finite(key.value)) {
      return NotFinite(channel, what, source_name);
    }
    out.push_back(key);
  }
  SortByTime(&out);
  return out;
}

// The last key at or before `time`, and the blend toward the next one.
template <typename Value>
std::pair<size_t, double> Bracket(const std::vector<Key<Value>>& keys, double time) {
  auto after = std::upper_bound(keys.begin(), keys.end(), time,
                                [](double t, const Key<Value>& key) { return t < key.time; });
  if (after == keys.begin()) return {0, 0.0};
  if (after == keys.end()) return {keys.size() - 1, 0.0};
  const size_t before = static_cast<size_t>(after - keys.begin()) - 1;
  const double span = after->time - keys[before].time;
  return {before, span > 0 ? (time - keys[before].time) / span : 0.0};
}

Eigen::Vector3d Lerp(const std::vector<Key<Eigen::Vector3d>>& keys, double time) {
  auto [i, blend] = Bracket(keys, time);
  if (blend == 0.0) return keys[i].value;
  return keys[i].value + blend * (keys[i + 1].value - keys[i].value);
}

Eigen::Quaterniond Slerp(const std::vector<Key<Eigen::Quaterniond>>& keys, double time) {
  auto [i, blend] = Bracket(keys, time);
  if (blend == 0.0) return keys[i].value;
  return keys[i].value.slerp(blend, keys[i + 1].value);
}

template <typename Value, typename Equal>
bool AllEqual(const std::vector<Key<Value>>& keys, Equal equal) {
  return std::all_of(keys.begin(), keys.end(),
                     [&](const Key<Value>& key) { return equal(key.value, keys[0].value); });
}

}  // namespace

bool NodeTrack::HoldsOneValue() const {
  auto same_vector = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a == b; };
  auto same_rotation = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return a.coeffs() == b.coeffs();
  };
  return AllEqual(positions, same_vector) && AllEqual(scales, same_vector) &&
         AllEqual(rotations, same_rotation);
}

Result<NodeTrack> ReadTrack(const aiNodeAnim& channel, const std::string& source_name) {
  NodeTrack track;
  MOCAPDB_ASSIGN_OR_RETURN(track.positions,
                           ReadVectors(channel.mPositionKeys, channel.mNumPositionKeys, channel,
                                       "position", source_name));
  MOCAPDB_ASSIGN_OR_RETURN(track.scales, ReadVectors(channel.mScalingKeys, channel.mNumScalingKeys,
                                                     channel, "scaling", source_name));
  track.rotations.reserve(channel.mNumRotationKeys);
  for (unsigned i = 0; i < channel.mNumRotationKeys; ++i) {
    const aiQuatKey& key = channel.mRotationKeys[i];
    Eigen::Quaterniond q(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
    const double norm = q.norm();
    if (!std::isfinite(key.mTime) || !q.coeffs().allFinite() || !(norm > 0)) {
      return NotFinite(channel, "rotation", source_name);
    }
    q.coeffs() /= norm;
    track.rotations.push_back({key.mTime, q});
  }
  SortByTime(&track.rotations);
  return track;
}

FrameGrid GridOf(const std::vector<const NodeTrack*>& tracks) {
  std::vector<double> times;
  for (const NodeTrack* track : tracks) {
    for (const auto& key : track->positions) times.push_back(key.time);
    for (const auto& key : track->rotations) times.push_back(key.time);
    for (const auto& key : track->scales) times.push_back(key.time);
  }
  std::sort(times.begin(), times.end());
  // Key times are often float32 (glTF's seconds; Assimp's milliseconds from them), and the
  // channels of one frame can differ in their last bits: within 4 float32 ulps is one time.
  times.erase(std::unique(times.begin(), times.end(),
                          [](double a, double b) {
                            return b - a <= 0x1p-21 * std::max({1.0, std::abs(a), std::abs(b)});
                          }),
              times.end());
  FrameGrid grid;
  grid.first = times.front();
  grid.key_times = times.size();
  grid.count = 1;
  if (times.size() == 1) return grid;

  std::vector<double> intervals(times.size() - 1);
  for (size_t i = 0; i + 1 < times.size(); ++i) intervals[i] = times[i + 1] - times[i];
  std::sort(intervals.begin(), intervals.end());
  // The largest group of intervals within 1e-3 of its smallest (float32 times wobble by
  // about 1e-4 of a 120 Hz interval at a few seconds); ties go to the shorter.
  size_t best_begin = 0, best_size = 0;
  for (size_t begin = 0; begin < intervals.size();) {
    size_t end = begin;
    while (end < intervals.size() && intervals[end] <= intervals[begin] * (1 + 1e-3)) ++end;
    if (end - begin > best_size) best_begin = begin, best_size = end - begin;
    begin = end;
  }
  double sum = 0;
  for (size_t i = best_begin; i < best_begin + best_size; ++i) sum += intervals[i];
  const double dominant = sum / static_cast<double>(best_size);
  // The span is a whole number of intervals when the keys are uniform: dividing it out
  // removes the rounding of the single intervals, which would drift over a long take.
  const double span = times.back() - grid.first;
  // A crafted file can make this any size: the caller checks it against its limits.
  const double steps = std::min(std::round(span / dominant), 0x1p62);
  grid.interval = steps >= 1 ? span / steps : dominant;
  grid.count = static_cast<uint64_t>(steps) + 1;
  for (double time : times) {
    const double step = (time - grid.first) / grid.interval;
    if (std::abs(step - std::round(step)) > 1e-3) ++grid.off_grid;
  }
  return grid;
}

RestTransform MakeRest(const aiMatrix4x4& m) {
  RestTransform rest;
  rest.matrix.matrix() << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, 0,
      0, 0, 1;
  Eigen::Matrix3d rotation, scaling;
  rest.matrix.computeRotationScaling(&rotation, &scaling);
  rest.translation = rest.matrix.translation();
  rest.rotation = Eigen::Quaterniond(rotation);
  rest.scale = scaling.diagonal();
  return rest;
}

Eigen::Affine3d LocalTransformAt(const RestTransform& rest, const NodeTrack& track, double time) {
  if (track.positions.empty() && track.rotations.empty() && track.scales.empty()) {
    return rest.matrix;
  }
  Eigen::Affine3d local = Eigen::Affine3d::Identity();
  local.translate(track.positions.empty() ? rest.translation : Lerp(track.positions, time))
      .rotate(track.rotations.empty() ? rest.rotation : Slerp(track.rotations, time))
      .scale(track.scales.empty() ? rest.scale : Lerp(track.scales, time));
  return local;
}

}  // namespace mocapdb::scene_internal
