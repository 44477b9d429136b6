// The bytes of one lossy fragment (spec/format.md 5.3.4): the writer, from the
// encoder's QuantizedMotion, and the reader, which checks the fragment's
// header once and then decodes only the segments, frames and columns asked.
// The stored bytes are untrusted: every code, range, length and offset is
// checked before a value is written. Internal to lossy/ and engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "lossy/motion_quantizer.h"
#include "mocapdb/status.h"

namespace mocapdb::lossy {

// What a fragment holds: `columns` columns (chunks in fragment order), the
// first `rotations` of them rotations, over a block of `valid_frames` frames.
struct LossyFragmentShape {
  uint32_t columns = 0;
  uint32_t rotations = 0;
  uint32_t valid_frames = 0;
  uint32_t segment_count() const {
    return (valid_frames + file_format::kLossySegmentFrames - 1) / file_format::kLossySegmentFrames;
  }
  uint64_t header_bytes() const {
    return uint64_t{columns} * sizeof(file_format::LossyClipRange) +
           uint64_t{segment_count()} * sizeof(file_format::LossySegmentDesc);
  }
};

// Appends the fragment of block `block` holding the varying ordinals
// `ordinals` (fragment order; rotations first, as shape.rotations says) to
// *out. `seed` is the fragment's SeedFragment (spec 3.7); returns the
// checksum of its header, for FragmentDesc.checksum.
uint64_t WriteLossyFragment(const QuantizedMotion& motion, uint32_t block,
                            std::span<const uint32_t> ordinals, const LossyFragmentShape& shape,
                            uint64_t seed, std::vector<std::byte>* out);

// Names the fragment in a message ("path: offset N (motion 'K', fragment F): "),
// called only when there is something to report.
using FragmentName = std::function<std::string()>;

// Reads one stored fragment. Borrows `stored`.
class LossyFragmentReader {
 public:
  // Checks that the header fits and, when `verify`, that it hashes to
  // `header_checksum`. `where` names the fragment in messages.
  static Result<LossyFragmentReader> Open(std::span<const std::byte> stored,
                                          const LossyFragmentShape& shape, uint64_t seed,
                                          uint64_t header_checksum, bool verify,
                                          const FragmentName& where);

  // Decodes frames [begin, end) of the block (REQUIRES: end <= valid_frames)
  // of every column whose destination is not null: frame f of column c goes
  // to destinations[c] + f * (16 or 12) bytes (Quat w, x, y, z or Vec3).
  // Each segment decoded is checked (its checksum when `verify`) first.
  Status Decode(uint32_t begin, uint32_t end, std::span<std::byte* const> destinations, bool verify,
                const FragmentName& where) const;

 private:
  LossyFragmentReader() = default;
  std::span<const std::byte> stored_;
  LossyFragmentShape shape_;
  uint64_t seed_ = 0;
};

}  // namespace mocapdb::lossy
