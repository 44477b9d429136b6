#include "engine/compressed_write.h"

#include <string>

#include "engine/chunk_fill.h"
#include "engine/compression.h"
#include "format/checksum.h"

namespace mocapdb::internal {
namespace ff = file_format;

Status WriteCompressedFragments(std::string_view key, const Motion& motion, const Layout& layout,
                                const MotionPlan& plan, const std::vector<bool>& constant,
                                std::vector<ff::FragmentDesc>* fragments,
                                std::vector<std::byte>* stored) {
  const uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  const uint32_t columns = static_cast<uint32_t>(plan.columns.size());
  const bool joint_fragments = JointFragments(layout.mode);
  std::vector<std::byte> raw;
  fragments->assign(plan.fragment_count, ff::FragmentDesc{});
  for (uint64_t f = 0; f < plan.fragment_count; ++f) {
    const auto [joint, block] = PlaceOfFragment(layout.mode, f, plan.block_count);
    FragmentShape shape = ShapeOfFragment(layout.mode, plan.block_frames, joint, !constant[joint],
                                          plan.varying_quats, plan.varying_vecs);
    if (plan.block_count == 0) shape = FragmentShape{plan.block_frames, 0, 0};
    if (shape.raw_size() > ff::kMaxRawFragmentBytes) {
      return Status::InvalidArgument("motion '" + std::string(key) +
                                     "': a compressed fragment of " +
                                     std::to_string(shape.raw_size()) +
                                     " bytes exceeds the 1 GiB limit; store it with "
                                     "frame:P or joint-frame:P");
    }
    ff::FragmentDesc& desc = (*fragments)[f];
    desc.offset = stored->size();
    if (shape.raw_size() > 0) {
      raw.assign(shape.raw_size(), std::byte{0});
      for (uint32_t c = 0; c < columns; ++c) {
        if (constant[c]) continue;
        const bool in_fragment = !joint_fragments || c == joint || (joint == 0 && c >= joints);
        if (!in_fragment) continue;
        FillChunk(motion, c, c < joints ? 16 : 12, block, plan.block_frames, true,
                  raw.data() + plan.columns[c].offset_in_fragment);
      }
      MOCAPDB_RETURN_IF_ERROR(CompressFragment(raw, shape, layout.zstd_level, stored));
    }
    desc.stored_length = static_cast<uint32_t>(stored->size() - desc.offset);
    desc.raw_length = static_cast<uint32_t>(shape.raw_size());
    desc.checksum = Checksum64(stored->data() + desc.offset, desc.stored_length,
                               ff::FragmentSeed(static_cast<uint32_t>(f), desc.raw_length));
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
