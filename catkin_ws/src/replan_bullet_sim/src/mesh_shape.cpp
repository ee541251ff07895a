#include "replan_bullet_sim/mesh_shape.h"

namespace replan {
namespace sim {

std::unique_ptr<btConvexHullShape> makeConvexHull(const std::vector<Eigen::Vector3d>& vertices, double margin) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& v : vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  hull->recalcLocalAabb();
  hull->optimizeConvexHull();
  hull->setMargin(margin);
  return hull;
}

}  // namespace sim
}  // namespace replan
