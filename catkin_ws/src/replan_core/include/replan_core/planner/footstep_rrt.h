/// @file
/// The anytime footstep RRT, an ompl::base::Planner over the footstep control space.
///
/// Goal-biased RRT; each extension takes the best valid action towards the target (FootstepControlSampler). When a
/// stance can close (feet parallel at the goal) the plan is recorded. While time remains the tree restarts with a
/// branch-and-bound: a stance whose cost so far plus a lower bound of the steps to go is not below the best cost is
/// never added (Ferguson and Stentz's anytime RRT). Solutions are ompl::control::PathControl, the last state being
/// the closing step's landing.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include <memory>
#include <queue>
#include <vector>

#include "replan_core/crossing/crossing_search.h"
#include "replan_core/planner/action_table.h"
#include "replan_core/planner/cost_to_go.h"
#include "replan_core/planner/footstep_control_sampler.h"
#include "replan_core/planner/phase_profile.h"
#include "replan_core/planner/planner_parameters.h"
#include "replan_core/planner/stance_grid.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

/// Statistics of the last solve().
struct FootstepRrtStats {
  int64_t iterations = 0;
  int64_t step_checks = 0;
  int solutions = 0;
  int restarts = 0;
  size_t tree_size = 0;
  int64_t dead_ends = 0;       ///< landings dropped because no step can leave them (the lift-off collides)
  int64_t goal_exhausted = 0;  ///< goal-directed connects that failed at once from their nearest stance
  int64_t outside_domain = 0;  ///< random targets skipped: beyond the dynamic domain of their nearest stance
  int64_t crossings = 0;       ///< prep + lead + trail sequences added to the tree (addCrossing())
  double first_solution_s = -1.0;
  double best_solution_s = -1.0;
  double best_cost = 0.0;
  double best_length = 0.0;
  PhaseSeconds phase_cpu_s{};  ///< thread CPU time of solve() by phase (PhaseProfile)
};

class FootstepRrt : public ompl::base::Planner {
 public:
  /// `other_feet[i]`: the non-support sole of start state i (the stance the first step swings from);
  /// `root_actions[i]`: the action that left the feet in that stance (the first step's previous action).
  FootstepRrt(const ompl::control::SpaceInformationPtr& si, std::shared_ptr<const StepChecker> checker,
              std::shared_ptr<const ActionTable> table, const PlannerParameters& params,
              const Eigen::AlignedBox2d& sampling_box, const Eigen::AlignedBox2d& floor,
              std::vector<Footstep> other_feet, std::vector<int> root_actions,
              std::shared_ptr<const CostToGo> cost_to_go = nullptr);

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;

  const FootstepRrtStats& stats() const { return stats_; }
  /// The best plan's steps (landings with their actions), including the closing step; empty if none.
  const std::vector<std::pair<Footstep, int>>& bestSteps() const { return best_steps_; }

