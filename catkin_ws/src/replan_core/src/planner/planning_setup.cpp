#include "replan_core/planner/planning_setup.h"

#include <algorithm>

#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

namespace {
constexpr double kMaxActionYaw = 0.20;  // rad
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
  // With the full default heading range (+-0.30 rad) the builder finds no walkable corner in one octant of the set
  // (forward, wide and toe-in together) and gives up; +-0.20 rad builds.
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
