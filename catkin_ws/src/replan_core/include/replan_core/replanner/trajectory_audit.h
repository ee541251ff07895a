/// @file
/// An independent check of the trajectories a planner emits, one after the other (a replayed run, a live stack):
/// each one free of collision with the map as it is when the trajectory arrives (the robot's link geometry sampled
/// along the whole trajectory, not the planner's swept volumes), without jumps between consecutive samples, and
/// continuous with the trajectory in effect at its start index k0 (the one it replaces from k0 on).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "replan_core/environment/occupancy_map.h"
#include "replan_core/gait/lower_body_trajectory.h"
#include "replan_core/swept_volume/robot_bodies.h"

namespace replan {

struct TrajectoryAuditParameters {
  double period = 0.005;                 ///< s between collision samples, (0, 0.1]
  double splice_joint_tolerance = 0.02;  ///< rad, |q_new(k0) - q_in_effect(k0)| per joint (the server's tolerance)
  double splice_base_tolerance = 0.02;   ///< m, free-flyer position at k0
  /// m, free-flyer position at k0 of a walk from rest (k0 at or after the last sample of the trajectory in effect,
  /// both in double support): the planner re-anchors it on where the robot really stands (the server's
  /// rest_base_continuity_tolerance).
  double rest_base_tolerance = 0.5;
  double splice_base_turn_tolerance = 0.02;  ///< rad, free-flyer orientation at k0 (the server's tolerance)
  double rest_base_turn_tolerance = 0.5;     ///< rad, the same for a walk from rest (re-anchored on the heading)
  double max_joint_step = 0.05;  ///< rad between consecutive samples (10 rad/s at 5 ms): a jump, not a motion
  double max_base_step = 0.02;   ///< m between consecutive samples (4 m/s at 5 ms)
  bool validate(std::string* error) const;
};

enum class AuditVerdict {
  kOk,
  kMalformed,           ///< no samples, non-finite values, bad dt
  kCollides,            ///< a link touches an occupied cell
  kJump,                ///< consecutive samples too far apart (joints or base)
  kStepIndexBackwards,  ///< the step index decreases, or skips a step
  kRewritesPast,        ///< k0 before the start of the trajectory in effect
  kDiscontinuous,       ///< not continuous with the trajectory in effect at k0
};
const char* toString(AuditVerdict v);

struct AuditResult {
  AuditVerdict verdict = AuditVerdict::kOk;
  std::string detail;  ///< what failed, where
};

class TrajectoryAudit {
 public:
  TrajectoryAudit(std::shared_ptr<const RobotBodies> bodies, const TrajectoryAuditParameters& params);

  /// Checks `t` against `map` and the trajectory in effect; on kOk or any verdict but kMalformed, `t` becomes the
  /// trajectory in effect from its k0 on (what a controller that took it would play). Not real-time safe.
  AuditResult check(const LowerBodyTrajectory& t, const OccupancyMap& map);

  uint64_t checked() const { return checked_; }
  uint64_t failures(AuditVerdict v) const { return counts_[static_cast<int>(v)]; }

 private:
  AuditResult checkSamples(const LowerBodyTrajectory& t) const;
  AuditResult checkSplice(const LowerBodyTrajectory& t) const;

  std::shared_ptr<const RobotBodies> bodies_;
  TrajectoryAuditParameters params_;
  std::optional<LowerBodyTrajectory> in_effect_;
  uint64_t checked_ = 0;
  uint64_t counts_[7] = {0, 0, 0, 0, 0, 0, 0};
};

}  // namespace replan
