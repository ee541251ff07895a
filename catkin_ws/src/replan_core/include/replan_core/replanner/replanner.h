/// @file
/// The real-time replanner (ROS-free): holds the current plan Ψᴺ and its trajectory φⁿ, revalidates the steps that
/// may still change whenever the world or the goal changes, replans from the first uncommitted step within the time
/// the commit horizon leaves, splices the new steps into φⁿ through the gait module and emits φⁿ⁺¹.
///
/// Commit horizon (docs/DESIGN.md, "Timeline and trajectory replacement"): the step being executed and the next one are
/// committed; replanning starts at the first uncommitted step u, and the splice index k0 lies between the lift-off of
/// step u − 1 and that of step u. No plan in time for an invalid step gives the next graded change (below); an invalid
/// goal gives a stop: feet together after the committed steps. A trajectory whose steps fail the replanner's own step
/// check is never emitted.
///
/// Inside the commit horizon: the committed steps are revalidated too. One that became invalid (something moved onto
/// it) is changed at the earliest step the server still accepts a splice for, the invalid step itself while its
/// lift-off lies beyond the server margin. A committed step that cannot be changed (in the air already, too late, or
/// the gait or the check refuse every change) is reported as lost (ReplanOutcome::committed_lost, committedLost()),
/// once per step.
///
/// Graded changes: an invalid step, committed or not, is answered by the first of these that the gait walks and the
/// step check passes, each step at its own time (StepChange, in this order): a new way on (a planning query); a
/// shorter, else a turned landing of that step (the action set's landings nearest the original), then the feet
/// together; a stop with the feet together before it; a step back, then the feet together. The outcome says which
/// step was invalid, what was changed and why each change before it was refused (ReplanOutcome::changed_step,
/// change, refused).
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
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/replanner/collision_warnings.h"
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
  /// nothing, the next graded change is emitted at once (a shorter landing, a stop with the feet together, a step
  /// back; StepChange) and the search goes on in the next update() with the budget the commit horizon leaves
  /// (ReplanOutcome::search_pending).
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
  /// s: budget of the search for an escape step (planner/escape_step.h) when planning from rest finds no first step
  /// at all (a dead start next to an obstacle); 0: no escape steps. Needs setEscape().
  double escape_budget = 1.0;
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

/// What the reaction to an invalid step sent, the graded changes in the order they are tried. Matches
/// replan_msgs/PlannerStatus CHANGE_*.
enum class StepChange : uint8_t {
  kNone = 0,            ///< nothing could be sent (ReplanOutcome::refused says why)
  kWayOn = 1,           ///< a new plan from the stance before the invalid step (or from the first uncommitted one)
  kShorterLanding = 2,  ///< the invalid step lands short of where it was planned, then the feet close
  kTurnedLanding = 3,   ///< the invalid step lands as far, turned or wider, then the feet close
  kStop = 4,            ///< the feet close before the invalid step
  kStepBack = 5,        ///< the invalid step's foot lands behind the stance foot, then the feet close
};
const char* toString(StepChange c);

