#include "replan_bullet_sim/scene_loader.h"

namespace replan {
namespace sim {

SimScene toSimScene(const Scenario& s) {
  SimScene scene;
  scene.name = s.name;
  scene.robot = s.robot;
  scene.start = s.start;
  scene.goal = s.goal;
  scene.tolerance_xy = s.goal_tolerance_xy;
  scene.tolerance_yaw = s.goal_tolerance_yaw;
  scene.time_limit = s.time_limit;
  scene.depth_camera = s.sensors.depth_camera;
  scene.motion_capture = s.sensors.motion_capture;
  for (const ScenarioObstacle& o : s.obstacles) {
    SceneObstacle so;
    so.body.id = o.id;
    so.body.kinematic = o.moves();
    so.body.pose = o.pose.toIsometry();
    for (size_t i = 0; i < o.size.size() && i < 3; ++i) so.body.size[i] = o.size[i];
    switch (o.shape) {
      case ScenarioObstacle::Shape::kBox:
        so.body.shape = ObstacleBody::Shape::kBox;
        break;
      case ScenarioObstacle::Shape::kCylinder:
        so.body.shape = ObstacleBody::Shape::kCylinder;
        break;
      case ScenarioObstacle::Shape::kSphere:
        so.body.shape = ObstacleBody::Shape::kSphere;
        break;
      case ScenarioObstacle::Shape::kMesh:
        so.body.shape = ObstacleBody::Shape::kMesh;
        so.body.mesh_path = o.mesh_file;
        so.body.scale = o.scale;
        so.mesh_uri = "file://" + o.mesh_file;
        break;
    }
    so.motion = o;
    scene.obstacles.push_back(so);
  }
  for (const FloorZoneSpec& z : s.floor_zones) scene.floor_zones.push_back(FloorZonePolygon{z.id, z.polygon});
  scene.goal_changes = s.goal_changes;
  return scene;
}

bool loadSimScene(const std::string& path, SimScene* scene, std::string* error) {
  Scenario s;
  if (loadScenario(path, &s, error) != ScenarioStatus::kOk) return false;
  *scene = toSimScene(s);
  return true;
}

}  // namespace sim
}  // namespace replan
