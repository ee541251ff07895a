/// @file
/// A way out of a dead start. Next to an obstacle the swept volumes can refuse every first step from a standing stance:
/// each half is a union over the contexts it may occur in, and the lift-off half of the stance reaches towards every
/// next step (docs/DESIGN.md, "Swept volumes"). The motion of one step from rest to rest has no context left to
/// cover: the gait walks exactly that step, and the robot's link geometry sampled every 1 ms against the map (the
/// exact check of the benchmarks and of plan verification) says whether it is free. An escape step is such a step,
/// taken alone; planning goes on from the stance it leaves, at rest again.
#pragma once

#include <ompl/base/PlannerTerminationCondition.h>

#include <memory>
#include <string>

#include "replan_core/environment/occupancy_map.h"
#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/swept_volume/robot_bodies.h"

namespace replan {

struct EscapeStepParameters {
  double sample_period = 0.001;  ///< s between two samples of the step's motion
  int max_candidates = 64;       ///< steps walked and sampled at most, best first
};

struct EscapeStepResult {
  bool found = false;
  PlannedStep step;      ///< the step to take alone, from the request's stance
  int candidates = 0;    ///< steps the placement rules allow from the stance (either foot)
  int checked = 0;       ///< of them, walked and sampled until one was free
  double time_ms = 0.0;  ///< wall time of the search
  std::string hit_body;  ///< the last candidate's colliding body, when none was found
};

class EscapeStepFinder {
 public:
  /// `checker` gives the landings and the placement rules; `map` is the live map the planner checks against.
  EscapeStepFinder(std::shared_ptr<const StepChecker> checker, std::shared_ptr<const WalkingPatternGenerator> generator,
                   std::shared_ptr<const RobotBodies> bodies, std::shared_ptr<const OccupancyMap> map,
                   const EscapeStepParameters& params = EscapeStepParameters());

  /// The best step from the standing stance of `request` (either foot, regular actions only) whose motion alone, from
  /// rest to rest, is free at every sample: candidates are ranked by `field`'s cost-to-go at the feet centre they leave
  /// (the distance to the goal without a field) and walked in that order until one is free, `ptc` fires or
  /// max_candidates have been sampled. Not real-time: each candidate runs the gait and about 10^3 samples.
  EscapeStepResult find(const PlanRequest& request, const CostToGo* field,
                        const ompl::base::PlannerTerminationCondition& ptc) const;

  /// Is the walk of `step` alone from the standing stance (`left`, `right`) still free on the map as it is now?
  bool stillFree(const Footstep& left, const Footstep& right, const PlannedStep& step) const;

  uint64_t mapRevision() const { return map_->revision(); }

 private:
  bool motionFree(const PlanRequest& request, const PlannedStep& step, std::string* hit_body) const;

  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const WalkingPatternGenerator> generator_;
  std::shared_ptr<const RobotBodies> bodies_;
  std::shared_ptr<const OccupancyMap> map_;
  EscapeStepParameters params_;
};

}  // namespace replan
