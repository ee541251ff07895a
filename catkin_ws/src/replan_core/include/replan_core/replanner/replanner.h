/// @file
/// The real-time replanner (ROS-free): holds the current plan Ψᴺ and its trajectory φⁿ, revalidates the steps that
/// may still change whenever the world or the goal changes, replans from the first uncommitted step within the time
/// the commit horizon leaves, splices the new steps into φⁿ through the gait module and emits φⁿ⁺¹.
///
/// Commit horizon (docs/DESIGN.md, "Timeline and trajectory replacement"): the step being executed and the next one are committed; replanning starts at the
/// first uncommitted step u, and the splice index k0 lies between the lift-off of step u − 1 and that of step u.
/// No plan in time (or an invalid goal) gives a stop: feet together after the committed steps, before the first
/// invalid one. A trajectory whose steps fail the replanner's own step check is never emitted.
///
/// Gait horizon: the gait walks at most `horizon_steps` uncommitted steps of the plan, so that a splice costs the
/// same on a 2 m and on a 20 m walk. The trajectory then ends at rest after its last step (safe if nothing follows);
/// the rest of the plan is pending and is spliced on, step chunk by step chunk, while the robot walks. Revalidation
/// covers the trajectory's uncommitted steps and the pending ones.
///
/// Measured stance: the robot drifts from its plan (its feet slip, its tracking is not perfect), and a plan made from
/// the model's feet alone carries the drift to the goal. Given the feet as measured (setMeasuredStance), planning from
/// rest (the start, a finished walk or stop, a new goal while standing) re-anchors the model on them when they are
/// off by more than reanchor_xy / reanchor_yaw, or by less when that is enough to miss the goal tolerance: the goal
/// is judged from where the robot really stands, and a walk that misses it is followed by a correction walk. While
/// walking, the plan is followed as it is.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/replanner/measured_stance.h"

