// One varying column of a lossy motion over one frame block, as the encoder
// holds it before it is written (spec/format.md 5.3.2 to 5.3.4): the clip
// range, then per segment its bit rate code, ranges and samples. The decoded
// value of a sample is DecodeRotation / DecodeTranslation, which the byte
// decoder (fragment_codec.h) calls too. Internal to lossy/.
#pragma once

#include <cstdint>
#include <vector>

#include "format/file_format_lossy.h"
#include "lossy/value_coding.h"
#include "mocapdb/quaternion.h"

namespace mocapdb::lossy {

// A column's source values: frame f is quats[f * stride] (rotation) or
// vecs[f * stride] (translation).
struct ColumnSource {
  bool rotation = true;
  const Quat* quats = nullptr;
  const Vec3* vecs = nullptr;
  size_t stride = 1;

  // The three coded components of frame f (x, y, z; drop-w for rotations).
  void Components(uint32_t f, float out[3]) const {
    if (rotation) {
      DropW(quats[f * stride], out);
      return;
    }
    const Vec3& v = vecs[f * stride];
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
  }
  // The raw binary32 words of frame f (4 for a rotation, 3 for a translation).
  uint32_t RawWords() const { return rotation ? 4 : 3; }
};

struct ColumnSegmentCode {
  uint8_t code = 0;
  SegmentRange range;
  // frames * 3 samples of `code` bits, or frames * RawWords() binary32 bit
  // patterns for kLossyRawCode.
  std::vector<uint32_t> samples;
};

struct ColumnBlockCode {
  file_format::LossyClipRange clip;
  std::vector<ColumnSegmentCode> segments;
};

// The clip range of frames [begin, end) of a column.
file_format::LossyClipRange ClipRangeOf(const ColumnSource& source, uint32_t begin, uint32_t end);

// The segment range of frames [begin, end) inside `clip`.
SegmentRange SegmentRangeOf(const file_format::LossyClipRange& clip, const ColumnSource& source,
                            uint32_t begin, uint32_t end);

// Codes frames [begin, end) at `code` with `range` (already set in *out).
void CodeSegment(const file_format::LossyClipRange& clip, const ColumnSource& source,
                 uint32_t begin, uint32_t end, uint8_t code, ColumnSegmentCode* out);

// The maps of a column's three components in a segment coded at `bits`.
inline void MapsOf(const file_format::LossyClipRange& clip, const SegmentRange& range,
                   uint32_t bits, ComponentMap maps[3]) {
  for (int c = 0; c < 3; ++c) {
    maps[c] = MapOf(clip.min[c], clip.extent[c], range.qmin[c], range.qext[c], bits);
  }
}

inline Quat DecodeRotation(const ComponentMap maps[3], const uint32_t k[3]) {
  return RebuildW(Decode(maps[0], k[0]), Decode(maps[1], k[1]), Decode(maps[2], k[2]));
}
inline Vec3 DecodeTranslation(const ComponentMap maps[3], const uint32_t k[3]) {
  return Vec3{Decode(maps[0], k[0]), Decode(maps[1], k[1]), Decode(maps[2], k[2])};
}

// The decoded frames of a coded segment: frame i goes to quats[i * stride] or
// vecs[i * stride] (whichever the column is).
void DecodeSegment(const file_format::LossyClipRange& clip, const ColumnSegmentCode& segment,
                   bool rotation, uint32_t frames, Quat* quats, Vec3* vecs, size_t stride);

// The next code up the ladder 0, 1, ..., kMaxLossyBits, kLossyRawCode.
inline uint8_t NextCode(uint8_t code) {
  return code >= file_format::kMaxLossyBits ? file_format::kLossyRawCode
                                            : static_cast<uint8_t>(code + 1);
}

}  // namespace mocapdb::lossy
