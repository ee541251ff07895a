#include "replan_bullet_sim/depth_camera.h"

#include <cmath>

#include "replan_bullet_sim/bullet_conversions.h"

namespace replan {
namespace sim {

const ParameterTable<DepthCameraOptions>& DepthCameraOptions::parameterTable() {
  using P = DepthCameraOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"width", &P::width, R::closed(1, 200000), "pixels", "image width (width * height at most 200000)"},
      {"height", &P::height, R::closed(1, 200000), "pixels", "image height"},
      {"horizontal_fov", &P::horizontal_fov, R{0.0, 3.0, true, true}, "rad", "horizontal field of view"},
      {"vertical_fov", &P::vertical_fov, R{0.0, 3.0, true, true}, "rad", "vertical field of view"},
      {"min_range", &P::min_range, R::closed(0.0, 100.0), "m", "nearer points are dropped (below max_range)"},
      {"max_range", &P::max_range, R::openClosed(0.0, 100.0), "m", "farther points are dropped"},
      {"rate", &P::rate_hz, R::openClosed(0.0, 60.0), "Hz", "clouds"},
      {"include_ground", &P::include_ground, R(), "", "keep the floor's points"},
  };
  return table;
}

bool DepthCameraOptions::validate(std::string* error) const {
  if (!validateTable(parameterTable(), *this, "camera", error)) return false;
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (width * height > 200000) return fail("camera width*height must be in [1, 200000]");
  if (!(max_range > min_range)) return fail("camera ranges must satisfy 0 <= min_range < max_range <= 100 m");
  return true;
}

DepthCamera::DepthCamera(const DepthCameraOptions& options) : options_(options) {
  // A pinhole: pixel rays through an image plane at unit distance.
  const double fx = 0.5 * options.width / std::tan(0.5 * options.horizontal_fov);
  const double fy = 0.5 * options.height / std::tan(0.5 * options.vertical_fov);
  directions_.reserve(static_cast<size_t>(options.width) * options.height);
  for (int v = 0; v < options.height; ++v) {
    for (int u = 0; u < options.width; ++u) {
      const double left = -((u + 0.5) - 0.5 * options.width) / fx;
      const double up = -((v + 0.5) - 0.5 * options.height) / fy;
      directions_.push_back(Eigen::Vector3d(1.0, left, up).normalized());
    }
  }
}

void DepthCamera::render(const SimulatedWorld& world, const Eigen::Isometry3d& camera_in_world,
                         std::vector<Eigen::Vector3f>* points) const {
  points->clear();
  const btCollisionWorld* cw = world.collisionWorld();
  const Eigen::Vector3d origin = camera_in_world.translation();
  for (const Eigen::Vector3d& d : directions_) {
    const Eigen::Vector3d dir = camera_in_world.linear() * d;
    const btVector3 from = toBt(Eigen::Vector3d(origin + options_.min_range * dir));
    const btVector3 to = toBt(Eigen::Vector3d(origin + options_.max_range * dir));
    btCollisionWorld::ClosestRayResultCallback hit(from, to);
    hit.m_collisionFilterGroup = kSensorGroup;
    hit.m_collisionFilterMask = kObstacleGroup | (options_.include_ground ? kGroundGroup : 0);
    cw->rayTest(from, to, hit);
    if (!hit.hasHit()) continue;
    const Eigen::Vector3d p = camera_in_world.inverse() * toEigen(hit.m_hitPointWorld);
    points->push_back(p.cast<float>());
  }
}

}  // namespace sim
}  // namespace replan
