#include "features/feature_section.h"

#include <cmath>
#include <cstring>

#include "format/checksum.h"

namespace mocapdb {
namespace {

constexpr char kMagic[8] = {'M', 'C', 'D', 'B', 'F', 'E', 'A', 'T'};
constexpr uint32_t kVersion = 2;  // 1 (no content fingerprint) is still read
constexpr size_t kHeaderBytes = 64;

size_t Pad8(size_t n) { return (n + 7) & ~size_t{7}; }

template <typename T>
void Store(std::byte* at, T value) {
  std::memcpy(at, &value, sizeof value);  // the supported hosts are little-endian
}
template <typename T>
T Load(const std::byte* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

// The exact length of a section, or 0 when it would not fit in size_t.
size_t SectionLength(size_t key, uint64_t frames, uint64_t dims) {
  uint64_t per_frame = 4 * dims + 1;
  if (frames > (SIZE_MAX / 2) / per_frame) return 0;
  return kHeaderBytes + Pad8(key) + 16 * dims + frames * per_frame;
}

}  // namespace

std::string FeatureSectionName(std::string_view key) {
  uint64_t hash = Checksum64(key.data(), key.size(), ChecksumSeed::kKey);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string name = "features/";
  for (int shift = 60; shift >= 0; shift -= 4) name += kHex[(hash >> shift) & 15];
  return name;
}

std::vector<std::byte> EncodeFeatureSection(std::string_view key, uint64_t schema_hash,
                                            uint64_t content_fingerprint, const MotionFeatures& f) {
  std::vector<std::byte> out(SectionLength(key.size(), f.frame_count, f.dimensions));
  std::byte* p = out.data();
  std::memcpy(p, kMagic, 8);
  Store<uint32_t>(p + 8, kVersion);
  Store<uint32_t>(p + 12, f.dimensions);
  Store<uint32_t>(p + 16, f.frame_count);
  Store<uint32_t>(p + 20, static_cast<uint32_t>(key.size()));
  Store<double>(p + 24, f.frame_time);
  Store<uint64_t>(p + 32, schema_hash);
  Store<uint32_t>(p + 40, f.complete_count);
  Store<uint32_t>(p + 44, f.first_complete);
  Store<uint64_t>(p + 48, content_fingerprint);
  p += kHeaderBytes;
  std::memcpy(p, key.data(), key.size());
  p += Pad8(key.size());
  std::memcpy(p, f.stats.data(), 16 * size_t{f.dimensions});
  p += 16 * size_t{f.dimensions};
  std::memcpy(p, f.values.data(), f.values.size() * sizeof(float));
  p += f.values.size() * sizeof(float);
  std::memcpy(p, f.flags.data(), f.flags.size());
  return out;
}

Result<FeatureSectionView> DecodeFeatureSection(std::span<const std::byte> bytes,
                                                std::string_view key, std::string_view where) {
  auto bad = [&](size_t offset, const std::string& what) {
    return Status::Corruption(std::string(where) + ": offset " + std::to_string(offset) +
                              " (feature section of '" + std::string(key) + "'): " + what);
  };
  if (bytes.size() < kHeaderBytes) return bad(0, "shorter than its 64-byte header");
  const std::byte* p = bytes.data();
  if (std::memcmp(p, kMagic, 8) != 0) return bad(0, "bad magic (not a feature section)");
  FeatureSectionView view;
  view.version = Load<uint32_t>(p + 8);
  if (view.version != 1 && view.version != kVersion) {
    return bad(8, "version " + std::to_string(view.version) + ", expected 1 or 2");
  }
  view.dimensions = Load<uint32_t>(p + 12);
  view.frame_count = Load<uint32_t>(p + 16);
  uint32_t key_length = Load<uint32_t>(p + 20);
  view.frame_time = Load<double>(p + 24);
  view.schema_hash = Load<uint64_t>(p + 32);
  view.complete_count = Load<uint32_t>(p + 40);
  view.first_complete = Load<uint32_t>(p + 44);
  view.content_fingerprint = Load<uint64_t>(p + 48);
  if (view.dimensions < 1 || view.dimensions > 256) {
    return bad(12, std::to_string(view.dimensions) + " dimensions (1 to 256)");
  }
  if (key_length != key.size()) return bad(20, "key length differs from the motion's key");
  if (view.version == 1 && view.content_fingerprint != 0) {
    return bad(48, "reserved field of a version 1 section is not 0");
  }
  if (bytes.size() != SectionLength(key_length, view.frame_count, view.dimensions)) {
    return bad(0, "length " + std::to_string(bytes.size()) + ", expected " +
                      std::to_string(SectionLength(key_length, view.frame_count, view.dimensions)));
  }
  size_t at = kHeaderBytes;
  if (std::memcmp(p + at, key.data(), key_length) != 0) {
    return bad(at, "holds another key (two keys with one section name)");
  }
  at += Pad8(key_length);
  view.stats = {reinterpret_cast<const DimensionStats*>(p + at), view.dimensions};
  at += 16 * size_t{view.dimensions};
  view.values = {reinterpret_cast<const float*>(p + at),
                 size_t{view.frame_count} * view.dimensions};
  const size_t values_at = at;
  at += view.values.size() * sizeof(float);
  view.flags = {reinterpret_cast<const uint8_t*>(p + at), view.frame_count};
  uint32_t complete = 0;
  uint32_t first = view.frame_count;
  uint32_t last = 0;
  for (uint32_t f = 0; f < view.frame_count; ++f) {
    uint8_t flag = view.flags[f];
    if (flag > 1)
      return bad(at + f, "frame " + std::to_string(f) + " has flag " + std::to_string(flag));
    const float* row = view.values.data() + size_t{f} * view.dimensions;
    for (uint32_t d = 0; d < view.dimensions; ++d) {
      if (flag == 1 ? !std::isfinite(row[d]) : !std::isnan(row[d])) {
        return bad(values_at + (size_t{f} * view.dimensions + d) * 4,
                   "frame " + std::to_string(f) + " dimension " + std::to_string(d) +
                       (flag == 1 ? " is not finite in a complete frame"
                                  : " is not NaN in an incomplete frame"));
      }
    }
    if (flag == 1) {
      if (complete == 0) first = f;
      last = f;
      ++complete;
    }
  }
  if (complete != view.complete_count || first != view.first_complete) {
    return bad(40, "the complete count or first complete frame disagrees with the flags");
  }
  if (complete > 0 && last - first + 1 != complete) {
    return bad(at + first, "the complete frames are not one run");
  }
  for (uint32_t d = 0; d < view.dimensions; ++d) {
    if (!std::isfinite(view.stats[d].mean) || !(view.stats[d].m2 >= 0.0)) {
      return bad(kHeaderBytes + Pad8(key_length) + 16 * size_t{d},
                 "statistics of dimension " + std::to_string(d) + " are not finite");
    }
  }
  return view;
}

std::string StaleHeaderReason(const FeatureSectionView& view,
                              const FeatureSectionExpectation& expect) {
  if (view.dimensions != expect.dimensions) {
    return "offset 12: " + std::to_string(view.dimensions) + " dimensions, the schema has " +
           std::to_string(expect.dimensions);
  }
  if (view.schema_hash != expect.schema_hash) return "offset 32: computed with another schema";
  if (view.frame_count != expect.frame_count) {
    return "offset 16: " + std::to_string(view.frame_count) + " frames, the motion has " +
           std::to_string(expect.frame_count);
  }
  if (std::memcmp(&view.frame_time, &expect.frame_time, sizeof view.frame_time) != 0) {
    return "offset 24: frame time differs from the motion's";
  }
  if (view.version == 1) {
    return "offset 8: version 1 has no content fingerprint (whether it is current is unknown)";
  }
  return "";
}

}  // namespace mocapdb