namespace replan {

struct ReplannerParameters {
  int committed_steps = 2;           ///< the step being executed and the next one
  double shorter_plan_ratio = 0.8;   ///< take a new plan when its remaining cost is at most this times the current one
  double server_margin = 0.10;       ///< s between the emission of a trajectory and its first sample (k0)
  double generation_reserve = 0.06;  ///< s kept from the budget for splicing, checking and sending
  double max_budget = 1.0;           ///< s, planning budget cap (also from standing)
  double improvement_budget = 0.05;  ///< s, budget of a search for a shorter plan while the current one is valid
  double improvement_period = 1.0;   ///< s between two searches for a shorter plan
  /// Uncommitted plan steps walked by one generated trajectory (0: the whole plan). The rest waits as pending steps.
  int horizon_steps = 8;
  /// Pending steps are spliced on once fewer than this many uncommitted steps remain in the trajectory.
  int extend_below = 4;
  /// Uncommitted plan steps walked by the trajectory of a replan (0: horizon_steps). Its splice is part of the
  /// reaction latency and costs about its length; the rest of the plan is pending and walked on as usual.
  int replan_horizon_steps = 4;
  /// s, budget of the first planning query once a step became invalid (0: the whole budget at once). When it finds
  /// nothing, a stop is emitted at once (the valid steps before the invalid one, then feet together) and the
  /// search goes on in the next update() with the budget the commit horizon leaves (ReplanOutcome::search_pending).
  double reaction_budget = 0.025;
  /// m and rad kept from the goal tolerance when planning: the robot ends a little off its planned stance (the
  /// controller's tracking, the last step's settling), and the goal counts as reached with the full tolerance. A
  /// plan at the edge of the tolerance would otherwise miss it. At most half the tolerance is kept.
  double goal_allowance_xy = 0.02;
  double goal_allowance_yaw = 0.03;
  /// m and rad: a measured stance off the model's by more than this (feet centre) re-anchors planning from rest.
  double reanchor_xy = 0.03;
  double reanchor_yaw = 0.05;
  /// m: a measured stance farther off than this from the model's is not believed (a localization jump, wrong frames;
  /// the server accepts a walk from rest at most its rest_base_continuity_tolerance away) and is not used.
  double reanchor_max_xy = 0.5;
  /// m: a measured stance whose feet disagree by more than this with the model's placement of one foot relative to
  /// the other is not a drift of the stance the controller holds, and is not used (see StanceOffset::feet_mismatch).
  double reanchor_max_feet_mismatch = 0.05;
  /// s: once the searches on after a stop have been preempted (setPreemption) for this long in a row, the next one
  /// runs to its end, so that the search cannot starve while something keeps moving (0: never preempted). While an
  /// obstacle slides into the path for a moment the searches give way to its updates; the one that runs to the end
  /// delays the reactions behind it by its budget.
  double max_search_preemption = 1.0;
  /// The ranges of parameterTable(), then the fields' relations (extend_below and replan_horizon_steps within
  /// horizon_steps, reanchor_max_xy at least reanchor_xy).
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of every field: validate(), the planner node's reader and docs/PARAMETERS.md.
  static const ParameterTable<ReplannerParameters>& parameterTable();
};

/// Matches replan_msgs/PlannerStatus states.
enum class ReplannerState : uint8_t {
  kIdle = 0,
  kPlanning = 1,
  kExecuting = 2,
  kStopping = 3,
  kGoalReached = 4,
  kFailed = 5
};
const char* toString(ReplannerState s);

/// What one update() did.
struct ReplanOutcome {
  bool replanned = false;  ///< a planning query ran
  bool emitted = false;    ///< `trajectory` is new and must be sent
  bool stop = false;       ///< the emitted trajectory is a stop
  uint32_t id = 0;         ///< of the emitted trajectory
  std::string reason;      ///< why a replan happened ("goal changed", "obstacle moved: step 5 collides", ...)
  std::string message;     ///< failures
  PlanStatus plan_status = PlanStatus::kTimeout;
  double planning_ms = 0.0;
  int64_t plan_iterations = 0;   ///< tree extensions of the planning query
  uint32_t plan_seed = 0;        ///< the query's RNG seed: the planner's seed plus the number of earlier queries
  int64_t plan_step_checks = 0;  ///< step checks of the planning query
  double splice_ms = 0.0;        ///< the gait's generate or splice of the emitted trajectory
  double total_ms = 0.0;         ///< whole update: revalidation, planning, splicing, checks
  double budget_ms = 0.0;
  int first_uncommitted = -1;  ///< trajectory step index where replanning started
  int invalid_step = -1;       ///< first uncommitted step found invalid, -1 if none
  /// The reaction query found nothing within reaction_budget and a stop was emitted: call update() again soon, it
  /// goes on searching with the whole budget (and splices a walk-on plan into the stop when it finds one).
  bool search_pending = false;
  /// Planning from rest re-anchored the model's stance on the measured one (`reason` says by how much).
  bool reanchored = false;
  /// The query ended early: an environment update was waiting (setPreemption). A search on that found nothing goes
  /// on after it (search_pending), and no failure is counted.
  bool preempted = false;
};

class Replanner {
 public:
  using Clock = std::function<double()>;  ///< seconds, monotonic

  Replanner(std::shared_ptr<const StepChecker> checker, std::shared_ptr<const WalkingPatternGenerator> generator,
            const PlannerParameters& planner_params, const ReplannerParameters& params, Clock clock = nullptr);

