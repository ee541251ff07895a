/// @file
/// What the footstep planner needs from the world: the dense action set and the validity of one step.
///
/// The planner is written against this interface so that it does not depend on how the environment stores
/// obstacles or swept volumes. The environment module provides the production implementation (an adapter over its
/// action set, swept volumes and OctoMap); tests and baselines provide their own.
#pragma once

#include <Eigen/Geometry>
#include <limits>

#include "replan_core/common/pose2d.h"

namespace replan {
class CrossingRules;
struct FieldRaster;
}  // namespace replan

namespace replan {

/// Why a step or a stance is not allowed.
enum class StepStatus {
  kValid,
  kCollision,       ///< the legs' swept volume (or the standing legs) intersect an occupied cell
  kFloorZone,       ///< a sole touches a floor zone
  kOffFloor,        ///< a sole is not fully on free floor (outside the map, or the floor under it is occupied)
  kUnreachable,     ///< the action is not in the set, or the feet would overlap
  kNonFinite,       ///< NaN or inf in a pose
  kMovingObstacle,  ///< the legs' swept volume meets where a moving obstacle may be while the step sweeps it
};
const char* toString(StepStatus s);

struct StepValidity {
  StepStatus status = StepStatus::kValid;
  int piece = -1;  ///< first colliding piece of the swept volume on kCollision (for markers and status), else -1
  /// s after the step's lift-off: on kMovingObstacle from a timed check (checkStepAt), when the first piece found to
  /// meet the obstacle begins to be swept (the collision's predicted time); NaN otherwise.
  double collision_after_s = std::numeric_limits<double>::quiet_NaN();
  bool valid() const { return status == StepStatus::kValid; }
};

/// The dense footstep action set and the checks over it. Implementations must be thread-compatible: const methods
/// may be called concurrently only if the implementation says so; the planner calls them from one thread.
class StepChecker {
 public:
  virtual ~StepChecker() = default;

  /// Number of actions; actions are indexed 0 .. actionCount() - 1.
  virtual int actionCount() const = 0;
  /// Where the swing foot lands (side = the other foot, pose, apex height) when `action` is taken from `support`.
  /// Real-time safe: no allocation.
  virtual Footstep landing(const Footstep& support, int action) const = 0;
  /// Is the whole step (swing of the other foot, then landing) allowed when `action` is taken from `support`, the
  /// feet standing as `previous_action` (the action that landed `support`) left them?
  virtual StepValidity checkStep(const Footstep& support, int previous_action, int action) const = 0;
  /// checkStep() for a step whose swing lifts off at `lift_off` (s, on the clock of the world's motion estimates):
  /// moving obstacles are met only where they may be while each part of the step is swept. The default ignores
  /// the time (a world without moving obstacles).
  virtual StepValidity checkStepAt(const Footstep& support, int previous_action, int action, double lift_off) const {
    (void)lift_off;
    return checkStep(support, previous_action, action);
  }
  /// Can any step at all leave `support` (feet placed by `previous_action`)? Checks what every next step shares,
  /// so that the planner drops dead-end stances when it lands on them instead of failing every extension from
  /// them. The default answers yes: the full check of each step still decides.
  virtual StepValidity checkLiftOff(const Footstep& support, int previous_action) const {
    (void)support;
    (void)previous_action;
    return {};
  }
  /// checkStep() for a support whose checkLiftOff() was valid on the current world: an implementation may skip
  /// what every step from there shares. The planner checks each stance's lift-off once, when it lands there.
  virtual StepValidity checkStepAfterLiftOff(const Footstep& support, int previous_action, int action) const {
    return checkStep(support, previous_action, action);
  }
  /// The rules of the set's crossing family (crossing/crossing_rules.h), or null without one: then every action is
  /// regular and follows every other.
  virtual const CrossingRules* crossingRules() const { return nullptr; }
  /// The action that best describes a stance: `support` having landed next to `other` (for the first step of a walk
  /// or a replan from a stance that no planned action produced).
  virtual int stanceAction(const Footstep& support, const Footstep& other) const = 0;
  /// Can the robot stand with its soles at `left` and `right` (placement and standing legs)?
  virtual StepValidity checkStance(const Footstep& left, const Footstep& right) const = 0;
  /// The world column by column for the planner's cost-to-go (planner/cost_to_go.h): fills `raster` (sized by the
  /// caller) and returns true, or returns false when the implementation has no map to show (the planner then runs
  /// unguided).
  virtual bool fieldRaster(FieldRaster* raster) const {
    (void)raster;
    return false;
  }
  /// The region of the floor the map covers (map frame); footsteps outside it are never valid.
  virtual Eigen::AlignedBox2d floorBounds() const = 0;
  /// Lateral distance between sole centres when standing with parallel feet (m).
  virtual double feetSeparation() const = 0;
};

}  // namespace replan
