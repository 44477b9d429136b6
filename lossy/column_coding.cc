#include "lossy/column_coding.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mocapdb::lossy {
namespace ff = file_format;

ff::LossyClipRange ClipRangeOf(const ColumnSource& source, uint32_t begin, uint32_t end) {
  float lo[3] = {INFINITY, INFINITY, INFINITY};
  float hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (uint32_t f = begin; f < end; ++f) {
    float v[3];
    source.Components(f, v);
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], v[c]);
      hi[c] = std::max(hi[c], v[c]);
    }
  }
  ff::LossyClipRange clip;
  for (int c = 0; c < 3; ++c) {
    if (!(lo[c] <= hi[c]) || !std::isfinite(hi[c] - lo[c])) continue;  // raw is used then
    clip.min[c] = lo[c];
    clip.extent[c] = hi[c] - lo[c];
  }
  return clip;
}

SegmentRange SegmentRangeOf(const ff::LossyClipRange& clip, const ColumnSource& source,
                            uint32_t begin, uint32_t end) {
  float lo[3] = {1, 1, 1};
  float hi[3] = {0, 0, 0};
  for (uint32_t f = begin; f < end; ++f) {
    float v[3];
    source.Components(f, v);
    for (int c = 0; c < 3; ++c) {
      const float n = Normalize(v[c], clip.min[c], clip.extent[c]);
      lo[c] = std::min(lo[c], n);
      hi[c] = std::max(hi[c], n);
    }
  }
  SegmentRange range;
  for (int c = 0; c < 3; ++c) {
    if (!(lo[c] <= hi[c])) continue;
    const int qmin = std::clamp(static_cast<int>(std::floor(lo[c] * 255.0f)), 0, 255);
    const int qmax = std::clamp(static_cast<int>(std::ceil(hi[c] * 255.0f)), qmin, 255);
    range.qmin[c] = static_cast<uint8_t>(qmin);
    range.qext[c] = static_cast<uint8_t>(qmax - qmin);
  }
  return range;
}

void CodeSegment(const ff::LossyClipRange& clip, const ColumnSource& source, uint32_t begin,
                 uint32_t end, uint8_t code, ColumnSegmentCode* out) {
  out->code = code;
  out->samples.clear();
  if (code == ff::kLossyRawCode) {
    for (uint32_t f = begin; f < end; ++f) {
      uint32_t words[4];
      if (source.rotation) {
        std::memcpy(words, &source.quats[f * source.stride], 16);
      } else {
        std::memcpy(words, &source.vecs[f * source.stride], 12);
      }
      out->samples.insert(out->samples.end(), words, words + source.RawWords());
    }
    return;
  }
  if (code == 0) return;
  ComponentMap maps[3];
  MapsOf(clip, out->range, code, maps);
  for (uint32_t f = begin; f < end; ++f) {
    float v[3];
    source.Components(f, v);
    for (int c = 0; c < 3; ++c) out->samples.push_back(Encode(v[c], maps[c], code));
  }
}

void DecodeSegment(const ff::LossyClipRange& clip, const ColumnSegmentCode& segment, bool rotation,
                   uint32_t frames, Quat* quats, Vec3* vecs, size_t stride) {
  if (segment.code == ff::kLossyRawCode) {
    const uint32_t words = rotation ? 4 : 3;
    for (uint32_t i = 0; i < frames; ++i) {
      float values[4];
      std::memcpy(values, &segment.samples[size_t{i} * words], words * 4);
      if (rotation) {
        quats[i * stride] = Quat{values[0], values[1], values[2], values[3]};
      } else {
        vecs[i * stride] = Vec3{values[0], values[1], values[2]};
      }
    }
    return;
  }
  static constexpr uint32_t kZero[3] = {0, 0, 0};
  ComponentMap maps[3];
  MapsOf(clip, segment.range, segment.code, maps);
  for (uint32_t i = 0; i < frames; ++i) {
    const uint32_t* k = segment.code == 0 ? kZero : &segment.samples[size_t{i} * 3];
    if (rotation) {
      quats[i * stride] = DecodeRotation(maps, k);
    } else {
      vecs[i * stride] = DecodeTranslation(maps, k);
    }
  }
}

}  // namespace mocapdb::lossy