  /// Where the robot stands before its first trajectory (or after a reset).
  void setStance(const Footstep& left, const Footstep& right);
  /// The feet as measured now (map frame), validated by the caller (stanceFromSoles, recent): planning from rest
  /// starts from them when they disagree with the model. Set it before each update(); clear it when the measurement
  /// is missing or stale (planning then goes on from the model).
  void setMeasuredStance(const Footstep& left, const Footstep& right);
  void clearMeasuredStance() { measured_.reset(); }
  /// Where the next plan from rest starts (the model's stance, re-anchored or not).
  const Footstep& stanceLeft() const { return stance_left_; }
  const Footstep& stanceRight() const { return stance_right_; }
  /// A new goal (feet centre); the next update() plans towards it.
  void setGoal(const Pose2D& goal, double tolerance_xy, double tolerance_yaw);
  void clearGoal();
  /// Polled by the queries that answer no invalid step (a search for a shorter plan, a search on after a stop):
  /// true ends them, so that an environment update waiting behind them is not delayed by their whole budget. It runs
  /// on the thread of update() at every planner iteration: it must be cheap (an atomic load), and may be empty.
  using Preemption = std::function<bool()>;
  void setPreemption(Preemption preemption) { preemption_ = std::move(preemption); }
  /// Revalidates, replans if needed, and emits. `k_now`: the controller's current cycle (an estimate).
  ReplanOutcome update(int64_t k_now, const std::string& trigger);
  /// The server accepted trajectory `id`: the controller now plays it. Rejections fall back to the last one accepted.
  void accepted(uint32_t id);
  /// The server rejected trajectory `id`: the controller still plays the last accepted trajectory (or stands, if
  /// none was accepted since the stance was set); fall back to it and replan from there.
  void rejected(uint32_t id);

  ReplannerState state() const { return state_; }
  bool hasTrajectory() const { return current_.has_value(); }
  const LowerBodyTrajectory& trajectory() const { return *current_; }
  /// Action of each step of the current trajectory (footsteps[i + 2]).
  const std::vector<int>& actions() const { return actions_; }
  /// The planned steps after the current trajectory's last one (beyond the gait horizon), in order.
  const std::vector<PlannedStep>& pending() const { return pending_; }
  /// Number of steps of the whole plan: the trajectory's and the pending ones.
  int plannedStepCount() const;
  /// Step j of the whole plan (trajectory steps first, then pending ones); j < plannedStepCount().
  PlannedStep plannedStep(int j) const;
  uint32_t trajectoryId() const { return id_; }
  /// First step of the current trajectory that replanning may change at cycle k.
  int firstUncommitted(int64_t k) const;
  /// Index of the first step of the current trajectory whose swing has not ended at cycle k.
  int stepInProgress(int64_t k) const;
  const StepChecker& checker() const { return *checker_; }
  uint64_t replans() const { return replans_; }
  uint64_t failures() const { return failures_; }
  uint64_t ownCheckRejections() const { return own_check_rejections_; }
  /// Times planning from rest re-anchored on the measured stance.
  uint64_t reanchors() const { return reanchors_; }
  /// Measured stances that were off the model but not believed (reanchor_max_xy, reanchor_max_feet_mismatch).
  uint64_t measurementsRefused() const { return measurements_refused_; }
  /// Queries that ended early for an environment update (setPreemption).
  uint64_t preemptions() const { return preemptions_; }

