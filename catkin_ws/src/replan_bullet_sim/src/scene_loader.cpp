#include "replan_bullet_sim/scene_loader.h"

namespace replan {
namespace sim {

SceneObstacle toSceneObstacle(const ScenarioObstacle& o) {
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
  return so;
}

SimScene toSimScene(const Scenario& s) {
  SimScene scene;
  static_cast<Scenario&>(scene) = s;
  for (const ScenarioObstacle& o : s.obstacles) scene.sim_obstacles.push_back(toSceneObstacle(o));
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
