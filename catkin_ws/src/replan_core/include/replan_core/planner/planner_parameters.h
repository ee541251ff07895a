/// @file
/// Parameters of the RRT footstep planner: defaults in one place, ranges validated.
#pragma once

#include <cstdint>
#include <string>

#include "replan_core/common/parameter_table.h"

namespace replan {

struct PlannerParameters {
  double time_budget = 1.0;        ///< s, hard limit of one query
  double improvement_time = 0.25;  ///< s spent improving after the first solution (0: return the first solution)
  int64_t max_iterations = 0;      ///< tree extensions per query, 0 = unlimited (limits make runs reproducible)
  double goal_bias = 0.2;          ///< probability of extending towards the goal
  double yaw_weight = 0.25;        ///< m per rad in the distance between stances
  int checks_per_extension = 3;    ///< best-ranked actions checked before an extension gives up
  double length_weight = 0.5;      ///< plan cost = steps + length_weight * path length (m)
  double min_improvement = 0.999;  ///< an anytime solution must cost less than this times the best so far
  double sampling_margin = 1.0;    ///< m around the start and goal added to the local sampling box (clipped to the map)
  double global_sampling = 0.3;    ///< probability of sampling the whole floor instead of the local box (detours)
  double duplicate_distance = 0.01;  ///< m (and rad / yaw_weight): a new stance this close to a known one is dropped
  /// m, dynamic domain (Yershova et al. 2005): once an extension from a stance has failed, random targets farther
  /// than this from it, when it is their nearest stance, are skipped. Stances along walls otherwise draw most
  /// samples and fail them all. Until the first solution only. 0: off.
  double dynamic_domain = 0.5;
  /// Cost of a crossing action (action_set.h) on top of the 1 of every step: a lead and its trail cost 2 + 2 times
  /// this, more than the regular steps over the same distance, so that the anytime search keeps regular steps
  /// wherever they pass and crosses only where they are blocked (the A* baseline uses the same cost).
  double crossing_step_cost = 1.0;
  /// m added to a crossing action's ranking distance in the directed sampler: it ranks behind the regular landings
  /// up to this much closer to the target (and, by its high apex, behind those of the normal apex), so extensions
  /// on open floor take regular steps and reach the crossing actions once the regular ones towards the target are
  /// used up (blocked).
  double crossing_rank_penalty = 0.10;
  /// Guide the search with a cost-to-go field over the map (planner/cost_to_go.h): goal-directed connects start
  /// from the stance lowest on the field and head down it. false: towards the goal in a straight line.
  bool guided = true;
  double field_cell = 0.10;      ///< m, cell of the cost-to-go grid
  double field_margin = 3.0;     ///< m around the start and goal covered by the field (clipped to the map)
  double guide_lookahead = 1.0;  ///< m down the field to the target of a goal-directed step
  /// Stance centres nearer than this many feet separations to a tall obstacle or a zone cost 50 per m in the field
  /// (HRP-2: 0.23 m, the soles' half width and the swing foot's room).
  double field_min_clearance = 1.2;
  /// Feet separations from a tall obstacle beyond which the field costs 1 per m (HRP-2: 0.46 m, the arms' half span
  /// and the room the swept volumes keep).
  double field_body_clearance = 2.4;
  uint32_t seed = 1;  ///< RNG seed: the same seed and limits give the same plan

  /// Checks every range of parameterTable(); the error names the parameter.
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of every field: validate(), the planner node's reader and docs/PARAMETERS.md.
  static const ParameterTable<PlannerParameters>& parameterTable();
};

}  // namespace replan
