#include "replan_core/planner/planning_setup.h"

#include <algorithm>

#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

namespace {
constexpr double kActionXMin = -0.09;    // m
constexpr double kActionXMax = 0.21;     // m
constexpr double kActionYMax = 0.28;     // m
constexpr double kMaxActionYaw = 0.20;   // rad
constexpr double kActionYawStep = 0.10;  // rad
}  // namespace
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
  // The builder keeps an action only if the gait walks it between the extreme corners of the set, so wide ranges
  // lose the long steps: with the environment's defaults no step longer than 0.03 m forward survives (364 of 2032
  // candidates kept); cut to this range the set keeps forward steps up to 0.09 m. The heading step keeps 0 on the
  // grid (the closing step needs it).
  s.action_params.x_min = std::max(s.action_params.x_min, kActionXMin);
  s.action_params.x_max = std::min(s.action_params.x_max, kActionXMax);
  s.action_params.y_max = std::min(s.action_params.y_max, kActionYMax);
  s.action_params.yaw_min = std::max(s.action_params.yaw_min, -kMaxActionYaw);
  s.action_params.yaw_max = std::min(s.action_params.yaw_max, kMaxActionYaw);
  s.action_params.yaw_step = kActionYawStep;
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