 private:
  struct Stance {
    Footstep left, right;
    Side last_landed = Side::kLeft;  ///< the foot that landed last (the support for the next step)
    int last_action = -1;            ///< the action of that landing, -1 for the start stance
    void land(const PlannedStep& p) {
      (p.foot.side == Side::kLeft ? left : right) = p.foot;
      last_landed = p.foot.side;
      last_action = p.action;
    }
  };
  Stance stanceBefore(int step) const;
  PlanRequest requestFrom(const Stance& s, bool fixed_swing) const;
  /// The goal tolerance the planner gets: the goal's, less the allowance for where the robot really ends.
  void plannedTolerance(PlanRequest* request) const;
  /// The feet centre of the stance is within the goal's (full) tolerance.
  bool goalReachedFrom(const Footstep& left, const Footstep& right) const;
  /// At rest: moves the model's stance onto the measured one if they disagree by more than the threshold (or at all
  /// when the measured stance misses the goal tolerance that the model's meets) and the measurement is believed.
  /// Returns true when it did (then `out` says so).
  bool reanchor(ReplanOutcome* out);
  /// The planner parameters of the next query with `budget`: each query takes the next seed, so that a retry on an
  /// unchanged world searches anew instead of repeating the failure, and a replayed run draws the same seeds.
  PlannerParameters queryParameters(double budget, ReplanOutcome* out) const;
  /// The steps of the current trajectory from `first` on, checked; the first failing index or -1.
  int firstInvalid(int first, StepStatus* status) const;
  bool stepsValid(const Stance& from, const std::vector<PlannedStep>& steps) const;
  double remainingCost(int first) const;
  double elapsed(double t0) const { return clock_() - t0; }
  bool emit(LowerBodyTrajectory&& t, std::vector<int>&& actions, std::vector<PlannedStep>&& pending, bool stop,
            ReplanOutcome* out);
  using GaitCall =
      std::function<GaitStatus(const std::vector<Footstep>& steps, LowerBodyTrajectory* out, std::string* error)>;
  /// Walks the plan `steps` up to `horizon` steps (0: all) through `gait` (a generate or a splice); the steps
  /// walked go to `actions`, the rest to `pending`. Refused at the horizon, it tries a later cut, then the whole plan.
  GaitStatus walkHorizon(const std::vector<PlannedStep>& steps, int horizon, const GaitCall& gait,
                         LowerBodyTrajectory* t, std::vector<int>* actions, std::vector<PlannedStep>* pending,
                         std::string* error) const;
  /// Emits a stop from the first uncommitted step u: with `invalid` > u the plan's steps u .. invalid − 1 (at most
  /// the replan horizon) are walked first, then the feet close; if the gait or the check refuses that, the feet
  /// close right after the committed steps. A current stop that is still valid is kept.
  void stopOrKeep(int64_t k_now, double t0, int u, int invalid, ReplanOutcome* out);
  int replanHorizon() const;
  /// Splices `steps` (the plan from step u on) into the trajectory from the first uncommitted step u, up to the gait
  /// horizon, and emits the result. On failure returns false and, with `stop_on_failure`, emits a stop (or keeps the
  /// trajectory); without it the trajectory is kept (it ends at rest by itself).
  bool spliceFrom(int64_t k_now, double t0, int u, std::vector<PlannedStep> steps, bool stop_on_failure, int horizon,
                  int invalid, ReplanOutcome* out);

  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const WalkingPatternGenerator> generator_;
  PlannerParameters planner_params_;
  ReplannerParameters params_;
  Clock clock_;
  Footstep stance_left_, stance_right_;
  struct MeasuredFeet {
    Footstep left, right;
  };
  std::optional<MeasuredFeet> measured_;
  std::optional<Pose2D> goal_;
  double tolerance_xy_ = 0.10, tolerance_yaw_ = 0.15;
  uint64_t goal_version_ = 0, plan_goal_version_ = 0;
  std::optional<LowerBodyTrajectory> current_, previous_;
  // What the controller really plays: trajectories emitted after it may still be refused.
  std::optional<LowerBodyTrajectory> accepted_;
  std::vector<int> accepted_actions_;
  std::vector<PlannedStep> accepted_pending_;
  bool accepted_is_stop_ = false;
  std::vector<int> actions_, previous_actions_;
  std::vector<PlannedStep> pending_, previous_pending_;
  uint32_t id_ = 0, previous_id_ = 0;
  ReplannerState state_ = ReplannerState::kIdle;
  bool current_is_stop_ = false;
  double last_improvement_ = -1e9;
  Preemption preemption_;
  int preempted_in_row_ = 0;      // searches on preempted since the last one that ran to the end
  double preempted_since_ = 0.0;  // clock_() of the first of them
  uint64_t preemptions_ = 0;
  uint64_t replans_ = 0, failures_ = 0, own_check_rejections_ = 0, reanchors_ = 0, measurements_refused_ = 0;
};

}  // namespace replan
