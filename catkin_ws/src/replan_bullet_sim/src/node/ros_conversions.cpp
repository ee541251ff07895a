#include "ros_conversions.h"

namespace replan {
namespace sim {

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& t) {
  geometry_msgs::Pose p;
  p.position = toPointMsg(t.translation());
  const Eigen::Quaterniond q(t.linear());
  p.orientation.w = q.w();
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  return p;
}

geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform m;
  m.translation = toVectorMsg(t.translation());
  m.rotation = toPoseMsg(t).orientation;
  return m;
}

geometry_msgs::Point toPointMsg(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

geometry_msgs::Vector3 toVectorMsg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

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
