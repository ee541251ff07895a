#include "replan_core/planner/scenario_world.h"

#include <limits>

#include "replan_core/environment/world_update.h"

namespace replan {

MapStatus scenarioObstacleShape(const ScenarioObstacle& o, ObstacleShape* shape, std::string* error) {
  switch (o.shape) {
    case ScenarioObstacle::Shape::kBox:
      *shape = ObstacleShape::box(o.size.at(0), o.size.at(1), o.size.at(2));
      return MapStatus::kOk;
    case ScenarioObstacle::Shape::kCylinder:
      *shape = ObstacleShape::cylinder(o.size.at(0), o.size.at(1));
      return MapStatus::kOk;
    case ScenarioObstacle::Shape::kSphere:
      *shape = ObstacleShape::sphere(o.size.at(0));
      return MapStatus::kOk;
    case ScenarioObstacle::Shape::kMesh:
      return loadMeshShape(o.mesh_file, o.scale, shape, error);
  }
  return MapStatus::kDegenerateShape;
}

Eigen::AlignedBox2d scenarioFloorBounds(const Scenario& s, double margin) {
  Eigen::AlignedBox2d box;
  box.extend(s.start.position());
  box.extend(s.goal.position());
  for (const GoalChange& g : s.goal_changes) box.extend(g.goal.position());
  for (const ScenarioObstacle& o : s.obstacles) {
    ObstacleShape shape;
    std::string ignored;
    if (scenarioObstacleShape(o, &shape, &ignored) != MapStatus::kOk) continue;
    const double r = shape.localHalfExtents().norm();  // any orientation
    std::vector<Eigen::Isometry3d> poses = {o.pose.toIsometry()};
    for (const ObstacleWaypoint& w : o.trajectory) poses.push_back(w.pose.toIsometry());
    if (o.swing) {
      for (double a : {-o.swing->amplitude, o.swing->amplitude}) poses.push_back(o.swing->turned(poses[0], a));
    }
    for (const Eigen::Isometry3d& p : poses) {
      box.extend(p.translation().head<2>() + Eigen::Vector2d(r, r));
      box.extend(p.translation().head<2>() - Eigen::Vector2d(r, r));
    }
  }
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

namespace {
constexpr double kNoTeleportCheck = std::numeric_limits<double>::infinity();
}  // namespace

MapStatus buildScenarioWorld(const Scenario& s, double t, const OccupancyMapParameters& map_params, double floor_margin,
                             ScenarioWorld* world, std::string* error) {
  ScenarioWorld w;
  w.map = std::make_shared<OccupancyMap>(map_params);
  w.zones = std::make_shared<FloorZones>();
  ObstacleFrame frame;
  for (const ScenarioObstacle& o : s.obstacles) {
    ObstacleEntry e;
    e.id = o.id;
    const MapStatus st = scenarioObstacleShape(o, &e.shape, error);
    if (st != MapStatus::kOk) return st;
    const Eigen::Isometry3d pose = o.poseAt(t);
    e.pose = ObstaclePose(pose.translation(), Eigen::Quaterniond(pose.linear()));
    frame.push_back(std::move(e));
  }
  // A new map: nothing to jump from, so no teleport distance applies.
  const ObstacleFrameResult r = applyObstacleFrame(frame, kNoTeleportCheck, w.map.get());
  if (r.status != MapStatus::kOk) {
    if (error) *error = r.error;
    return r.status;
  }
  if (!r.unplaced.empty()) {
    if (error) *error = "obstacle '" + r.unplaced[0].id + "': " + r.unplaced[0].error;
    return r.unplaced[0].status;
  }
  std::vector<FloorZone> zones;
  for (const FloorZoneSpec& z : s.floor_zones) zones.push_back(FloorZone{z.id, z.polygon});
  const MapStatus st = applyFloorZones(zones, w.zones.get(), error);
  if (st != MapStatus::kOk) return st;
  w.floor = scenarioFloorBounds(s, floor_margin);
  *world = std::move(w);
  return MapStatus::kOk;
}

}  // namespace replan