/// What one update() did.
struct ReplanOutcome {
  bool replanned = false;  ///< a planning query ran
  bool emitted = false;    ///< `trajectory` is new and must be sent
  bool stop = false;       ///< the emitted trajectory ends at rest for want of a way on (any change but kWayOn)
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
  /// A committed step found invalid in this update (trajectory step index), -1 if none; then either it was changed
  /// (committed_saved: the emitted trajectory replaces it, or stops before it) or it is lost (committed_lost: the
  /// robot will take it; `message` says why nothing could change it).
  int committed_invalid = -1;
  bool committed_saved = false;
  bool committed_lost = false;
  /// The reaction to an invalid step (committed or not): the trajectory step index found invalid (-1: this update
  /// answered none), what was sent for it (kNone: nothing could be) and each change tried before it, or instead of
  /// it, with why it was refused ("new way on: timeout; shorter landing: 9 landings collide, ...").
  int changed_step = -1;
  StepChange change = StepChange::kNone;
  std::string refused;
  /// The query ended early: an environment update was waiting (setPreemption). A search on that found nothing goes
  /// on after it (search_pending), and no failure is counted.
  bool preempted = false;
  /// Planning from rest found no first step and an escape step was emitted instead (setEscape).
  bool escape = false;
  /// s: the warning time of the reaction emitted by this update (collision_warnings.h): from the first update that
  /// found the invalid step it answers to that step's predicted collision. NaN when it answered no collision, or one
  /// answered before.
  double warning_time_s = std::numeric_limits<double>::quiet_NaN();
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
  /// Maps a controller cycle to the clock of the world's motion estimates (s), so that revalidation checks each
  /// planned step at its own time (StepChecker::checkStepAt): moving obstacles are met only where they may be while
  /// the step sweeps its volume. Empty (the default): steps are checked without their time.
  using CycleClock = std::function<double(int64_t)>;
  void setCycleClock(CycleClock clock) { cycle_clock_ = std::move(clock); }
  /// Planning from rest that finds no first step at all takes an escape step from `escape` instead (one step whose
  /// motion alone passes the exact check; escape_budget), walked to its end without the swept-volume revalidation
  /// that refused it, and plans again from the stance it leaves. Null: none (the default).
  void setEscape(std::shared_ptr<const class EscapeStepFinder> escape) { escape_ = std::move(escape); }
  /// Revalidates, replans if needed, and emits. `k_now`: the controller's current cycle (an estimate). From rest it
  /// plans with the whole budget; while walking it replans from the first uncommitted step (a step became invalid, a
  /// new goal, a search on after a stop or a failure), walks on into the pending steps, or looks for a shorter plan.
  ReplanOutcome update(int64_t k_now, const std::string& trigger);
  /// The server accepted trajectory `id`: the controller now plays it. Rejections fall back to the last one accepted.
  void accepted(uint32_t id);
  /// The server rejected trajectory `id`: the controller still plays the last accepted trajectory (or stands, if
  /// none was accepted since the stance was set); fall back to it and replan from there.
  void rejected(uint32_t id);

  ReplannerState state() const { return state_; }
  bool hasTrajectory() const { return current_.has_value(); }
  const LowerBodyTrajectory& trajectory() const { return current_->trajectory; }
  /// Action of each step of the current trajectory (footsteps[i + 2]); empty without one.
  const std::vector<int>& actions() const;
  /// The planned steps after the current trajectory's last one (beyond the gait horizon), in order; empty without one.
  const std::vector<PlannedStep>& pending() const;
  /// Number of steps of the whole plan: the trajectory's and the pending ones.
  int plannedStepCount() const;
  /// Step j of the whole plan (trajectory steps first, then pending ones); j < plannedStepCount().
  PlannedStep plannedStep(int j) const;
  /// Id of the last trajectory emitted (a fallback after a rejection keeps it: ids only increase).
  uint32_t trajectoryId() const { return last_id_; }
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
  /// Committed steps that became invalid and were changed in time, and those that could not be (each counted once).
  uint64_t committedSaved() const { return committed_saved_; }
  uint64_t committedLost() const { return committed_lost_; }
  /// Escape steps taken (setEscape).
  uint64_t escapes() const { return escapes_; }
  /// Reactions with a warning time (ReplanOutcome::warning_time_s), one per collision answered.
  uint64_t warningTimeSamples() const { return warning_time_samples_; }

