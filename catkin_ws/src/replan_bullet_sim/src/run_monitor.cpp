#include "replan_bullet_sim/run_monitor.h"

#include <cmath>

namespace replan {
namespace sim {

const char* toString(RunState s) {
  switch (s) {
    case RunState::kRunning:
      return "running";
    case RunState::kGoalReached:
      return "goal reached";
    case RunState::kFell:
      return "fell";
    case RunState::kTimeLimit:
      return "time limit";
  }
  return "?";
}

bool RunMonitorOptions::validate(std::string* error) const {
  if (!fall.validate(error)) return false;
  if (!(touchdown_force > liftoff_force && liftoff_force >= 0.0)) {
    if (error) *error = "run.touchdown_force must exceed run.liftoff_force >= 0";
    return false;
  }
  if (!(min_swing_time >= 0.0 && rest_speed > 0.0 && rest_time >= 0.0)) {
    if (error) *error = "run.min_swing_time, run.rest_speed and run.rest_time must be >= 0 (rest_speed > 0)";
    return false;
  }
  return true;
}

RunMonitor::RunMonitor(const Scenario& scenario, const SimulatedWorld& world, const RunMonitorOptions& options)
    : scenario_(scenario),
      options_(options),
      goal_(scenario.goal),
      contacts_(static_cast<int>(world.humanoid().robot().model.links().size()), world.numObstacles()),
      fall_(options.fall),
      zones_(scenario.floor_zones, world.humanoid().robot().config.sole_length,
             world.humanoid().robot().config.sole_width) {}

Pose2D RunMonitor::feetCentre(const SimulatedWorld& world) {
  const Eigen::Isometry3d l = world.humanoid().linkPose(world.soleLink(Side::kLeft));
  const Eigen::Isometry3d r = world.humanoid().linkPose(world.soleLink(Side::kRight));
  const Eigen::Vector3d c = 0.5 * (l.translation() + r.translation());
  const Eigen::Vector3d h = l.linear().col(0) + r.linear().col(0);
  return Pose2D(c.x(), c.y(), std::atan2(h.y(), h.x()));
}

RunState RunMonitor::update(const SimulatedWorld& world, double run_time) {
  const double t = world.time();
  contacts_.update(t, world.contacts());
  if (fall_.update(t, world.humanoid().basePose()) && state_ == RunState::kRunning) state_ = RunState::kFell;
  const FootForces& f = world.footForces();
  Eigen::Isometry3d soles[2];
  bool on_floor[2];
  for (int s = 0; s < 2; ++s) {
    soles[s] = world.humanoid().linkPose(world.soleLink(static_cast<Side>(s)));
    on_floor[s] = f.normal_force[s] > options_.touchdown_force;
    if (!airborne_[s] && f.normal_force[s] < options_.liftoff_force) {
      airborne_[s] = true;
      liftoff_time_[s] = t;
    } else if (airborne_[s] && on_floor[s]) {
      airborne_[s] = false;
      if (t - liftoff_time_[s] >= options_.min_swing_time && run_time >= 0.0) ++steps_;
    }
  }
  zones_.update(t, soles, on_floor);
  if (run_time < 0.0 || state_ != RunState::kRunning) return state_;
  last_run_time_ = run_time;
  const Pose2D c = feetCentre(world);
  const bool within = std::hypot(c.x - goal_.x, c.y - goal_.y) <= scenario_.goal_tolerance_xy &&
                      std::abs(wrapAngle(c.yaw - goal_.yaw)) <= scenario_.goal_tolerance_yaw;
  const bool at_rest = world.humanoid().baseLinearVelocity().norm() < options_.rest_speed && on_floor[0] && on_floor[1];
  if (within && at_rest) {
    if (rest_since_ < 0.0) rest_since_ = run_time;
    if (run_time - rest_since_ >= options_.rest_time) {
      reached_time_ = rest_since_;
      state_ = RunState::kGoalReached;
    }
  } else {
    rest_since_ = -1.0;
  }
  if (state_ == RunState::kRunning && run_time > scenario_.time_limit) state_ = RunState::kTimeLimit;
  return state_;
}

void RunMonitor::fill(const SimulatedWorld& world, RunResult* r) const {
  r->scenario = scenario_.name;
  r->reached_goal = state_ == RunState::kGoalReached;
  r->fell = fall_.fallen();
  r->fall_reason = fall_.reason();
  r->robot_obstacle_contacts = contacts_.totalEvents();
  r->max_contact_depth_m = contacts_.maxDepth();
  r->floor_zone_violations = zones_.violations();
  r->floor_zone_log = zones_.log();
  r->time_to_goal_s = reached_time_;
  r->steps_executed = steps_;
  const Pose2D c = feetCentre(world);
  r->final_xy_error = std::hypot(c.x - goal_.x, c.y - goal_.y);
  r->final_yaw_error = std::abs(wrapAngle(c.yaw - goal_.yaw));
  r->sim_time_s = world.time();
}

}  // namespace sim
}  // namespace replan
