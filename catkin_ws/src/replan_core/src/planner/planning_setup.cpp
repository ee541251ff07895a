#include "replan_core/planner/planning_setup.h"

#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

bool loadPlanningSetup(const std::string& robot_name, const std::string& cache_dir, PlanningSetup* setup,
                       std::string* error) {
  PlanningSetup s;
  s.robot = loadRobotShared(robot_name, error);
  if (!s.robot) return false;
  if (!GaitParameters::forRobot(*s.robot, &s.gait, error)) return false;
  s.generator = std::make_shared<WalkingPatternGenerator>(s.robot, s.gait);
  auto bodies = std::make_shared<RobotBodies>();
  if (!RobotBodies::fromRobot(s.robot, bodies.get(), error)) return false;
  s.bodies = bodies;
  s.action_params = ActionSetParameters::forRobot(s.robot->config);
  auto volumes = std::make_shared<SweptVolumeSet>();
  BuildReport report;
  const SweptVolumeStatus st = loadOrBuildSweptVolumes(
      s.bodies, s.gait, s.action_params, motionSourceFor(s.generator), s.volume_params,
      cache_dir.empty() ? defaultSweptVolumeCacheDir() : cache_dir, nullptr, volumes.get(), &report, error);
  if (st != SweptVolumeStatus::kOk) {
    if (error) *error = std::string("swept volumes: ") + toString(st) + (error->empty() ? "" : ": " + *error);
    return false;
  }
  if (volumes->actions().size() == 0) {
    if (error) *error = "swept volumes: empty action set";
    return false;
  }
  s.volumes = volumes;
  *setup = std::move(s);
  return true;
}

}  // namespace replan