 private:
  /// One emitted trajectory and the plan it walks: the current one, the one before it (the server may still accept
  /// it) and the last one the server accepted (what the controller plays).
  struct EmittedPlan {
    LowerBodyTrajectory trajectory;
    std::vector<int> actions;          ///< of each trajectory step (footsteps[i + 2])
    std::vector<PlannedStep> pending;  ///< the plan's steps after the trajectory's last one, in order
    uint32_t id = 0;                   ///< the id it was emitted under
    bool stop = false;                 ///< the feet close at its end for want of a (valid) way on
    /// One escape step from rest, checked on its real motion, not by the swept volumes (setEscape).
    bool escape = false;
    uint64_t escape_map_revision = 0;  ///< the map it was last found free on
  };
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
  /// The planned steps from `first` on (up to `end`, exclusive; -1: all), checked at their times; the first failing
  /// index (its check in `validity`) or -1.
  int firstInvalid(int first, StepValidity* validity, int end = -1) const;
  /// Planned step j was found invalid (`v`) by the update at cycle k_now: tracks its collision for the warning time.
  void noteCollision(int j, const StepValidity& v, int64_t k_now);
  /// The update emitted a change answering the collision of the step landing at `landing`: its warning time into
  /// `out` (and the reason), the first time only.
  void noteAnswer(const Footstep& landing, ReplanOutcome* out);
  /// The cycle at which planned step j lifts off: the trajectory's timing, extrapolated for the pending steps.
  int64_t liftOffCycle(int j) const;
  /// The steps from `from` on, checked; at their lift-off cycles when given (parallel to `steps`) and a cycle clock
  /// is set, else without their time.
  bool stepsValid(const Stance& from, const std::vector<PlannedStep>& steps,
                  const std::vector<int64_t>& lift_offs = {}) const {
    return stepsStatus(from, steps, lift_offs) == StepStatus::kValid;
  }
  /// The same, with why the first failing step fails (kValid when none does).
  StepStatus stepsStatus(const Stance& from, const std::vector<PlannedStep>& steps,
                         const std::vector<int64_t>& lift_offs = {}) const;
  double remainingCost(int first) const;
  double elapsed(double t0) const { return clock_() - t0; }
  /// Makes `t` the current plan under the next id (the current one becomes the previous one) and reports it in `out`.
  void emit(LowerBodyTrajectory&& t, std::vector<int>&& actions, std::vector<PlannedStep>&& pending, bool stop,
            ReplanOutcome* out);
  /// Counts a planning query and adds its figures to `out`.
  void recordQuery(const PlanResult& plan, ReplanOutcome* out);

  // The modes of update(), one per situation.
  /// The current trajectory has ended at cycle k (the robot stands or settles at its final stance).
  bool walkEnded(int64_t k) const;
  /// A walk ended: its final stance becomes the model's, re-anchored on the measured one. Returns true when the goal
  /// is reached from there (then state() says so).
  bool endWalk(ReplanOutcome* out);
  /// No trajectory: plans from the stance with the whole budget (the robot waits) and starts a walk.
  /// `reanchor_tried`: endWalk() has just re-anchored (or not).
  void planFromRest(int64_t k_now, double t0, const std::string& trigger, bool reanchor_tried, ReplanOutcome* out);
  /// Planning from rest found no first step: looks for an escape step and walks it (true when one was emitted).
  bool escapeFromRest(int64_t k_now, double t0, const PlanRequest& request, ReplanOutcome* out);
  /// Generates the walk of `plan` from the stance and emits it.
  void startWalk(int64_t k_now, double t0, const PlanResult& plan, ReplanOutcome* out);
  /// Walking: revalidates the committed steps (reactInsideCommitHorizon), then the steps from the first uncommitted
  /// one, and picks the mode below (or nothing).
  void updateWalk(int64_t k_now, double t0, const std::string& trigger, ReplanOutcome* out);
  /// A step is invalid, the goal is new or the last plan failed: replans from the first uncommitted step u within
  /// the time left before its lift-off (first the reaction budget for an invalid step), else stops or keeps.
  /// `after_failure`: a stop or a failure is current (state kStopping or kFailed); without a new goal or an invalid
  /// step the query searches on.
  void replanWalk(int64_t k_now, double t0, int u, int invalid, StepStatus why, const std::string& trigger,
                  bool after_failure, ReplanOutcome* out);
  /// A committed step became invalid: changes it at the earliest step a splice still reaches, or reports it lost.
  /// Returns true when it handled the update (a committed step was invalid and could be worked on).
  bool reactInsideCommitHorizon(int64_t k_now, double t0, const std::string& trigger, ReplanOutcome* out);
  /// The current trajectory starts after the splice a change of committed step c needs (walk-ons or replans from
  /// after c's lift-off, their first samples still ahead): until then the controller plays an earlier one, the last
  /// emitted that starts at or before the splice, which carries step c too. Makes that one current and returns the
  /// current one (to be restored when nothing replaces it); empty when the current trajectory holds the splice, or
  /// the one played there does not hold it or lands step c elsewhere.
  std::optional<EmittedPlan> spliceIntoPlayed(int64_t k_now, double t0, int c);
  /// Reports committed step `step` of the current trajectory lost (once per step), with `why`.
  void reportLost(int step, const std::string& why, ReplanOutcome* out);
  /// The valid walk runs short of the gait horizon: splices the pending steps on (no planning).
  void walkOn(int64_t k_now, double t0, int u, ReplanOutcome* out);
  /// The valid walk: a search for a shorter plan with improvement_budget, taken when it costs at most
  /// shorter_plan_ratio of the rest of the current plan.
  void improveWalk(int64_t k_now, double t0, int u, ReplanOutcome* out);