 private:
  struct Motion {
    Footstep support;
    Pose2D mid;  ///< midpoint of the two soles after this step (path length bookkeeping)
    int parent = -1;
    int action = -1;  ///< action from the parent (roots: the action that left the start stance)
    int steps = 0;
    double step_cost = 0.0;  ///< sum of ActionTable::stepCost() from the root
    double length = 0.0;
    double cost = 0.0;
    std::vector<bool> used;      ///< by action: already expanded from here or found invalid (empty = none)
    bool bounded = false;        ///< an extension from here failed: its dynamic domain applies
    bool lift_off_free = false;  ///< checkLiftOff() found valid (every landing the tree keeps; roots when checked)
    /// checkLiftOff() collides, but an action that owns its lift-off may leave (a crossing lead from feet side by
    /// side right behind a bar); only those are tried from here.
    bool own_lift_off_only = false;
    bool crossing_tried = false;  ///< extendCrossing() ran from here
  };
  double heuristicSteps(const Pose2D& centre) const;
  /// The goal-directed connect's next target from `centre`: down the cost-to-go, or the goal when unguided.
  Pose2D goalTarget(const Pose2D& centre, bool guided) const;
  /// The stance a goal-directed connect starts from: the lowest cost-to-go not yet tried (guided), or the one
  /// nearest the goal not yet tried.
  int goalConnectFrom(bool guided);
  bool tryClose(int motion_index);
  /// Grows one tree until a solution improves the best (returns true) or a limit fires (sets *stop).
  bool growTree(const ompl::base::PlannerTerminationCondition& ptc, bool* stop);
  void recordSolution(int motion_index, const Footstep& closing, int closing_action, double cost, double length);
  void storeSolution(int root, const std::vector<std::pair<Footstep, int>>& steps, double cost, double length);
  /// The cheapest valid closing step from `support` that lands within the goal tolerance and beats the best plan.
  bool closeFrom(const Footstep& support, int previous_action, double step_cost, double length, const Pose2D& mid,
                 Footstep* closing, int* action, double* cost, double* length_out);
  /// Re-steers the best plan by pursuing its stance centres `lookahead` m ahead; keeps the result if it is cheaper.
  bool smoothBest(double lookahead);
  /// From each root, pursues the cost-to-go field's path to the goal; true if that gave a (better) plan.
  bool walkDownField();
  /// Steps from roots_[root] pursuing `waypoints` `lookahead` m ahead (the best valid action towards each), closing
  /// at the goal within `max_steps`; stores the plan when it is the best so far. `forwards` as in extend().
  bool pursue(int root, const std::vector<Pose2D>& waypoints, double lookahead, size_t max_steps,
              bool forwards = false);
  double elapsed() const;
  /// One step from tree_[from] towards `target`: the new motion's index, or kFailed / kBlocked / kStalled / kSolved.
  /// `forwards`: face the way to the target (no walking backwards).
  int extend(int from, const Pose2D& target, bool forwards = false);
  /// When no regular step leaves tree_[from] towards `target` ahead: a crossing (CrossingSearch) over what blocks,
  /// its prep, lead and trail as three motions, or none. Tried once per stance. Returns like extend().
  int extendCrossing(int from, const Pose2D& target);
  /// CrossingSearch::find() from `support`, refusing trail landings the tree already holds.
  bool findCrossing(const Footstep& support, int previous, const Pose2D& target, CrossingSteps* out);
  /// Adds `c` after tree_[parent]; returns like extend().
  int addCrossing(int parent, const CrossingSteps& c);
  /// Does the tree already hold a stance of `landing`'s side within duplicate_distance of `centre`?
  bool holds(const Footstep& landing, const Pose2D& centre);
  /// The motion of `action` landing `support` after tree_[parent] (steps, cost and length carried on); not added.
  Motion makeMotion(int parent, const Footstep& support, int action, bool lift_off_free) const;
  /// Adds `m` (stance centre `centre`) to the tree and the grid; returns its index.
  int pushMotion(Motion&& m, const Pose2D& centre);
  /// Whether tree_[id], its stance centre at `centre`, is near enough to the goal and closes a plan there.
  bool closesAt(int id, const Pose2D& centre);

  ompl::control::SpaceInformation* csi_;
  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const ActionTable> table_;
  PlannerParameters params_;
  Eigen::AlignedBox2d box_;
  Eigen::AlignedBox2d floor_;
  std::vector<Footstep> other_feet_;
  std::vector<int> root_actions_;
  FootstepControlSampler sampler_;
  CrossingSearch crossing_;
  ompl::RNG rng_;
  std::vector<Motion> tree_;
  StanceGrid grid_;
  /// By motion: a goal-directed connect already failed from there. The next connect starts from the nearest stance
  /// not marked, instead of retrying the same dead end (cleared when every stance is marked).
  std::vector<char> goal_tried_;
  std::vector<std::pair<double, int>> closing_candidates_;  ///< closeFrom()'s scratch: (goal error, action)
  FootstepRrtStats stats_;
  std::vector<std::pair<Footstep, int>> best_steps_;
  double best_cost_ = 0.0;
  bool have_solution_ = false;
  std::vector<Footstep> roots_;
  int best_root_ = 0;
  const class FootstepGoal* goal_ = nullptr;
  std::shared_ptr<const CostToGo> cost_to_go_;  ///< null: unguided
  /// Guided: (cost-to-go, motion) of every stance, lowest first; goal-tried ones are dropped when they come up.
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> by_cost_to_go_;
  PhaseProfile profile_;
  bool guided_turn_ = false;  ///< the next goal-directed connect follows the field
  ompl::time::point start_time_;
  double lower_bound_steps_ = 0.0;
};

}  // namespace replan
