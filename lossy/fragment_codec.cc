#include "lossy/fragment_codec.h"

#include <algorithm>
#include <cstring>

#include "format/checksum.h"

namespace mocapdb::lossy {
namespace ff = file_format;
namespace {

uint32_t SegmentFrames(const LossyFragmentShape& shape, uint32_t segment) {
  const uint32_t first = segment * ff::kLossySegmentFrames;
  return std::min(ff::kLossySegmentFrames, shape.valid_frames - first);
}

uint32_t ElementBytes(const LossyFragmentShape& shape, uint32_t column) {
  return column < shape.rotations ? 16 : 12;
}

// Bits are taken from each byte's least significant bit first (spec 5.3.4).
class BitWriter {
 public:
  explicit BitWriter(std::vector<std::byte>* out) : out_(out) {}
  void Put(uint32_t value, uint32_t bits) {
    for (uint32_t i = 0; i < bits; ++i) {
      if (used_ == 0) out_->push_back(std::byte{0});
      if ((value >> i) & 1u) out_->back() |= std::byte{static_cast<uint8_t>(1u << used_)};
      used_ = (used_ + 1) % 8;
    }
  }

 private:
  std::vector<std::byte>* out_;
  uint32_t used_ = 0;
};

// REQUIRES: the bits [at, at + bits) lie inside the `size` bytes at `bytes`.
inline uint32_t ReadBits(const std::byte* bytes, uint64_t size, uint64_t at, uint32_t bits) {
  uint64_t window = 0;
  const uint64_t first = at / 8;
  if (first + sizeof(window) <= size) {
    std::memcpy(&window, bytes + first, sizeof(window));  // one load, no call
  } else {
    std::memcpy(&window, bytes + first, (at + bits + 7) / 8 - first);
  }
  return static_cast<uint32_t>((window >> (at % 8)) & ((uint64_t{1} << bits) - 1));
}

}  // namespace

uint64_t WriteLossyFragment(const QuantizedMotion& motion, uint32_t block,
                            std::span<const uint32_t> ordinals, const LossyFragmentShape& shape,
                            uint64_t seed, std::vector<std::byte>* out) {
  const size_t start = out->size();
  const uint32_t segments = shape.segment_count();
  out->resize(start + shape.header_bytes(), std::byte{0});
  for (uint32_t c = 0; c < shape.columns; ++c) {
    std::memcpy(out->data() + start + c * sizeof(ff::LossyClipRange),
                &motion.cell(block, ordinals[c]).clip, sizeof(ff::LossyClipRange));
  }
  std::vector<ff::LossySegmentDesc> table(segments);
  for (uint32_t s = 0; s < segments; ++s) {
    const size_t at = out->size();
    const uint32_t frames = SegmentFrames(shape, s);
    for (uint32_t c = 0; c < shape.columns; ++c) {
      out->push_back(std::byte{motion.cell(block, ordinals[c]).segments[s].code});
    }
    for (uint32_t c = 0; c < shape.columns; ++c) {
      const ColumnSegmentCode& code = motion.cell(block, ordinals[c]).segments[s];
      if (code.code == ff::kLossyRawCode) continue;
      for (int k = 0; k < 3; ++k) {
        out->push_back(std::byte{code.range.qmin[k]});
        out->push_back(std::byte{code.range.qext[k]});
      }
    }
    BitWriter bits(out);
    for (uint32_t c = 0; c < shape.columns; ++c) {
      const ColumnSegmentCode& code = motion.cell(block, ordinals[c]).segments[s];
      if (code.code == 0 || code.code == ff::kLossyRawCode) continue;
      for (uint32_t sample : code.samples) bits.Put(sample, code.code);
    }
    for (uint32_t c = 0; c < shape.columns; ++c) {
      const ColumnSegmentCode& code = motion.cell(block, ordinals[c]).segments[s];
      if (code.code != ff::kLossyRawCode) continue;
      const size_t bytes = size_t{frames} * (ElementBytes(shape, c) / 4) * 4;
      const size_t end = out->size();
      out->resize(end + bytes);
      std::memcpy(out->data() + end, code.samples.data(), bytes);
    }
    table[s].offset = static_cast<uint32_t>(at - start);
    table[s].length = static_cast<uint32_t>(out->size() - at);
    table[s].checksum =
        Checksum64(out->data() + at, table[s].length, ff::LossySegmentSeed(seed, s));
  }
  if (segments > 0) {
    std::memcpy(out->data() + start + uint64_t{shape.columns} * sizeof(ff::LossyClipRange),
                table.data(), segments * sizeof(ff::LossySegmentDesc));
  }
  return Checksum64(out->data() + start, shape.header_bytes(), seed);
}

Result<LossyFragmentReader> LossyFragmentReader::Open(std::span<const std::byte> stored,
                                                      const LossyFragmentShape& shape,
                                                      uint64_t seed, uint64_t header_checksum,
                                                      bool verify, const FragmentName& where) {
  if (shape.header_bytes() > stored.size()) {
    return Status::Corruption(where() + "lossy header (" + std::to_string(shape.header_bytes()) +
                              " bytes) longer than the fragment's " +
                              std::to_string(stored.size()));
  }
  if (verify && Checksum64(stored.data(), shape.header_bytes(), seed) != header_checksum) {
    return Status::Corruption(where() + "checksum mismatch (lossy header)");
  }
  LossyFragmentReader reader;
  reader.stored_ = stored;
  reader.shape_ = shape;
  reader.seed_ = seed;
  return reader;
}

Status LossyFragmentReader::Decode(uint32_t begin, uint32_t end,
                                   std::span<std::byte* const> destinations, bool verify,
                                   const FragmentName& where) const {
  const uint32_t columns = shape_.columns;
  const std::byte* clips = stored_.data();
  const std::byte* table = clips + uint64_t{columns} * sizeof(ff::LossyClipRange);
  for (uint32_t s = begin / ff::kLossySegmentFrames;
       s < shape_.segment_count() && s * ff::kLossySegmentFrames < end; ++s) {
    auto fail = [&](const std::string& what) {
      return Status::Corruption(where() + "segment " + std::to_string(s) + ": " + what);
    };
    ff::LossySegmentDesc desc;
    std::memcpy(&desc, table + uint64_t{s} * sizeof(desc), sizeof(desc));
    if (desc.offset < shape_.header_bytes() || desc.offset > stored_.size() ||
        desc.length > stored_.size() - desc.offset || desc.length < columns) {
      return fail("outside the fragment");
    }
    const std::byte* bytes = stored_.data() + desc.offset;
    if (verify && Checksum64(bytes, desc.length, ff::LossySegmentSeed(seed_, s)) != desc.checksum) {
      return fail("checksum mismatch at fragment byte " + std::to_string(desc.offset));
    }
    const uint32_t frames = SegmentFrames(shape_, s);
    // The layout of the segment from its codes, checked against its length.
    uint64_t ranged = 0, bits = 0, raw = 0;
    for (uint32_t c = 0; c < columns; ++c) {
      const auto code = static_cast<uint8_t>(bytes[c]);
      if (!ff::ValidLossyCode(code)) {
        return fail("column " + std::to_string(c) + ": invalid bit rate code " +
                    std::to_string(code));
      }
      if (code == ff::kLossyRawCode) {
        raw += uint64_t{frames} * ElementBytes(shape_, c);
      } else {
        ++ranged;
        bits += uint64_t{frames} * 3 * code;
      }
    }
    const uint64_t ranges_at = columns;
    const uint64_t bits_at = ranges_at + 6 * ranged;
    const uint64_t raw_at = bits_at + (bits + 7) / 8;
    if (raw_at + raw != desc.length) {
      return fail("length " + std::to_string(desc.length) + " does not follow from its bit rates");
    }
    const uint32_t lo = std::max(begin, s * ff::kLossySegmentFrames) - s * ff::kLossySegmentFrames;
    const uint32_t hi =
        std::min(end, s * ff::kLossySegmentFrames + frames) - s * ff::kLossySegmentFrames;
    uint64_t bit = 0, raw_byte = raw_at, range_byte = ranges_at;
    for (uint32_t c = 0; c < columns; ++c) {
      const auto code = static_cast<uint8_t>(bytes[c]);
      const uint32_t element = ElementBytes(shape_, c);
      std::byte* destination = destinations[c];
      if (code == ff::kLossyRawCode) {
        if (destination != nullptr) {
          std::memcpy(destination + uint64_t{s * ff::kLossySegmentFrames + lo} * element,
                      bytes + raw_byte + uint64_t{lo} * element, uint64_t{hi - lo} * element);
        }
        raw_byte += uint64_t{frames} * element;
        continue;
      }
      SegmentRange range;
      for (int k = 0; k < 3; ++k) {
        range.qmin[k] = static_cast<uint8_t>(bytes[range_byte + 2 * k]);
        range.qext[k] = static_cast<uint8_t>(bytes[range_byte + 2 * k + 1]);
        if (range.qmin[k] + range.qext[k] > 255) {
          return fail("column " + std::to_string(c) + ": segment range past the clip range");
        }
      }
      range_byte += 6;
      if (destination != nullptr) {
        ff::LossyClipRange clip;
        std::memcpy(&clip, clips + uint64_t{c} * sizeof(clip), sizeof(clip));
        ComponentMap maps[3];
        MapsOf(clip, range, code, maps);
        std::byte* at = destination + uint64_t{s * ff::kLossySegmentFrames} * element;
        const std::byte* stream = bytes + bits_at;
        const uint64_t stream_bytes = desc.length - bits_at;
        for (uint32_t f = lo; f < hi; ++f) {
          uint32_t k[3] = {0, 0, 0};
          for (int i = 0; i < 3 && code > 0; ++i) {
            k[i] = ReadBits(stream, stream_bytes, bit + (uint64_t{f} * 3 + i) * code, code);
          }
          if (element == 16) {
            const Quat q = DecodeRotation(maps, k);
            std::memcpy(at + uint64_t{f} * 16, &q, 16);
          } else {
            const Vec3 v = DecodeTranslation(maps, k);
            std::memcpy(at + uint64_t{f} * 12, &v, 12);
          }
        }
      }
      bit += uint64_t{frames} * 3 * code;
    }
  }
  return Status::Ok();
}

}  // namespace mocapdb::lossy
