/// @file
/// Directed control sampler of the footstep RRT: ranks every action of the dense set by how close its landing brings
/// the stance to the target, then checks the best ones in order and returns the first valid step.
#pragma once

#include <ompl/control/DirectedControlSampler.h>

#include <functional>
#include <memory>
#include <vector>

#include "replan_core/planner/action_table.h"
#include "replan_core/planner/phase_profile.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

class FootstepControlSampler : public ompl::control::DirectedControlSampler {
 public:
  FootstepControlSampler(const ompl::control::SpaceInformation* si, std::shared_ptr<const StepChecker> checker,
                         std::shared_ptr<const ActionTable> table, double yaw_weight, int checks_per_extension,
                         double crossing_rank_penalty = 0.0);

  /// OMPL interface: `dest` holds the target on entry and the reached state on success. Returns 1 (one step) on
  /// success, 0 when none of the best-ranked actions is valid. The step's volume depends on the previous control;
  /// without it the source is taken as a standing stance.
  unsigned int sampleTo(ompl::control::Control* control, const ompl::base::State* source,
                        ompl::base::State* dest) override;
  unsigned int sampleTo(ompl::control::Control* control, const ompl::control::Control* previous,
                        const ompl::base::State* source, ompl::base::State* dest) override;

  /// The planner's entry point: like sampleTo, but skips the actions marked in `used` (already expanded or known
  /// invalid from this source; empty = none) and marks every action it checks. Returns the chosen action or -1.
  /// `lift_off_free`: the source's checkLiftOff() is known valid, so each step is checked without it.
  /// `own_lift_off_only`: the source's checkLiftOff() collides, so only actions that own their lift-off can leave it.
  /// Actions that do not follow `previous_action` (CrossingRules::follows) are skipped unchecked; crossing actions rank
  /// crossing_rank_penalty m behind.
  /// `landing_ok` (optional): called for each valid step; false passes it over like an invalid one (the planner's
  /// dead-end and duplicate landings), so that the next-ranked actions still get their checks.
  int bestValidAction(const Footstep& source, int previous_action, const Pose2D& target_centre, std::vector<bool>* used,
                      StepValidity* last_failure, bool lift_off_free = false, bool own_lift_off_only = false,
                      const std::function<bool(int)>& landing_ok = nullptr);

  int64_t checks() const { return checks_; }
  /// Ranking and checks are timed into `profile` (null: not timed).
  void setProfile(PhaseProfile* profile) { profile_ = profile; }

 private:
  unsigned int sampleFrom(ompl::control::Control* control, int previous_action, const ompl::base::State* source,
                          ompl::base::State* dest);

  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const ActionTable> table_;
  double yaw_weight_;
  int checks_per_extension_;
  double crossing_rank_penalty_;
  int64_t checks_ = 0;
  PhaseProfile* profile_ = nullptr;
  std::vector<std::pair<double, int>> ranked_;  ///< preallocated ranking buffer (long heads only)
  std::vector<std::pair<double, int>> head_;    ///< the best-ranked entries, in order (preallocated)
};

}  // namespace replan
