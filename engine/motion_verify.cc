#include "engine/motion_verify.h"

#include "engine/compressed_read.h"
#include "engine/motion_geometry.h"
#include "engine/read_plan.h"
#include "engine/uncompressed_read.h"
#include "format/checksum.h"

namespace mocapdb::internal {
namespace ff = file_format;

Status VerifyMotionData(const MotionAccess& motion, std::vector<std::string>* problems) {
  Status first;
  auto note = [&](const Status& status) {
    if (status.ok()) return;
    if (first.ok()) first = status;
    if (problems != nullptr) problems->push_back(std::string(status.message()));
  };
  note(VerifyHeaderRegion(motion));
  if (!first.ok()) return first;
  const ff::MotionEntry& e = motion.entry;
  if (motion.compressed()) {
    VaryingCounts counts = CountVarying(motion);
    std::vector<std::byte> raw;
    for (uint32_t f = 0; f < e.fragment_count; ++f) {
      const uint32_t joint = PlaceOfFragment(motion.mode(), f, e.block_count).joint;
      note(LoadFragment(motion, f, joint, counts, true, &raw));
    }
  }
  for (uint32_t c = 0; c < motion.columns(); ++c) {
    auto ref = ResolveColumn(motion, c);
    if (!ref.ok()) {
      note(ref.status());
      continue;
    }
    if (ref->constant || motion.compressed()) continue;
    const ChecksumUnits units = ChecksumUnitsOf(e.flags, e.block_frames);
    for (uint32_t b = 0; b < e.block_count; ++b) {
      const std::byte* chunk = ref->base + uint64_t{b} * ref->block_stride;
      for (uint32_t unit = 0; unit < units.per_block; ++unit) {
        const FrameSpan frames =
            ChecksumUnitFrames(units, unit, BlockValidFrames(e.frame_count, e.block_frames, b));
        uint64_t got = Checksum64(chunk + uint64_t{frames.lo} * ref->element_bytes,
                                  uint64_t{frames.hi - frames.lo} * ref->element_bytes,
                                  ChecksumUnitSeed(units, c, b, unit));
        if (got != StoredUnitChecksum(motion, units, ref->ordinal, b, unit)) {
          note(UnitMismatch(motion, *ref, units, {c, b, unit}));
        }
      }
    }
  }
  return first;
}

}  // namespace mocapdb::internal
