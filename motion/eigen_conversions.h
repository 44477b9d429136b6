// Quat/Vec3 <-> Eigen, component by component. Internal: only .cc files that do
// their math with Eigen include it, so no public header reaches Eigen.
//
// Eigen's Quaternion stores x, y, z, w and mocapdb's Quat stores w, x, y, z
// (include/mocapdb/quaternion.h): never reinterpret one as the other. Both use
// the Hamilton product and rotate column vectors, so the math carries over as is.
#pragma once

#include <Eigen/Geometry>

#include "mocapdb/quaternion.h"
#include "motion/rotation.h"

namespace mocapdb {

inline Eigen::Quaternionf ToEigen(const Quat& q) { return Eigen::Quaternionf(q.w, q.x, q.y, q.z); }
inline Quat FromEigen(const Eigen::Quaternionf& q) { return Quat{q.w(), q.x(), q.y(), q.z()}; }

inline Eigen::Vector3f ToEigen(const Vec3& v) { return Eigen::Vector3f(v.x, v.y, v.z); }
inline Vec3 FromEigen(const Eigen::Vector3f& v) { return Vec3{v.x(), v.y(), v.z()}; }

inline Eigen::Quaterniond ToEigen(const QuatD& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z); }
inline QuatD FromEigen(const Eigen::Quaterniond& q) { return QuatD{q.w(), q.x(), q.y(), q.z()}; }

}  // namespace mocapdb