  /// The budget left for a query from step u: up to its lift-off (or the trajectory's end), less the server margin,
  /// the generation reserve and the time the update took so far; at most max_budget and `cap`. Seconds.
  double budgetLeft(int64_t k_now, double t0, int u, double cap) const;
  /// The last cycle a splice from step u may start at: its lift-off, or the trajectory's end.
  int64_t spliceLimit(int u) const;
  /// The first cycle a splice from step u emitted now can start at: after the server margin, and after the lift-off
  /// of step u - 1.
  int64_t spliceStart(int64_t k_now, double t0, int u) const;
  /// A search on after a stop may be preempted: searches on have not been preempted for max_search_preemption in a
  /// row.
  bool searchOnPreemptible() const;
  /// A planning query from `stance` (step u) with `budget` s; `improvement`: a search for a shorter plan (it spends
  /// the whole budget improving); `preemptible`: setPreemption() may end it.
  PlanResult queryFrom(const Stance& stance, int u, double budget, bool improvement, bool preemptible,
                       ReplanOutcome* out);
  /// Takes the plan found from step u: the own check, then the splice (a stop or the trajectory kept on failure).
  void takePlan(int64_t k_now, double t0, int u, int invalid, const Stance& stance, const PlanResult& plan,
                ReplanOutcome* out);
  using GaitCall =
      std::function<GaitStatus(const std::vector<Footstep>& steps, LowerBodyTrajectory* out, std::string* error)>;
  /// Walks the plan `steps` up to `horizon` steps (0: all) through `gait` (a generate or a splice); the steps
  /// walked go to `actions`, the rest to `pending`. Refused at the horizon, it tries a later cut, then the whole plan.
  GaitStatus walkHorizon(const std::vector<PlannedStep>& steps, int horizon, const GaitCall& gait,
                         LowerBodyTrajectory* t, std::vector<int>* actions, std::vector<PlannedStep>* pending,
                         std::string* error) const;
  /// No new way on from step u (`no_way_on` says why): emits the first graded change the gait and the check allow for
  /// the invalid step (changeLanding, changeStop, changeStepBack; a stop in a moving obstacle's margins last), else
  /// keeps the trajectory. Without an invalid step (a failed goal, a search on) only the stop is tried. A current stop
  /// that is still valid is kept.
  void changeOrKeep(int64_t k_now, double t0, int u, int invalid, const std::string& no_way_on, ReplanOutcome* out);
  /// The graded changes, one per kind; each returns true when it emitted, else adds why to `out->refused`.
  /// A shorter (kShorterLanding), else a turned or wider (kTurnedLanding) landing of the invalid step after the
  /// plan's steps u .. invalid − 1, then the feet together.
  bool changeLanding(int64_t k_now, double t0, int u, int invalid, ReplanOutcome* out);
  /// The feet together after the plan's steps u .. invalid − 1 (at most the replan horizon), else right after the
  /// committed steps. `in_margins`: a stop refused only by a moving obstacle's margins is sent too (the last resort:
  /// it still ends the walk before the invalid step).
  /// `margins_refused` (may be null): set when a stop was refused only by a moving obstacle's margins.
  bool changeStop(int64_t k_now, double t0, int u, int invalid, bool in_margins, bool* margins_refused,
                  ReplanOutcome* out);
  /// The invalid step's foot lands behind the stance foot instead (the shortest step back first), then the feet
  /// together.
  bool changeStepBack(int64_t k_now, double t0, int u, int invalid, ReplanOutcome* out);
  /// The landings of the invalid step's action set (same support, no crossing action) for `kind`, nearest the
  /// planned landing first: kShorterLanding ahead of the feet-together stance but short of the planned landing,
  /// kTurnedLanding as far ahead but another heading or width, kStepBack behind the stance foot.
  std::vector<int> landingCandidates(int invalid, StepChange kind) const;
  /// Tries the candidate actions for the invalid step in order (a cheap check of the step alone at its planned
  /// lift-off first, at most kLandingSplices spliced): the plan's steps u .. invalid − 1, the candidate, the feet
  /// together. True when one was emitted as `kind`.
  bool tryLandings(int64_t k_now, double t0, int u, int invalid, const std::vector<int>& candidates, StepChange kind,
                   ReplanOutcome* out);
  /// Walks `steps` (the new steps from u on), then brings the feet together, and emits it as a stop of kind `kind`
  /// when every step from u passes the check at its time (or is refused only by a moving obstacle's margins, with
  /// `in_margins`; without it such a refusal sets `margins_refused` when given). False with the reason in `why`
  /// otherwise.
  bool spliceStop(int64_t k_now, double t0, int u, std::vector<PlannedStep> steps, StepChange kind, bool in_margins,
                  std::string* why, bool* margins_refused, ReplanOutcome* out);
  /// The step that brings the trailing foot of `s` beside the one that landed last; none when it stands there.
  std::optional<Footstep> closingStep(const Stance& s) const;
  /// The action that left `support` where it stands in `s` (the last landing, else the stance's description).
  int previousAction(const Stance& s, const Footstep& support) const;
  /// Appends to `out->reason` what the reaction changed, or that nothing could be.
  static void describeChange(ReplanOutcome* out);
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
  /// The next update() plans towards the goal as towards a new one: set by setGoal() and clearGoal(), and again when
  /// a plan from rest fails or the server rejects what was emitted; cleared once a plan for the goal is emitted, or
  /// once a query for it fails while walking (the stop's state kStopping or kFailed then carries the retry).
  bool plan_goal_anew_ = false;
  std::optional<EmittedPlan> current_;
  /// Plans emitted before current_ that the controller may still play, oldest first, each starting later than the one
  /// before it: a plan replaces its predecessors from its first sample on, so one that starts no earlier than a
  /// later plan is never played and is dropped (at most kEarlierPlans kept).
  std::vector<EmittedPlan> earlier_;
  // What the controller really plays: plans emitted after it may still be refused.
  std::optional<EmittedPlan> accepted_;
  uint32_t last_id_ = 0;  // of the last plan emitted
  ReplannerState state_ = ReplannerState::kIdle;
  double last_improvement_ = -1e9;
  Preemption preemption_;
  CycleClock cycle_clock_;
  std::shared_ptr<const EscapeStepFinder> escape_;
  uint64_t escapes_ = 0;
  int preempted_in_row_ = 0;      // searches on preempted since the last one that ran to the end
  double preempted_since_ = 0.0;  // clock_() of the first of them
  uint64_t preemptions_ = 0;
  uint64_t replans_ = 0, failures_ = 0, own_check_rejections_ = 0, reanchors_ = 0, measurements_refused_ = 0;
  uint64_t committed_saved_ = 0, committed_lost_ = 0;
  CollisionWarnings warnings_;
  uint64_t warning_time_samples_ = 0;
  // The landing of the last committed step reported lost (map frame): the same step is counted once, whichever
  // trajectory carries it.
  std::optional<Footstep> lost_landing_;
};

}  // namespace replan
