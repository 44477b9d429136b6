#include "bench/baselines/memcpy_store.h"

#include <cstring>

namespace mocapdb::bench {

Status MemcpyStore::Put(std::string_view key, const Motion& motion, const Layout&) {
  Image image;
  image.frame_count = motion.frame_count;
  image.joint_count = uint32_t(motion.joint_count());
  image.rotations = motion.rotations;
  image.joint_major_rotations.resize(motion.rotations.size());
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    for (uint32_t j = 0; j < image.joint_count; ++j) {
      image.joint_major_rotations[size_t{j} * motion.frame_count + f] = motion.rotation(f, j);
    }
  }
  image.root_positions.resize(motion.frame_count);
  for (uint32_t f = 0; f < motion.frame_count; ++f)
    image.root_positions[f] = motion.RootPosition(f);
  images_.insert_or_assign(std::string(key), std::move(image));
  return Status::Ok();
}

Status MemcpyStore::Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) {
  auto found = images_.find(key);
  if (found == images_.end()) return Status::NotFound("no key '" + std::string(key) + "'");
  const Image& image = found->second;
  MOCAPDB_ASSIGN_OR_RETURN(uint32_t joints,
                           CheckRequest(request, out, image.frame_count, image.joint_count));
  size_t frames = request.frames.size();
  if (!out.rotations.empty() && !request.joints.empty()) {
    for (size_t k = 0; k < joints; ++k) {
      std::memcpy(out.rotations.data() + k * frames,
                  image.joint_major_rotations.data() +
                      size_t{request.joints[k]} * image.frame_count + request.frames.begin,
                  frames * sizeof(Quat));
    }
  } else if (!out.rotations.empty()) {
    std::memcpy(out.rotations.data(),
                image.rotations.data() + size_t{request.frames.begin} * image.joint_count,
                frames * joints * sizeof(Quat));
  }
  if (!out.root_positions.empty()) {
    std::memcpy(out.root_positions.data(), image.root_positions.data() + request.frames.begin,
                frames * sizeof(Vec3));
  }
  return Status::Ok();
}

StoreSettings MemcpyStore::Settings() const {
  StoreSettings settings;
  settings.engine = "memcpy of the returned bytes (floor)";
  settings.notes = "source already in memory in the PoseBuffer layout";
  return settings;
}

}  // namespace mocapdb::bench
