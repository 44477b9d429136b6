#include "scene_import/scene_space.h"

#include <cmath>
#include <optional>

namespace mocapdb::scene_internal {
namespace {

std::optional<double> Number(const aiScene& scene, const char* key) {
  if (scene.mMetaData == nullptr) return std::nullopt;
  int32_t integer;
  if (scene.mMetaData->Get(key, integer)) return integer;
  float single;
  if (scene.mMetaData->Get(key, single)) return single;
  double twice;
  if (scene.mMetaData->Get(key, twice)) return twice;
  return std::nullopt;
}

// The FBX GlobalSettings axis (0 x, 1 y, 2 z) and sign, with FBX's Y-up defaults.
Result<Eigen::Vector3d> FbxAxis(const aiScene& scene, const char* axis_key, const char* sign_key,
                                int fallback, const std::string& source_name) {
  const double axis = Number(scene, axis_key).value_or(fallback);
  const double sign = Number(scene, sign_key).value_or(1);
  if (!(axis == 0 || axis == 1 || axis == 2) || !(sign == 1 || sign == -1)) {
    return Status::InvalidArgument(source_name + ": FBX GlobalSettings " + axis_key + " " +
                                   std::to_string(axis) + " / " + sign_key + " " +
                                   std::to_string(sign) + " is not an axis and a sign");
  }
  Eigen::Vector3d unit = Eigen::Vector3d::Zero();
  unit[static_cast<int>(axis)] = sign;
  return unit;
}

Result<Eigen::Matrix3d> FbxAxes(const aiScene& scene, const std::string& source_name) {
  MOCAPDB_ASSIGN_OR_RETURN(Eigen::Vector3d coord,
                           FbxAxis(scene, "CoordAxis", "CoordAxisSign", 0, source_name));
  MOCAPDB_ASSIGN_OR_RETURN(Eigen::Vector3d up,
                           FbxAxis(scene, "UpAxis", "UpAxisSign", 1, source_name));
  MOCAPDB_ASSIGN_OR_RETURN(Eigen::Vector3d front,
                           FbxAxis(scene, "FrontAxis", "FrontAxisSign", 2, source_name));
  // Row i picks the file's component that becomes mocapdb's axis i.
  Eigen::Matrix3d rows;
  rows.row(0) = coord.transpose();
  rows.row(1) = up.transpose();
  rows.row(2) = front.transpose();
  const double determinant = rows.determinant();
  if (determinant == 0) {
    return Status::InvalidArgument(source_name +
                                   ": FBX GlobalSettings name one axis twice (CoordAxis, "
                                   "UpAxis, FrontAxis)");
  }
  if (determinant < 0) {
    return Status::NotSupported(source_name +
                                ": FBX GlobalSettings describe a left-handed axis system; a "
                                "mirrored rotation is no rotation (spec/scene-import.md 4)");
  }
  return rows;
}

}  // namespace

Result<SceneFormat> SceneFormatOf(std::string_view extension, const std::string& source_name) {
  if (extension == ".fbx") return SceneFormat::kFbx;
  if (extension == ".gltf" || extension == ".glb") return SceneFormat::kGltf;
  if (extension == ".dae") return SceneFormat::kCollada;
  return Status::InvalidArgument(source_name + ": not a scene file extension (" +
                                 std::string(extension) + "); expected .fbx, .gltf, .glb, .dae");
}

Result<Eigen::Affine3d> SceneToMocapdb(const aiScene& scene, SceneFormat format,
                                       double metres_per_unit, const std::string& source_name) {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  double file_metres = 1.0;
  if (format == SceneFormat::kFbx) {
    MOCAPDB_ASSIGN_OR_RETURN(axes, FbxAxes(scene, source_name));
    const double centimetres = Number(scene, "UnitScaleFactor").value_or(1.0);
    if (!std::isfinite(centimetres) || !(centimetres > 0)) {
      return Status::InvalidArgument(source_name + ": FBX UnitScaleFactor " +
                                     std::to_string(centimetres) + " is not a positive unit");
    }
    file_metres = centimetres / 100.0;
  }
  Eigen::Affine3d conversion = Eigen::Affine3d::Identity();
  conversion.linear() = axes * (file_metres / metres_per_unit);
  return conversion;
}

}  // namespace mocapdb::scene_internal
