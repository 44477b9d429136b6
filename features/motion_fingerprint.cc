#include "features/motion_fingerprint.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "format/checksum.h"

namespace mocapdb {
namespace {

constexpr uint64_t kSeed = static_cast<uint64_t>(ChecksumSeed::kSection);

uint64_t SkeletonHash(const Skeleton& skeleton) {
  std::vector<std::byte> bytes(skeleton.joint_count() * 16);
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const float offset[3] = {joint.offset.x, joint.offset.y, joint.offset.z};
    std::memcpy(bytes.data() + 16 * j, &joint.parent, 4);
    std::memcpy(bytes.data() + 16 * j + 4, offset, 12);
  }
  return Checksum64(bytes.data(), bytes.size(), kSeed);
}

uint64_t Combine(uint64_t rotations, uint64_t translations, uint64_t skeleton) {
  const uint64_t parts[3] = {rotations, translations, skeleton};
  return Checksum64(parts, sizeof parts, kSeed);
}

}  // namespace

uint64_t MotionContentFingerprint(const Motion& motion) {
  static_assert(sizeof(Quat) == 16 && sizeof(Vec3) == 12, "the fingerprint hashes packed values");
  return Combine(
      Checksum64(motion.rotations.data(), motion.rotations.size() * sizeof(Quat), kSeed),
      Checksum64(motion.translations.data(), motion.translations.size() * sizeof(Vec3), kSeed),
      SkeletonHash(*motion.skeleton));
}

Result<uint64_t> StoredMotionFingerprint(const Database& db, const MotionRef& motion) {
  MOCAPDB_ASSIGN_OR_RETURN(std::shared_ptr<const Skeleton> skeleton, db.GetSkeleton(motion));
  // Pieces of frames, so that a long motion needs no whole copy; the streams
  // see the frame-major bytes in order, as if hashed at once.
  constexpr uint32_t kPieceFrames = 1024;
  const size_t joints = motion.joint_count();
  const size_t translated = motion.translated_count();
  std::vector<Quat> rotations(size_t{kPieceFrames} * joints);
  std::vector<Vec3> translations(size_t{kPieceFrames} * translated);
  ChecksumStream rotation_hash(kSeed);
  ChecksumStream translation_hash(kSeed);
  for (uint32_t begin = 0; begin < motion.frame_count(); begin += kPieceFrames) {
    const uint32_t end = std::min(motion.frame_count(), begin + kPieceFrames);
    const size_t frames = end - begin;
    GetRequest request;
    request.frames = {begin, end};
    PoseBuffer out;
    out.rotations = {rotations.data(), frames * joints};
    out.translations = {translations.data(), frames * translated};
    MOCAPDB_RETURN_IF_ERROR(db.Get(motion, request, out));
    rotation_hash.Update(rotations.data(), frames * joints * sizeof(Quat));
    translation_hash.Update(translations.data(), frames * translated * sizeof(Vec3));
  }
  return Combine(rotation_hash.Finish(), translation_hash.Finish(), SkeletonHash(*skeleton));
}

}  // namespace mocapdb
