#include <cmath>
#include <cstring>

#include "format/checksum.h"
#include "search/pose_index_impl_internal.h"
#include "search/pose_index_section_internal.h"

namespace mocapdb::internal {
namespace {

constexpr char kMagic[8] = {'M', 'C', 'D', 'B', 'P', 'I', 'D', 'X'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 128;
constexpr size_t kMotionBytes = 56;
constexpr size_t kChecksumAt = 64;
constexpr uint64_t kMaxLevels = 16;  // 16^16 leaves is past any u64 row count

uint64_t Pad(uint64_t n, uint64_t to) { return (n + to - 1) / to * to; }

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

// Where each part lies (spec/features.md 7.1), from the header's counts alone.
struct Geometry {
  uint64_t motions_at = 0, mean_at = 0, scale_at = 0, weight_at = 0, levels_at = 0;
  uint64_t order_at = 0, slot_at = 0, strings_at = 0, metadata_end = 0;
  uint64_t rows_at = 0, lo64_at = 0, hi64_at = 0, leaf_lo_at = 0, leaf_hi_at = 0;
  std::vector<uint64_t> level_lo_at, level_hi_at;
  uint64_t end = 0;
};

// REQUIRES: counts bounded so that no product overflows (Decode checks them
// against the section's length first).
Geometry Lay(uint32_t dims, uint32_t stride, uint64_t motions, uint64_t rows, uint64_t strings,
             std::span<const uint64_t> level_counts) {
  const uint64_t row_bytes = uint64_t{stride} * 4;
  const uint64_t blocks16 = (rows + 15) / 16;
  const uint64_t blocks64 = (rows + 63) / 64;
  Geometry g;
  g.motions_at = kHeaderBytes;
  g.mean_at = g.motions_at + motions * kMotionBytes;
  g.scale_at = g.mean_at + 8 * uint64_t{dims};
  g.weight_at = g.scale_at + 8 * uint64_t{dims};
  g.levels_at = g.weight_at + row_bytes;
  g.order_at = g.levels_at + 8 * level_counts.size();
  g.slot_at = g.order_at + 4 * blocks16;
  g.strings_at = g.slot_at + 4 * blocks16;
  g.metadata_end = Pad(g.strings_at + strings, 64);
  // 64-aligned like the section itself, so rows never straddle a line needlessly.
  g.rows_at = g.metadata_end;
  g.lo64_at = g.rows_at + rows * row_bytes;
  g.hi64_at = g.lo64_at + blocks64 * row_bytes;
  g.leaf_lo_at = g.hi64_at + blocks64 * row_bytes;
  g.leaf_hi_at = g.leaf_lo_at + blocks16 * row_bytes;
  uint64_t at = g.leaf_hi_at + blocks16 * row_bytes;
  for (uint64_t count : level_counts) {
    g.level_lo_at.push_back(at);
    g.level_hi_at.push_back(at + count * row_bytes);
    at += 2 * count * row_bytes;
  }
  g.end = at;
  return g;
}

template <class T>
void Put(std::vector<std::byte>* out, uint64_t at, std::span<const T> values) {
  if (!values.empty()) std::memcpy(out->data() + at, values.data(), values.size_bytes());
}

template <class T>
IndexArray<T> Borrow(std::span<const std::byte> bytes, uint64_t at, uint64_t count) {
  return IndexArray<T>::Borrow({reinterpret_cast<const T*>(bytes.data() + at), count});
}

}  // namespace

std::vector<std::byte> PoseIndexStore::Encode(const PoseIndex& index, uint64_t schema_hash,
                                              uint64_t built_generation,
                                              std::span<const StoredMotionStamp> stamps) {
  const PoseIndex::Impl& impl = *index.impl_;
  std::string strings;
  std::vector<std::byte> table(stamps.size() * kMotionBytes);
  size_t indexed = 0, left = 0;
  for (size_t i = 0; i < stamps.size(); ++i) {
    std::byte* m = table.data() + i * kMotionBytes;
    Store<uint64_t>(m, strings.size());
    Store<uint32_t>(m + 8, static_cast<uint32_t>(stamps[i].key.size()));
    strings += stamps[i].key;
    Store<uint64_t>(m + 48, stamps[i].stamp);
    if (indexed < impl.motions.size() && impl.motions[indexed].key == stamps[i].key) {
      const IndexedMotion& im = impl.motions[indexed++];
      Store<uint32_t>(m + 12, im.rows);
      Store<uint64_t>(m + 16, im.first_row);
      Store<uint32_t>(m + 24, im.first_frame);
      Store<uint64_t>(m + 40, stamps[i].fingerprint);
    } else {
      const std::string& reason = impl.left_out[left++].reason;
      Store<uint64_t>(m + 32, strings.size());
      Store<uint32_t>(m + 28, static_cast<uint32_t>(reason.size()));
      strings += reason;
    }
  }
  std::vector<uint64_t> level_counts;
  for (const BlockTree::Level& level : impl.tree.levels) level_counts.push_back(level.count);
  const Geometry g =
      Lay(impl.dims, impl.stride, stamps.size(), impl.rows, strings.size(), level_counts);
  std::vector<std::byte> out(g.end, std::byte{0});
  std::byte* h = out.data();
  std::memcpy(h, kMagic, 8);
  Store<uint32_t>(h + 8, kVersion);
  Store<uint32_t>(h + 12, impl.dims);
  Store<uint32_t>(h + 16, impl.stride);
  Store<uint32_t>(h + 20, static_cast<uint32_t>(level_counts.size()));
  Store<uint64_t>(h + 24, schema_hash);
  Store<uint64_t>(h + 32, stamps.size());
  Store<uint64_t>(h + 40, impl.motions.size());
  Store<uint64_t>(h + 48, impl.rows);
  Store<uint64_t>(h + 56, strings.size());
  Store<uint64_t>(h + 72, built_generation);
  Put<std::byte>(&out, g.motions_at, table);
  Put<double>(&out, g.mean_at, impl.mean);
  Put<double>(&out, g.scale_at, impl.scale);
  Put<float>(&out, g.weight_at, impl.root_weight);
  Put<uint64_t>(&out, g.levels_at, level_counts);
  Put<uint32_t>(&out, g.order_at, impl.tree.leaf_order.span());
  Put<uint32_t>(&out, g.slot_at, impl.tree.leaf_slot.span());
  if (!strings.empty()) std::memcpy(out.data() + g.strings_at, strings.data(), strings.size());
  Put<float>(&out, g.rows_at, impl.values.span());
  Put<float>(&out, g.lo64_at, impl.lo64.span());
  Put<float>(&out, g.hi64_at, impl.hi64.span());
  Put<float>(&out, g.leaf_lo_at, impl.tree.leaf_lo.span());
  Put<float>(&out, g.leaf_hi_at, impl.tree.leaf_hi.span());
  for (size_t l = 0; l < impl.tree.levels.size(); ++l) {
    Put<float>(&out, g.level_lo_at[l], impl.tree.levels[l].lo.span());
    Put<float>(&out, g.level_hi_at[l], impl.tree.levels[l].hi.span());
  }
  Store<uint64_t>(h + kChecksumAt, Checksum64(out.data(), g.metadata_end, ChecksumSeed::kSection));
  return out;
}

Result<std::unique_ptr<PoseIndex>> PoseIndexStore::Decode(std::span<const std::byte> bytes,
                                                          const FeatureSchema& schema,
                                                          std::string_view where,
                                                          DecodedPoseIndex* decoded) {
  auto bad = [&](uint64_t offset, const std::string& what) {
    return Status::Corruption(std::string(where) + ": offset " + std::to_string(offset) +
                              " (pose index): " + what +
                              " (mocapdb features or check --repair rebuilds it)");
  };
  const std::byte* p = bytes.data();
  if (bytes.size() < kHeaderBytes) return bad(0, "shorter than its 128-byte header");
  if (std::memcmp(p, kMagic, 8) != 0) return bad(0, "bad magic (not a pose index)");
  if (Load<uint32_t>(p + 8) != kVersion) {
    return bad(8, "version " + std::to_string(Load<uint32_t>(p + 8)) + ", expected 1");
  }
  auto impl = std::make_unique<PoseIndex::Impl>();
  impl->dims = Load<uint32_t>(p + 12);
  impl->stride = Load<uint32_t>(p + 16);
  const uint64_t level_count = Load<uint32_t>(p + 20);
  decoded->schema_hash = Load<uint64_t>(p + 24);
  const uint64_t motion_count = Load<uint64_t>(p + 32);
  const uint64_t indexed_count = Load<uint64_t>(p + 40);
  impl->rows = Load<uint64_t>(p + 48);
  const uint64_t strings = Load<uint64_t>(p + 56);
  decoded->built_generation = Load<uint64_t>(p + 72);
  if (impl->dims != schema.dimensions()) {
    return bad(12, std::to_string(impl->dims) + " dimensions, the schema has " +
                       std::to_string(schema.dimensions()));
  }
  if (impl->stride != (impl->dims + 7) / 8 * 8) return bad(16, "stride is not D rounded to 8");
  // Every count is bounded by the bytes it needs before any product is formed.
  const uint64_t size = bytes.size();
  if (level_count > kMaxLevels) return bad(20, std::to_string(level_count) + " tree levels");
  if (motion_count > size / kMotionBytes || indexed_count > motion_count) {
    return bad(32, "more motions than the section holds");
  }
  if (impl->rows > size / (4 * uint64_t{impl->stride}) || strings > size) {
    return bad(48, "more rows or text than the section holds");
  }
  const Geometry head = Lay(impl->dims, impl->stride, motion_count, impl->rows, strings, {});
  if (head.strings_at + strings > size) return bad(0, "metadata longer than the section");
  std::vector<uint64_t> level_counts(level_count);
  // An index of no rows has no tree levels (and memcpy takes no null pointer).
  if (level_count > 0) std::memcpy(level_counts.data(), p + head.levels_at, 8 * level_count);
  uint64_t expected_nodes = (impl->rows + 15) / 16;
  for (uint64_t l = 0; l < level_count; ++l) {
    expected_nodes = (expected_nodes + 15) / 16;
    if (level_counts[l] != expected_nodes || (l + 1 == level_count) != (expected_nodes == 1)) {
      return bad(head.levels_at + 8 * l, "tree level " + std::to_string(l) + " has " +
                                             std::to_string(level_counts[l]) + " nodes");
    }
  }
  if ((impl->rows > 0) != (level_count > 0)) return bad(20, "tree levels disagree with the rows");
  const Geometry g = Lay(impl->dims, impl->stride, motion_count, impl->rows, strings, level_counts);
  if (g.end != size) {
    return bad(0, "length " + std::to_string(size) + ", expected " + std::to_string(g.end));
  }
  std::vector<std::byte> header(p, p + kHeaderBytes);
  Store<uint64_t>(header.data() + kChecksumAt, 0);
  ChecksumStream metadata(static_cast<uint64_t>(ChecksumSeed::kSection));
  metadata.Update(header.data(), kHeaderBytes);
  metadata.Update(p + kHeaderBytes, g.metadata_end - kHeaderBytes);
  if (metadata.Finish() != Load<uint64_t>(p + kChecksumAt)) {
    return bad(kChecksumAt, "metadata checksum mismatch");
  }
  const char* text = reinterpret_cast<const char*>(p + g.strings_at);
  auto string_at = [&](uint64_t offset, uint64_t length, std::string* out) {
    if (offset > strings || length > strings - offset) return false;
    out->assign(text + offset, length);
    return true;
  };
  uint64_t next_row = 0;
  for (uint64_t i = 0; i < motion_count; ++i) {
    const std::byte* m = p + g.motions_at + i * kMotionBytes;
    const uint64_t at = g.motions_at + i * kMotionBytes;
    StoredMotionStamp stamp;
    if (!string_at(Load<uint64_t>(m), Load<uint32_t>(m + 8), &stamp.key) || stamp.key.empty()) {
      return bad(at, "motion " + std::to_string(i) + "'s key lies outside the text");
    }
    if (i > 0 && !(decoded->stamps.back().key < stamp.key)) {
      return bad(at, "motion keys are not in ascending order");
    }
    stamp.stamp = Load<uint64_t>(m + 48);
    const uint32_t reason_length = Load<uint32_t>(m + 28);
    if (reason_length == 0) {
      IndexedMotion im{stamp.key, Load<uint64_t>(m + 16), Load<uint32_t>(m + 24),
                       Load<uint32_t>(m + 12)};
      if (im.first_row != next_row || im.rows > impl->rows - next_row) {
        return bad(at + 12, "rows of '" + stamp.key + "' are not the next ones");
      }
      next_row += im.rows;
      stamp.fingerprint = Load<uint64_t>(m + 40);
      impl->motions.push_back(std::move(im));
    } else {
      LeftOutMotion left{stamp.key, ""};
      if (!string_at(Load<uint64_t>(m + 32), reason_length, &left.reason)) {
        return bad(at + 28, "the reason '" + stamp.key + "' is left out lies outside the text");
      }
      impl->left_out.push_back(std::move(left));
    }
    decoded->stamps.push_back(std::move(stamp));
  }
  if (impl->motions.size() != indexed_count || next_row != impl->rows) {
    return bad(40, "the indexed motions' rows disagree with the header");
  }
  impl->schema = schema;
  impl->mean.resize(impl->dims);
  impl->scale.resize(impl->dims);
  impl->root_weight.resize(impl->stride);
  std::memcpy(impl->mean.data(), p + g.mean_at, 8 * size_t{impl->dims});
  std::memcpy(impl->scale.data(), p + g.scale_at, 8 * size_t{impl->dims});
  std::memcpy(impl->root_weight.data(), p + g.weight_at, 4 * size_t{impl->stride});
  for (uint32_t d = 0; d < impl->dims; ++d) {
    if (!std::isfinite(impl->mean[d]) || !(impl->scale[d] > 0.0) ||
        !std::isfinite(impl->scale[d])) {
      return bad(g.mean_at + 8 * d, "statistics of dimension " + std::to_string(d) +
                                        " are not finite or not positive");
    }
  }
  // The leaf order addresses rows: it must be a permutation, its inverse exact.
  const uint64_t blocks16 = (impl->rows + 15) / 16;
  impl->tree.stride = impl->stride;
  impl->tree.leaf_order = Borrow<uint32_t>(bytes, g.order_at, blocks16);
  impl->tree.leaf_slot = Borrow<uint32_t>(bytes, g.slot_at, blocks16);
  for (uint64_t slot = 0; slot < blocks16; ++slot) {
    const uint32_t block = impl->tree.leaf_order[slot];
    if (block >= blocks16 || impl->tree.leaf_slot[block] != slot) {
      return bad(g.order_at + 4 * slot, "the leaf order is not a permutation with its inverse");
    }
  }
  const uint64_t blocks64 = (impl->rows + 63) / 64;
  const uint64_t stride = impl->stride;
  impl->values = Borrow<float>(bytes, g.rows_at, impl->rows * stride);
  impl->lo64 = Borrow<float>(bytes, g.lo64_at, blocks64 * stride);
  impl->hi64 = Borrow<float>(bytes, g.hi64_at, blocks64 * stride);
  impl->tree.leaf_lo = Borrow<float>(bytes, g.leaf_lo_at, blocks16 * stride);
  impl->tree.leaf_hi = Borrow<float>(bytes, g.leaf_hi_at, blocks16 * stride);
  for (uint64_t l = 0; l < level_count; ++l) {
    BlockTree::Level level;
    level.count = level_counts[l];
    level.lo = Borrow<float>(bytes, g.level_lo_at[l], level.count * stride);
    level.hi = Borrow<float>(bytes, g.level_hi_at[l], level.count * stride);
    impl->tree.levels.push_back(std::move(level));
  }
  impl->motion_by_key.Build(impl->motions.size(),
                            [&](size_t i) { return std::string_view(impl->motions[i].key); });
  return std::unique_ptr<PoseIndex>(new PoseIndex(std::move(impl)));
}

}  // namespace mocapdb::internal
