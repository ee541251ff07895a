/// @file
/// Eigen <-> Bullet conversions (Bullet is built with double precision here, see CMakeLists.txt).
#pragma once

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>

namespace replan {
namespace sim {

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btQuaternion toBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
inline Eigen::Quaterniond toEigen(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }

inline btTransform toBt(const Eigen::Isometry3d& t) {
  return btTransform(toBt(Eigen::Quaterniond(t.linear()).normalized()), toBt(Eigen::Vector3d(t.translation())));
}
inline Eigen::Isometry3d toEigen(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = toEigen(t.getRotation()).normalized().toRotationMatrix();
  out.translation() = toEigen(t.getOrigin());
  return out;
}

}  // namespace sim
}  // namespace replan
