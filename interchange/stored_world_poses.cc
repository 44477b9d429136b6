// ComputeWorldPoses for a stored motion (include/mocapdb/kinematics.h): the
// chain's rotations and the translations are read through Database::Get in
// batches and stepped through the same forward kinematics as a Motion's.
#include <algorithm>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/kinematics.h"
#include "motion/kinematics.h"

namespace mocapdb {
namespace {

// Frames read per Get: memory follows the batch, not the motion.
constexpr uint32_t kBatchFrames = 4096;

}  // namespace

Status ComputeWorldPoses(const Database& db, const MotionRef& motion,
                         const WorldPoseRequest& request, const WorldPoseBuffer& out) {
  MOCAPDB_ASSIGN_OR_RETURN(auto skeleton, db.GetSkeleton(motion));
  if (auto checked =
          CheckWorldPoseRequest(motion.frame_count(), skeleton->joint_count(), request, out);
      !checked.ok()) {
    return checked.status();
  }
  const KinematicChain chain(*skeleton, request.joints);
  const size_t size = chain.size();
  const size_t translated = motion.translated_count();
  std::vector<Quat> local, rotations(size);
  std::vector<Vec3> translations, positions(size);
  for (uint32_t begin = request.frames.begin; begin < request.frames.end;) {
    const uint32_t end = begin + std::min(kBatchFrames, request.frames.end - begin);
    local.resize(size_t{end - begin} * size);
    translations.resize(size_t{end - begin} * translated);
    GetRequest get;
    get.frames = {begin, end};
    get.joints = chain.joints();
    MOCAPDB_RETURN_IF_ERROR(db.Get(motion, get, PoseBuffer{local, {}, translations}));
    for (uint32_t f = begin; f < end; ++f) {
      const size_t i = f - begin;
      chain.Pose(std::span<const Quat>(local).subspan(i * size, size),
                 std::span<const Vec3>(translations).subspan(i * translated, translated), positions,
                 rotations);
      ScatterWorldPose(chain, request.joints, positions, rotations, f - request.frames.begin, out);
    }
    begin = end;
  }
  return Status::Ok();
}

}  // namespace mocapdb
