/// @file
/// Baseline (c) of the planner benchmark: weighted A* over the same dense action set and the same StepChecker, as
/// classic footstep planners do (humanoid_navigation's footstep_planner uses ARA*/AD* over a small set), with the
/// RRT's cost-to-go field (planner/cost_to_go.h) as its heuristic: steps and length still to go. Every expansion
/// generates all actions; steps are checked lazily, when their node is expanded. States are merged on a lattice of
/// the stance centre (position and heading) and the support side.
#pragma once

#include <memory>

#include "replan_core/planner/footstep_planner.h"

namespace replan {

struct AstarParameters {
  double time_budget = 1.0;       ///< s
  double heuristic_weight = 2.0;  ///< 1 = A* (optimal on the lattice, far too slow here); > 1 = weighted A*
  double length_weight = 0.5;     ///< same cost as the RRT: steps + length_weight * path length
  double lattice_xy = 0.05;       ///< m, stance-centre cells for duplicate detection
  double lattice_yaw = 0.10;      ///< rad
  double crossing_step_cost = PlannerParameters().crossing_step_cost;  ///< same as the RRT's
  /// The cost-to-go field's parameters (guided, field_*), the RRT's by default: the heuristic's metres to go.
  PlannerParameters field;
  bool validate(std::string* error) const;
};

class AstarFootstepPlanner {
 public:
  AstarFootstepPlanner(std::shared_ptr<const StepChecker> checker, const AstarParameters& params);
  PlanResult plan(const PlanRequest& request) const;

 private:
  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const class ActionTable> table_;
  AstarParameters params_;
};

}  // namespace replan
