#include "replan_core/planner/planning_setup.h"

#include <algorithm>

#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

namespace {
constexpr double kMaxActionYaw = 0.20;  // rad
constexpr double kActionXMin = -0.09;   // m
constexpr double kActionXMax = 0.21;    // m
constexpr double kActionYMax = 0.28;    // m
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
  // The builder keeps an action only if the gait walks it between the extreme corners of the set. With the default
  // ranges it finds no walkable corner in one octant (forward, wide and toe-in) and gives up; with the heading range
  // cut to +-0.20 rad it builds but keeps no forward step at all (every context walk from the backmost to the
  // foremost corner fails). A narrower set keeps forward steps.
  s.action_params.x_min = std::max(s.action_params.x_min, kActionXMin);
  s.action_params.x_max = std::min(s.action_params.x_max, kActionXMax);
  s.action_params.y_max = std::min(s.action_params.y_max, kActionYMax);
  s.action_params.yaw_min = std::max(s.action_params.yaw_min, -kMaxActionYaw);
  s.action_params.yaw_max = std::min(s.action_params.yaw_max, kMaxActionYaw);
  // The builder's view of the gait (swept_volume_builder.h declares motionSourceFor() but does not define it yet).
  MotionSource motion;
  const auto generator = s.generator;
  motion.standing = [generator](const Pose2D& centre) { return generator->standingState(centre); };
  motion.generate = [generator](const WalkState& initial, const std::vector<Footstep>& steps, LowerBodyTrajectory* out,
                                std::string* err) { return generator->generate(initial, steps, 0, out, err); };
  motion.double_support = s.gait.double_support;
  auto volumes = std::make_shared<SweptVolumeSet>();
  BuildReport report;
  const SweptVolumeStatus st = loadOrBuildSweptVolumes(s.bodies, s.gait, s.action_params, motion, s.volume_params,
                                                       cache_dir.empty() ? defaultSweptVolumeCacheDir() : cache_dir,
                                                       nullptr, volumes.get(), &report, error);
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
