#include "obstacle_message.h"

#include "replan_ros/geometry_conversions.h"

namespace replan {
namespace sim {

replan_msgs::Obstacle3D toObstacleMsg(const SceneObstacle& o, const Eigen::Isometry3d& pose) {
  replan_msgs::Obstacle3D m;
  m.id = o.body.id;
  m.pose = toPoseMsg(pose);
  switch (o.body.shape) {
    case ObstacleBody::Shape::kBox:
      m.shape = replan_msgs::Obstacle3D::BOX;
      m.size = {o.body.size.x(), o.body.size.y(), o.body.size.z()};
      break;
    case ObstacleBody::Shape::kCylinder:
      m.shape = replan_msgs::Obstacle3D::CYLINDER;
      m.size = {o.body.size.x(), o.body.size.y()};
      break;
    case ObstacleBody::Shape::kSphere:
      m.shape = replan_msgs::Obstacle3D::SPHERE;
      m.size = {o.body.size.x()};
      break;
    case ObstacleBody::Shape::kMesh:
      m.shape = replan_msgs::Obstacle3D::MESH;
      m.mesh_resource = o.mesh_uri;
      m.mesh_scale = o.body.scale;
      break;
  }
  return m;
}

}  // namespace sim
}  // namespace replan
