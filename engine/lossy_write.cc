#include "engine/lossy_write.h"

#include <string>

#include "lossy/fragment_codec.h"
#include "lossy/lossy_units.h"
#include "lossy/motion_quantizer.h"

namespace mocapdb::internal {
namespace ff = file_format;

Status WriteLossyFragments(std::string_view key, const Motion& motion, const Layout& layout,
                           const MotionPlan& plan, const std::vector<bool>& constant,
                           const ff::LossyRecord* inherited,
                           std::vector<ff::FragmentDesc>* fragments, std::vector<std::byte>* stored,
                           ff::LossyRecord* record) {
  MOCAPDB_ASSIGN_OR_RETURN(lossy::ResolvedBound bound,
                           lossy::ResolveLossyBound(motion, layout.lossy, key));
  MOCAPDB_ASSIGN_OR_RETURN(
      lossy::QuantizedMotion quantized,
      lossy::QuantizeMotion(motion, constant, plan.block_frames, bound.parameters, key));
  const uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  const bool joint_fragments = JointFragments(layout.mode);
  std::vector<uint32_t> ordinals;
  fragments->assign(plan.fragment_count, ff::FragmentDesc{});
  for (uint64_t f = 0; f < plan.fragment_count; ++f) {
    const auto [joint, block] = PlaceOfFragment(layout.mode, f, plan.block_count);
    FragmentShape shape = ShapeOfFragment(layout.mode, plan.block_frames, joint, !constant[joint],
                                          plan.varying_quats, plan.varying_vecs);
    if (plan.block_count == 0) shape = FragmentShape{plan.block_frames, 0, 0};
    if (shape.raw_size() > ff::kMaxRawFragmentBytes) {
      return Status::InvalidArgument("motion '" + std::string(key) + "': a lossy fragment of " +
                                     std::to_string(shape.raw_size()) +
                                     " decoded bytes exceeds the 1 GiB limit; store it with "
                                     "frame:P or joint-frame:P");
    }
    ff::FragmentDesc& desc = (*fragments)[f];
    desc.offset = stored->size();
    desc.raw_length = static_cast<uint32_t>(shape.raw_size());
    const uint64_t seed = ff::FragmentSeed(static_cast<uint32_t>(f), desc.raw_length);
    if (shape.raw_size() > 0) {
      // The fragment's columns in fragment order (spec 3.7): rotations, then translations.
      ordinals.clear();
      for (uint32_t o = 0; o < quantized.varying.size(); ++o) {
        const uint32_t c = quantized.varying[o];
        if (!joint_fragments || c == joint || (joint == 0 && c >= joints)) ordinals.push_back(o);
      }
      const lossy::LossyFragmentShape lossy_shape{
          static_cast<uint32_t>(ordinals.size()), shape.quat_chunks,
          BlockValidFrames(motion.frame_count, plan.block_frames, block)};
      desc.checksum =
          lossy::WriteLossyFragment(quantized, block, ordinals, lossy_shape, seed, stored);
    } else {
      desc.checksum = Checksum64(stored->data() + desc.offset, 0, seed);
    }
    desc.stored_length = static_cast<uint32_t>(stored->size() - desc.offset);
  }
  record->bound = static_cast<float>(bound.parameters.bound);
  record->shell = static_cast<float>(bound.parameters.shell);
  record->max_error = static_cast<float>(quantized.max_error);
  record->p99_error = static_cast<float>(quantized.p99_error);
  record->metres_per_unit = bound.metres_per_unit;
  if (inherited != nullptr) {
    record->max_error += inherited->max_error;
    record->p99_error += inherited->p99_error;
    record->inherited = 1;
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
