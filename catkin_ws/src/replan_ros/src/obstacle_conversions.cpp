#include "replan_ros/obstacle_conversions.h"

#include <cmath>

#include "replan_ros/geometry_conversions.h"

namespace replan {

namespace {
bool finite(double v) { return std::isfinite(v); }
}  // namespace

bool obstacleFromMsg(const replan_msgs::Obstacle3D& o, ObstacleShape* shape, ObstaclePose* pose, std::string* why) {
  if (o.id.empty()) {
    *why = "obstacle without id";
    return false;
  }
  if (!poseFromMsg(o.pose, pose, why)) {
    *why = "obstacle '" + o.id + "': " + *why;
    return false;
  }
  auto need = [&](size_t n) {
    if (o.size.size() == n) return true;
    *why =
        "obstacle '" + o.id + "': size has " + std::to_string(o.size.size()) + " values, expected " + std::to_string(n);
    return false;
  };
  switch (o.shape) {
    case replan_msgs::Obstacle3D::BOX:
      if (!need(3)) return false;
      *shape = ObstacleShape::box(o.size[0], o.size[1], o.size[2]);
      break;
    case replan_msgs::Obstacle3D::CYLINDER:
      if (!need(2)) return false;
      *shape = ObstacleShape::cylinder(o.size[0], o.size[1]);
      break;
    case replan_msgs::Obstacle3D::SPHERE:
      if (!need(1)) return false;
      *shape = ObstacleShape::sphere(o.size[0]);
      break;
    case replan_msgs::Obstacle3D::MESH: {
      std::string path = o.mesh_resource;
      if (path.rfind("file://", 0) == 0) path = path.substr(7);
      if (path.rfind("package://", 0) == 0 || path.empty()) {
        *why = "obstacle '" + o.id + "': mesh '" + o.mesh_resource + "' must be a file:// URI or a path";
        return false;
      }
      const double scale = o.mesh_scale == 0.0 ? 1.0 : o.mesh_scale;
      if (!finite(scale) || scale <= 0.0) {
        *why = "obstacle '" + o.id + "': bad mesh_scale";
        return false;
      }
      if (loadMeshShape(path, scale, shape, why) != MapStatus::kOk) {
        *why = "obstacle '" + o.id + "': " + *why;
        return false;
      }
      return true;
    }
    default:
      *why = "obstacle '" + o.id + "': unknown shape " + std::to_string(o.shape);
      return false;
  }
  if (validateShape(*shape, why) != MapStatus::kOk) {
    *why = "obstacle '" + o.id + "': " + *why;
    return false;
  }
  return true;
}

bool obstacleFrameFromMsg(const replan_msgs::Obstacles3D& msg, ObstacleFrame* frame, std::string* why) {
  frame->resize(msg.obstacles.size());
  for (size_t i = 0; i < msg.obstacles.size(); ++i) {
    ObstacleEntry& e = (*frame)[i];
    e.id = msg.obstacles[i].id;
    if (!obstacleFromMsg(msg.obstacles[i], &e.shape, &e.pose, why)) return false;
  }
  return true;
}

bool floorZonesFromMsg(const replan_msgs::FloorZones& msg, std::vector<FloorZone>* zones, std::string* why) {
  zones->clear();
  for (const auto& z : msg.zones) {
    FloorZone zone;
    zone.id = z.id;
    for (const auto& p : z.polygon.points) {
      if (!finite(p.x) || !finite(p.y)) {
        *why = "floor zone '" + z.id + "': non-finite vertex";
        return false;
      }
      zone.polygon.emplace_back(p.x, p.y);
    }
    zones->push_back(std::move(zone));
  }
  return true;
}

}  // namespace replan
