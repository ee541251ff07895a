// bench_planner: the footstep planner on the scene suite, against three baselines on the same code, in one process.
//
//   bench_planner [--scenes DIR] [--seeds N] [--baseline-seeds N] [--budget S] [--json OUT] [--markdown OUT]
//                 [--only NAME] [--methods rrt,footprint,legbox,astar] [--suite 0|1] [--moving N]
//                 [--robots hrp2c,jvrc1,...|all]
//
// Robots: each robot of --robots (its default action set and the swept volumes of the default cache) plans every
// scene with every method; the JSON and the Markdown put them side by side, per scene (with the planner's status of
// a scene a robot does not solve) and over the suite and the random scenes. The moving scenes and the replanning
// trials run for the first robot.
// Methods: rrt (swept volumes, this planner), footprint (baseline a: soles on a 2D projection of the map, the
// humanoid_navigation footstep_planner model), legbox (baseline b: one box around the legs per step), astar
// (baseline c: weighted A* over the same action set with the swept-volume check). Every method's first plan per
// scene is walked by the gait and its link geometry checked against the map every 1 ms (the exact check).
// Replanning latency: an obstacle dropped on the 5th uncommitted step of a walk in progress (periodic updates every
// 0.2 s before it, as in the node), update() timed.
// Moving scenes: crates crossing the way at known velocities, checked in space and time (environment/
// moving_obstacles.h); the RRT's success and first-solution time, and each first plan's steps checked at their own
// lift-off times along the gait's walk of the plan (StepChecker::checkStepAt) against where the crates really are then
// (their constant velocity, no uncertainty).
#include <stdlib.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "replan_core/common/command_line.h"
#include "replan_core/common/logger.h"
#include "replan_core/planner/astar_footstep_planner.h"
#include "replan_core/planner/cost_to_go.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/footprint_step_checker.h"
#include "replan_core/planner/leg_box_step_checker.h"
#include "replan_core/planner/plan_verification.h"
#include "replan_core/planner/planning_setup.h"
#include "replan_core/planner/scenario_world.h"
#include "replan_core/replanner/replanner.h"

using namespace replan;

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const double i = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(i);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (i - lo) * (v[hi] - v[lo]);
}

struct MethodStats {
  int runs = 0, solved = 0;
  std::vector<double> times_ms, steps;
  std::vector<double> first_ms, lengths;
  std::vector<PhaseSeconds> phases;          // thread CPU time by phase, per run
  int verified = 0, verified_colliding = 0;  // exact 1 ms check of the first plan(s)
  std::string first_failure;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

// Random clutter: boxes between a start and a goal 5 m apart. A scene is kept when a 2D path with
// kSolvableClearance from every box exists (the robot fits with room to spare); its reference is the 2D shortest
// path (16-connected grid, a few percent above the Euclidean one) keeping kReferenceClearance (the feet centre from
// the boxes: the arms' half span).
constexpr double kSolvableClearance = 0.40;   // m
constexpr double kReferenceClearance = 0.30;  // m
constexpr double kReferenceCell = 0.05;       // m

/// The 2D shortest path from `start` to `goal` keeping `clearance` from tall obstacles and zones; -1 if none.
double shortestPath2d(const ScenarioWorld& w, const Pose2D& start, const Pose2D& goal, double clearance) {
  FieldRaster raster;
  raster.resize(w.floor, kReferenceCell);
  rasterizeWorld(*w.map, w.zones.get(), 2.0, &raster);
  CostToGoOptions o;
  o.hard = true;
  o.min_clearance = o.zone_clearance = o.body_clearance = clearance;
  o.bar_cost = 1.0;
  CostToGo field(o);
  field.build(raster, goal.position());
  const double v = field.value(start.position());
  return std::isfinite(v) ? v : -1.0;
}

/// Scene `index` of the seeded generator: 6 to 12 boxes (0.2 to 0.9 m a side, 0.5 to 1.2 m high, any yaw) in
/// front of the goal; redrawn until solvable. Sets *reference to its 2D shortest path (m).
Scenario randomClutter(int index, uint32_t seed, double* reference) {
  std::mt19937 rng(seed * 100003u + static_cast<uint32_t>(index));
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  while (true) {
    Scenario sc;
    sc.name = "random_" + std::to_string(index);
    sc.start = Pose2D(0.0, 0.0, 0.0);
    sc.goal = Pose2D(5.0, u(-1.5, 1.5), u(-1.5, 1.5));
    const int n = 6 + static_cast<int>(u(0.0, 7.0));
    for (int i = 0; i < n; ++i) {
      ScenarioObstacle o;
      o.id = "box" + std::to_string(i);
      o.size = {u(0.2, 0.9), u(0.2, 0.9), u(0.5, 1.2)};
      o.pose.position = Eigen::Vector3d(u(0.9, 4.1), u(-2.0, 2.0), 0.5 * o.size[2]);
      o.pose.rpy.z() = u(-M_PI, M_PI);
      sc.obstacles.push_back(o);
    }
    ScenarioWorld w;
    std::string error;
    if (buildScenarioWorld(sc, 0.0, OccupancyMapParameters(), 1.0, &w, &error) != MapStatus::kOk) continue;
    if (shortestPath2d(w, sc.start, sc.goal, kSolvableClearance) < 0.0) continue;
    *reference = shortestPath2d(w, sc.start, sc.goal, kReferenceClearance);
    if (*reference > 0.0) return sc;
  }
}

// Moving scenes: crates crossing between start and goal, as a robot's motion capture would estimate them. The
// planner keeps its new steps clear of where they may be over the node's motion horizon.
constexpr double kMotionHorizon = 2.0;  // s, planner_node's ~motion_horizon default

struct MovingScene {
  Scenario scene;  ///< open floor, start and goal; the crates are not in its map
  std::shared_ptr<MovingObstacles> crates;
  std::shared_ptr<MovingObstacles> truth;  ///< the same crates where they really are: no uncertainty, no allowance
  std::vector<double> speeds;              ///< m/s, of each crate
};

/// Moving scene `index` of the seeded generator: the goal 5 m ahead (up to 1 m aside), 1 to 3 crates of 0.5 x 0.6 x
/// 0.7 m starting 1 to 2.5 m beside the way between 1.2 and 3.8 m along it, crossing it at 0.5 to 1.5 m/s (within
/// 0.3 rad of square to it). Their estimates are exact, with the estimator's noise floor as uncertainty.
MovingScene randomMoving(int index, uint32_t seed) {
  std::mt19937 rng(seed * 200003u + static_cast<uint32_t>(index));
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  MovingScene m;
  m.scene.name = "moving_" + std::to_string(index);
  m.scene.start = Pose2D(0.0, 0.0, 0.0);
  m.scene.goal = Pose2D(5.0, u(-1.0, 1.0), 0.0);
  const ObstacleMotionParameters noise;
  std::vector<MovingObstacle> crates(1 + static_cast<size_t>(u(0.0, 3.0)));
  for (size_t i = 0; i < crates.size(); ++i) {
    MovingObstacle& o = crates[i];
    o.id = "crate_" + std::to_string(i);
    o.half_extents = Eigen::Vector3d(0.25, 0.3, 0.35);
    const double side = u(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    const double speed = u(0.5, 1.5), heading = -side * M_PI_2 + u(-0.3, 0.3);
    o.motion.position = Eigen::Vector3d(u(1.2, 3.8), side * u(1.0, 2.5), 0.35);
    o.motion.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
    o.motion.velocity = Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    o.motion.position_sigma = noise.position_noise;
    o.motion.velocity_sigma = noise.position_noise / noise.window;
    o.motion.prediction_acceleration = noise.prediction_acceleration;
    o.motion.still = false;
    o.motion.samples = noise.min_moving_samples;
    m.speeds.push_back(speed);
  }
  std::vector<MovingObstacle> exact = crates;
  for (MovingObstacle& o : exact) {
    o.motion.position_sigma = o.motion.velocity_sigma = o.motion.prediction_acceleration = 0.0;
  }
  m.crates = std::make_shared<MovingObstacles>();
  m.crates->set(std::move(crates));
  m.truth = std::make_shared<MovingObstacles>(0.0);
  m.truth->set(std::move(exact));
  return m;
}

/// The steps of `steps` (from the request's stance) that fail checkStepAt at their lift-off along `walk` (the gait's
/// trajectory of them from t = 0).
int timedFailures(const StepChecker& checker, const PlanRequest& req, const std::vector<PlannedStep>& steps,
                  const LowerBodyTrajectory& walk) {
  Footstep last[2] = {req.left, req.right};
  int previous = -1, failures = 0;
  for (size_t j = 0; j < steps.size() && j < walk.timing.size(); ++j) {
    const Footstep& f = steps[j].foot;
    const Footstep& support = last[static_cast<int>(otherSide(f.side))];
    const int prev = previous >= 0 ? previous : checker.stanceAction(support, last[static_cast<int>(f.side)]);
    const double lift_off = static_cast<double>(walk.timing[j].swing_begin) * walk.dt;
    failures += !checker.checkStepAt(support, prev, steps[j].action, lift_off).valid();
    last[static_cast<int>(f.side)] = f;
    previous = steps[j].action;
  }
  return failures;
}

/// {"phase": median ms, ...} over the runs, plus "total".
std::string phaseJson(const std::vector<PhaseSeconds>& runs) {
  std::ostringstream o;
  o << "{";
  std::vector<double> total;
  for (const PhaseSeconds& r : runs) {
    double t = 0.0;
    for (double v : r) t += v;
    total.push_back(1e3 * t);
  }
  for (int p = 0; p < kPlannerPhaseCount; ++p) {
    std::vector<double> v;
    for (const PhaseSeconds& r : runs) v.push_back(1e3 * r[static_cast<size_t>(p)]);
    o << "\"" << toString(static_cast<PlannerPhase>(p)) << "\": " << fmt("%.2f", percentile(v, 0.5)) << ", ";
  }
  o << "\"total\": " << fmt("%.2f", percentile(total, 0.5)) << "}";
  return o.str();
}

/// The options every robot's runs share.
struct BenchOptions {
  std::string scenes_dir = std::string(REPLAN_DESCRIPTION_DIR) + "/../../../tests/scenarios";
  int seeds = 20, baseline_seeds = 5, replanning = 1, random_scenes = 50, random_seed = 1, replan_guided = 1;
  int suite = 1, moving_scenes = 20, moving_seeds = 5;
  double improve = PlannerParameters().improvement_time;
  double budget = 1.0;
  std::vector<std::string> methods;
};

/// By "suite" or "random" and method: every run's outcome, for the summary.
struct Summary {
  int runs = 0, solved = 0;
  std::vector<double> first_ms, ms, ratio, cpu_ms, lengths;
};
using Summaries = std::map<std::string, std::map<std::string, Summary>>;

/// One robot's runs of the scenes: by scene (in the scene list's order) and method, and summed up by kind of scene.
struct RobotRuns {
  std::string robot;
  PlanningSetup setup;
  std::vector<std::map<std::string, MethodStats>> scenes;
  Summaries summary;
};

/// The robots of `--robots`: comma-separated names, or `all` for every config in replan_description/config.
std::vector<std::string> robotList(const std::string& arg) {
  std::vector<std::string> robots;
  if (arg == "all") {
    for (const auto& e : std::filesystem::directory_iterator(std::string(REPLAN_DESCRIPTION_DIR) + "/config"))
      if (e.path().extension() == ".yaml") robots.push_back(e.path().stem());
    std::sort(robots.begin(), robots.end());
    return robots;
  }
  std::stringstream ss(arg);
  for (std::string r; std::getline(ss, r, ',');)
    if (!r.empty()) robots.push_back(r);
  return robots;
}

/// The robot's figures that bound which scenes it can pass, as JSON fields and a Markdown line: its sole, its action
/// set's longest regular step and crossing lead, the gap a lead leaves between the soles (a bar and the map cells it
/// fills must fit in it, with the volumes' margins), and the highest swing apex.
std::string robotFacts(const RobotRuns& rr, std::ostringstream* md) {
  const ActionSet& set = rr.setup.volumes->actions();
  const RobotConfig& c = rr.setup.robot->config;
  double regular = 0.0, lead = -1.0, apex = 0.0;  // lead -1: no crossing lead in the set
  int leads = 0;
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    apex = std::max(apex, set.action(a).apex_height);
    if (set.kind(a) == ActionKind::kRegular) regular = std::max(regular, set.action(a).landing.x);
    if (set.kind(a) != ActionKind::kCrossingLead) continue;
    ++leads;
    lead = std::max(lead, set.action(a).landing.x);
  }
  const double gap = leads ? lead - c.sole_length : -1.0;
  *md << "- " << rr.robot << ": " << set.size() << " actions, sole " << fmt("%.3f", c.sole_length) << " m, feet "
      << fmt("%.3f", c.feet_separation) << " m apart, longest regular step " << fmt("%.3f", regular) << " m, "
      << (leads ? "longest crossing lead " + fmt("%.3f", lead) + " m (gap between the soles " + fmt("%.3f", gap) + " m)"
                : std::string("no crossing actions"))
      << ", highest apex " << fmt("%.3f", apex) << " m\n";
  std::ostringstream json;
  json << "\"actions\": " << set.size() << ", \"sole_length_m\": " << c.sole_length
       << ", \"feet_separation_m\": " << c.feet_separation << ", \"longest_regular_step_m\": " << regular
       << ", \"crossing_leads\": " << leads << ", \"longest_crossing_lead_m\": " << lead
       << ", \"lead_sole_gap_m\": " << gap << ", \"highest_apex_m\": " << apex;
  return json.str();
}

/// Method `m`'s runs on one scene (its seeds), summed into `sum`; the first plan walked by the robot's gait and held
/// to the exact 1 ms check of its link geometry.
MethodStats benchMethod(const PlanningSetup& setup, const ScenarioWorld& w, const PlanRequest& req,
                        const std::shared_ptr<EnvironmentStepChecker>& exact,
                        const std::shared_ptr<StepChecker>& checker, const std::string& m, const BenchOptions& o,
                        const std::string& scene, double reference, Summary* sum) {
  MethodStats st;
  const int n = m == "rrt" ? o.seeds : (m == "astar" ? 1 : o.baseline_seeds);
  for (int seed = 1; seed <= n; ++seed) {
    PlanResult r;
    if (m == "astar") {
      AstarParameters ap;
      ap.time_budget = o.budget;
      r = AstarFootstepPlanner(checker, ap).plan(req);
    } else {
      PlannerParameters pp;
      pp.time_budget = o.budget;
      pp.improvement_time = m == "rrt" || m == "unguided" ? o.improve : 0.0;
      pp.seed = static_cast<uint32_t>(seed);
      pp.guided = m != "unguided";
      r = FootstepPlanner(checker, pp).plan(req);
    }
    ++st.runs;
    ++sum->runs;
    if (getenv("BENCH_VERBOSE")) {
      std::fprintf(stderr, "%s %s seed %d: %s, %.1f ms, %ld iterations, %ld checks, tree %zu, dead ends %ld\n",
                   scene.c_str(), m.c_str(), seed, toString(r.status), r.planning_time_ms,
                   static_cast<long>(r.iterations), static_cast<long>(r.step_checks), r.tree_size,
                   static_cast<long>(r.dead_ends));
    }
    if (r.status != PlanStatus::kSolved) {
      if (st.first_failure.empty()) st.first_failure = toString(r.status);
      continue;
    }
    ++st.solved;
    ++sum->solved;
    sum->first_ms.push_back(r.first_solution_ms);
    sum->ms.push_back(r.planning_time_ms);
    sum->lengths.push_back(r.path_length);
    double cpu = 0.0;
    for (double v : r.phase_cpu_s) cpu += 1e3 * v;
    sum->cpu_ms.push_back(cpu);
    if (reference > 0.0) sum->ratio.push_back(r.path_length / reference);
    st.phases.push_back(r.phase_cpu_s);
    st.first_ms.push_back(r.first_solution_ms);
    st.lengths.push_back(r.path_length);
    st.times_ms.push_back(r.planning_time_ms);
    st.steps.push_back(static_cast<double>(r.steps.size()));
    if (st.verified < 1) {  // the exact 1 ms check of the real motion, on the first plan
      PlanVerification v;
      verifySteps(*exact, req, r.steps, &v);
      verifyMotion(*setup.generator, setup.bodies, *w.map, req, r.steps, 0.001, &v);
      ++st.verified;
      if (!v.motion_checked || !v.motion_free) ++st.verified_colliding;
      if (!v.motion_checked)
        st.first_failure = "gait: " + v.gait_error;
      else if (!v.motion_free)
        st.first_failure = "collides at t=" + fmt("%.2f", v.motion_hit_t) + " s (" + v.motion_hit_body + ")";
    }
  }
  return st;
}

/// Every method of `o` on scene `sc` with robot `rr`'s setup: its JSON object and Markdown rows, and its stats kept in
/// `rr` for the side-by-side comparison.
bool benchScene(const Scenario& sc, double reference, const BenchOptions& o, RobotRuns* rr, std::ostringstream* json,
                std::ostringstream* md, std::string* error) {
  const PlanningSetup& setup = rr->setup;
  ScenarioWorld w;
  if (buildScenarioWorld(sc, 0.0, OccupancyMapParameters(), 1.0, &w, error) != MapStatus::kOk) {
    *error = sc.name + ": " + *error;
    return false;
  }
  std::shared_ptr<const ActionSet> actions(setup.volumes, &setup.volumes->actions());
  auto exact = std::make_shared<EnvironmentStepChecker>(setup.volumes, w.map, w.zones, setup.robot->config, w.floor);
  std::map<std::string, std::shared_ptr<StepChecker>> checkers = {
      {"rrt", exact},
      {"unguided", exact},
      {"footprint", std::make_shared<FootprintStepChecker>(actions, w.map, w.zones, setup.robot->config, w.floor)},
      {"legbox", std::make_shared<LegBoxStepChecker>(actions, w.map, w.zones, setup.robot->config, w.floor)},
      {"astar", exact}};
  PlanRequest req;
  stanceAround(sc.start, setup.robot->config.feet_separation, &req.left, &req.right);
  req.goal = sc.goal;
  req.tolerance_xy = sc.goal_tolerance_xy;
  req.tolerance_yaw = sc.goal_tolerance_yaw;
  *json << "{\"scene\": \"" << sc.name << "\", \"methods\": {";
  rr->scenes.emplace_back();
  for (size_t mi = 0; mi < o.methods.size(); ++mi) {
    const std::string& m = o.methods[mi];
    Summary* sum = &rr->summary[reference > 0.0 ? "random" : "suite"][m];
    const MethodStats st = benchMethod(setup, w, req, exact, checkers[m], m, o, sc.name, reference, sum);
    rr->scenes.back()[m] = st;
    const double rate = st.runs ? double(st.solved) / st.runs : 0.0;
    *json << (mi ? ", " : "") << "\"" << m << "\": {\"runs\": " << st.runs << ", \"solved\": " << st.solved
          << ", \"success_rate\": " << rate << ", \"median_ms\": " << percentile(st.times_ms, 0.5)
          << ", \"p95_ms\": " << percentile(st.times_ms, 0.95) << ", \"median_steps\": " << percentile(st.steps, 0.5)
          << ", \"median_first_ms\": " << percentile(st.first_ms, 0.5)
          << ", \"median_length_m\": " << percentile(st.lengths, 0.5) << ", \"reference_m\": " << reference
          << ", \"phase_cpu_ms_median\": " << phaseJson(st.phases) << ", \"exact_checked\": " << st.verified
          << ", \"exact_colliding\": " << st.verified_colliding << ", \"note\": \"" << st.first_failure << "\"}";
    *md << "| " << rr->robot << " | " << sc.name << " | " << m << " | " << st.solved << "/" << st.runs << " | "
        << (st.solved ? fmt("%.0f", percentile(st.times_ms, 0.5)) : "-") << " | "
        << (st.solved ? fmt("%.0f", percentile(st.times_ms, 0.95)) : "-") << " | "
        << (st.solved ? fmt("%.0f", percentile(st.steps, 0.5)) : "-") << " | " << st.verified_colliding << "/"
        << st.verified << (st.first_failure.empty() ? "" : " " + st.first_failure) << " |\n";
    std::fprintf(stderr, "%s %s %s: %d/%d solved, median %.0f ms %s\n", rr->robot.c_str(), sc.name.c_str(), m.c_str(),
                 st.solved, st.runs, percentile(st.times_ms, 0.5), st.first_failure.c_str());
  }
  *json << "}}";
  return true;
}

/// The summary of one robot's runs, by kind of scene and method.
std::string summaryJson(const Summaries& summary) {
  std::ostringstream json;
  json << "{";
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    json << (it == summary.begin() ? "" : ", ") << "\"" << it->first << "\": {";
    for (auto jt = it->second.begin(); jt != it->second.end(); ++jt) {
      const Summary& v = jt->second;
      json << (jt == it->second.begin() ? "" : ", ") << "\"" << jt->first << "\": {\"runs\": " << v.runs
           << ", \"solved\": " << v.solved << ", \"success_rate\": " << (v.runs ? double(v.solved) / v.runs : 0.0)
           << ", \"median_first_ms\": " << percentile(v.first_ms, 0.5)
           << ", \"p95_first_ms\": " << percentile(v.first_ms, 0.95) << ", \"median_ms\": " << percentile(v.ms, 0.5)
           << ", \"median_cpu_ms\": " << percentile(v.cpu_ms, 0.5)
           << ", \"median_length_m\": " << percentile(v.lengths, 0.5)
           << ", \"median_length_ratio\": " << percentile(v.ratio, 0.5)
           << ", \"max_length_ratio\": " << percentile(v.ratio, 1.0) << "}";
    }
    json << "}";
  }
  json << "}";
  return json.str();
}

/// One robot's figures in a side-by-side cell: success, first-solution time p50 / p95, median path length; or the
/// planner's status (and the exact check's finding) of its first failed run.
std::string sideCell(int solved, int runs, const std::vector<double>& first_ms, const std::vector<double>& lengths,
                     const std::string& note) {
  std::string cell = std::to_string(solved) + "/" + std::to_string(runs) + " | ";
  cell += solved ? fmt("%.1f", percentile(first_ms, 0.5)) + " / " + fmt("%.1f", percentile(first_ms, 0.95)) : "-";
  cell += " | " + (solved ? fmt("%.2f", percentile(lengths, 0.5)) : std::string("-"));
  return cell + (note.empty() ? "" : " (" + note + ")") + " |";
}

/// The robots side by side: per scene and method, and over the suite and the random scenes, each robot's success,
/// first-solution time and path length, and its success (points) and median first-solution time (ratio) against the
/// first robot's.
void sideBySide(const std::vector<RobotRuns>& runs, const std::vector<Scenario>& scenes,
                const std::vector<double>& references, const BenchOptions& o, std::ostringstream* json,
                std::ostringstream* md) {
  *md << "\nSide by side: successes/runs | first solution ms p50 / p95 | median path m (first failure)\n\n| scene | "
         "method |";
  std::string rule = "|---|---|";
  for (const RobotRuns& rr : runs) {
    *md << " " << rr.robot << " | " << rr.robot << " first ms | " << rr.robot << " path m |";
    rule += "---|---|---|";
  }
  *md << "\n" << rule << "\n";
  *json << ", \"side_by_side\": {\"robots\": [";
  for (size_t ri = 0; ri < runs.size(); ++ri) *json << (ri ? ", " : "") << "\"" << runs[ri].robot << "\"";
  *json << "], \"scenes\": [";
  for (size_t si = 0; si < scenes.size(); ++si) {
    *json << (si ? ", " : "") << "{\"scene\": \"" << scenes[si].name << "\", \"reference_m\": " << references[si];
    for (const std::string& m : o.methods) {
      *md << "| " << scenes[si].name << " | " << m << " |";
      *json << ", \"" << m << "\": {";
      for (size_t ri = 0; ri < runs.size(); ++ri) {
        const MethodStats& st = runs[ri].scenes[si].at(m);
        *md << " " << sideCell(st.solved, st.runs, st.first_ms, st.lengths, st.first_failure);
        *json << (ri ? ", " : "") << "\"" << runs[ri].robot << "\": {\"solved\": " << st.solved
              << ", \"runs\": " << st.runs << ", \"median_first_ms\": " << percentile(st.first_ms, 0.5)
              << ", \"p95_first_ms\": " << percentile(st.first_ms, 0.95)
              << ", \"median_length_m\": " << percentile(st.lengths, 0.5) << ", \"note\": \"" << st.first_failure
              << "\"}";
      }
      *md << "\n";
      *json << "}";
    }
    *json << "}";
  }
  *json << "], \"summary\": {";
  bool first_kind = true;
  for (const char* kind : {"suite", "random"}) {
    if (!runs.front().summary.count(kind)) continue;
    *json << (first_kind ? "" : ", ") << "\"" << kind << "\": {";
    first_kind = false;
    for (size_t mi = 0; mi < o.methods.size(); ++mi) {
      const std::string& m = o.methods[mi];
      *md << "| **" << kind << "** | " << m << " |";
      *json << (mi ? ", " : "") << "\"" << m << "\": {";
      const Summary& base = runs.front().summary.at(kind).at(m);
      for (size_t ri = 0; ri < runs.size(); ++ri) {
        const Summary& s = runs[ri].summary.at(kind).at(m);
        const double rate = s.runs ? double(s.solved) / s.runs : 0.0;
        const double base_rate = base.runs ? double(base.solved) / base.runs : 0.0;
        const double first = percentile(s.first_ms, 0.5), base_first = percentile(base.first_ms, 0.5);
        const std::string ratio = s.ratio.empty() ? "" : "length/2D " + fmt("%.2f", percentile(s.ratio, 0.5));
        *md << " " << sideCell(s.solved, s.runs, s.first_ms, s.lengths, ratio);
        *json << (ri ? ", " : "") << "\"" << runs[ri].robot << "\": {\"solved\": " << s.solved
              << ", \"runs\": " << s.runs << ", \"success_rate\": " << rate << ", \"median_first_ms\": " << first
              << ", \"p95_first_ms\": " << percentile(s.first_ms, 0.95)
              << ", \"median_length_m\": " << percentile(s.lengths, 0.5)
              << ", \"median_length_ratio\": " << percentile(s.ratio, 0.5)
              << ", \"success_points_vs_first\": " << 100.0 * (rate - base_rate)
              << ", \"median_first_ms_ratio_vs_first\": "
              << (base_first > 0.0 && first >= 0.0 ? first / base_first : -1.0) << "}";
      }
      *md << "\n";
      *json << "}";
    }
    *json << "}";
  }
  *json << "}}";
}

/// Moving scenes: the RRT with the crates checked in space and time; its first plans checked at their times against
/// where the crates really are.
bool benchMoving(const PlanningSetup& setup, const std::string& robot, const BenchOptions& o,
                 std::ostringstream* json_out, std::ostringstream* md_out, std::string* error_out) {
  std::ostringstream& json = *json_out;
  std::ostringstream& md = *md_out;
  std::string& error = *error_out;
  const int moving_scenes = o.moving_scenes, moving_seeds = o.moving_seeds, random_seed = o.random_seed;
  const double budget = o.budget, improve = o.improve;

  int runs = 0, solved = 0, truth_checked = 0, truth_free = 0;
  std::vector<double> first_ms, ms;
  json << ", \"moving\": {\"robot\": \"" << robot << "\", \"motion_horizon_s\": " << kMotionHorizon
       << ", \"seeds\": " << moving_seeds << ", \"scenes\": [";
  for (int i = 0; i < moving_scenes; ++i) {
    const MovingScene m = randomMoving(i, static_cast<uint32_t>(random_seed));
    ScenarioWorld w;
    // 4 m of floor beside the way: room to walk round the end of a crate's lane.
    if (buildScenarioWorld(m.scene, 0.0, OccupancyMapParameters(), 4.0, &w, &error) != MapStatus::kOk) {
      std::fprintf(stderr, "%s: %s\n", m.scene.name.c_str(), error.c_str());
      return false;
    }
    auto checker =
        std::make_shared<EnvironmentStepChecker>(setup.volumes, w.map, w.zones, setup.robot->config, w.floor);
    checker->setMovingObstacles(m.crates, 0.0, kMotionHorizon);
    EnvironmentStepChecker truth(setup.volumes, w.map, w.zones, setup.robot->config, w.floor);
    truth.setMovingObstacles(m.truth, 0.0, kMotionHorizon);
    PlanRequest req;
    stanceAround(m.scene.start, setup.robot->config.feet_separation, &req.left, &req.right);
    req.goal = m.scene.goal;
    req.tolerance_xy = m.scene.goal_tolerance_xy;
    req.tolerance_yaw = m.scene.goal_tolerance_yaw;
    int scene_solved = 0, failing_steps = -1;
    std::vector<double> scene_first;
    std::string failure;  // the first failed run's status
    for (int seed = 1; seed <= moving_seeds; ++seed) {
      PlannerParameters pp;
      pp.time_budget = budget;
      pp.improvement_time = improve;
      pp.seed = static_cast<uint32_t>(seed);
      const PlanResult r = FootstepPlanner(checker, pp).plan(req);
      ++runs;
      if (r.status != PlanStatus::kSolved) {
        if (failure.empty()) failure = toString(r.status);
        continue;
      }
      ++solved;
      ++scene_solved;
      first_ms.push_back(r.first_solution_ms);
      scene_first.push_back(r.first_solution_ms);
      ms.push_back(r.planning_time_ms);
      if (failing_steps >= 0) continue;
      // The first plan, walked by the gait from t = 0: every step at its own time where the crates really are.
      PlanVerification v;
      LowerBodyTrajectory walk;
      verifyMotion(*setup.generator, setup.bodies, *w.map, req, r.steps, 0.001, &v, &walk);
      if (!v.motion_checked) continue;
      failing_steps = timedFailures(truth, req, r.steps, walk);
      ++truth_checked;
      truth_free += failing_steps == 0;
    }
    json << (i ? ", " : "") << "{\"scene\": \"" << m.scene.name << "\", \"crates\": " << m.speeds.size()
         << ", \"max_speed\": " << fmt("%.2f", *std::max_element(m.speeds.begin(), m.speeds.end()))
         << ", \"solved\": " << scene_solved << ", \"median_first_ms\": " << percentile(scene_first, 0.5)
         << ", \"steps_meeting_a_crate\": " << failing_steps << ", \"note\": \"" << failure << "\"}";
    std::fprintf(stderr, "%s (%zu crates): %d/%d solved, median first %.0f ms, steps meeting a crate %d %s\n",
                 m.scene.name.c_str(), m.speeds.size(), scene_solved, moving_seeds, percentile(scene_first, 0.5),
                 failing_steps, failure.c_str());
  }
  json << "], \"runs\": " << runs << ", \"solved\": " << solved
       << ", \"success_rate\": " << (runs ? double(solved) / runs : 0.0)
       << ", \"median_first_ms\": " << percentile(first_ms, 0.5) << ", \"p95_first_ms\": " << percentile(first_ms, 0.95)
       << ", \"median_ms\": " << percentile(ms, 0.5) << ", \"first_plans_checked\": " << truth_checked
       << ", \"first_plans_clear_of_the_crates\": " << truth_free << "}";
  if (moving_scenes > 0)
    md << "\nMoving scenes (" << robot << ", " << moving_scenes << ", crates crossing at 0.5 to 1.5 m/s): " << solved
       << "/" << runs << " solved, first solution p50 " << fmt("%.0f", percentile(first_ms, 0.5)) << " ms, p95 "
       << fmt("%.0f", percentile(first_ms, 0.95))
       << " ms; first plans clear of the crates where they are at each step's "
       << "time " << truth_free << "/" << truth_checked << "\n";
  return true;
}

/// The replanning trials' outcomes.
struct ReplanTally {
  std::vector<double> latency, planning, splicing, cpu, walk_on;
  int emitted = 0, stops = 0, trials = 0, searched_on = 0, halted = 0;
  std::map<std::string, int> changes;  // the reactions' graded changes (ReplanOutcome::change)
};

/// Replanning trial `trial` on the open floor of `sc`: walk to the swing of a step, drop a block on the landing of the
/// 5th uncommitted step, time update().
void replanTrial(const PlanningSetup& setup, const Scenario& sc, const BenchOptions& opt, int trial,
                 ReplanTally* tally) {
  auto& [latency, planning, splicing, cpu, walk_on, emitted, stops, trials, searched_on, halted, changes] = *tally;
  std::string error;
  const double budget = opt.budget;
  const int replan_guided = opt.replan_guided;
  ScenarioWorld w;
  buildScenarioWorld(sc, 0.0, OccupancyMapParameters(), 1.0, &w, &error);
  auto checker = std::make_shared<EnvironmentStepChecker>(setup.volumes, w.map, w.zones, setup.robot->config, w.floor);
  PlannerParameters pp;
  pp.time_budget = budget;
  pp.improvement_time = 0.0;
  pp.seed = static_cast<uint32_t>(trial + 1);
  pp.guided = replan_guided != 0;
  ReplannerParameters rp;
  rp.improvement_budget = 0.0;
  Replanner rep(checker, setup.generator, pp, rp);
  Footstep l, r;
  stanceAround(sc.start, setup.robot->config.feet_separation, &l, &r);
  rep.setStance(l, r);
  rep.setGoal(sc.goal, sc.goal_tolerance_xy, sc.goal_tolerance_yaw);
  if (!rep.update(0, "").emitted) return;
  // Walk to the swing of step 2..9, ticking every 0.2 s like the node (the gait horizon is spliced on).
  const int step = 2 + trial % 8;
  int64_t k = 0;
  bool reached = false;
  while (!reached && k < 200 * 60) {
    rep.update(k, "periodic");
    const LowerBodyTrajectory& t = rep.trajectory();
    if (step < static_cast<int>(t.timing.size()) && k >= t.timing[static_cast<size_t>(step)].swing_begin) {
      k = t.timing[static_cast<size_t>(step)].swing_begin + 20;
      reached = true;
    } else {
      k += 40;
    }
  }
  const int u = rep.firstUncommitted(k);
  if (!reached || u + 4 >= rep.plannedStepCount()) return;
  // The landing of the 5th uncommitted step: clear of the committed stance even with short steps.
  const Footstep target = rep.plannedStep(u + 4).foot;
  w.map->setObstacle("block", ObstacleShape::box(0.15, 0.15, 0.3),
                     ObstaclePose::fromXyzRpy(target.pose.x, target.pose.y, 0.15, 0, 0, 0));
  timespec c0, c1;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const ReplanOutcome o = rep.update(k, "obstacle moved");
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  cpu.push_back(1e3 * (c1.tv_sec - c0.tv_sec) + 1e-6 * (c1.tv_nsec - c0.tv_nsec));
  if (getenv("BENCH_VERBOSE")) {
    std::fprintf(stderr,
                 "trial %d u %d: %.1f ms (cpu %.1f), planning %.1f ms, %ld iterations, %ld checks, "
                 "splice %.1f ms, stop %d %s\n",
                 trial, u, o.total_ms, cpu.back(), o.planning_ms, static_cast<long>(o.plan_iterations),
                 static_cast<long>(o.plan_step_checks), o.splice_ms, o.stop, o.message.c_str());
    std::fprintf(stderr, "  block at (%.3f, %.3f), plan steps %d, budget %.0f ms, reason %s\n", target.pose.x,
                 target.pose.y, rep.plannedStepCount(), o.budget_ms, o.reason.c_str());
  }
  ++trials;
  ++changes[toString(o.change)];
  if (o.emitted) {
    ++emitted;
    stops += o.stop;
    latency.push_back(o.total_ms);
    planning.push_back(o.planning_ms);
    splicing.push_back(o.splice_ms);
  }
  // Time to a trajectory that walks on past the block: the reaction's, or the reaction's and that of the search
  // that goes on right after its stop (as the node calls it, the controller's clock having moved on meanwhile).
  double walk_on_ms = o.emitted && !o.stop ? o.total_ms : -1.0;
  if (o.search_pending) {
    ++searched_on;
    const int64_t k_next = k + static_cast<int64_t>(std::ceil(o.total_ms / 5.0));
    const ReplanOutcome c = rep.update(k_next, "search pending");
    if (c.emitted && !c.stop) walk_on_ms = o.total_ms + c.total_ms;
    if (getenv("BENCH_VERBOSE")) {
      std::fprintf(stderr, "  searched on: %.1f ms, planning %.1f ms, emitted %d stop %d %s\n", c.total_ms,
                   c.planning_ms, c.emitted, c.stop, c.message.c_str());
    }
  }
  if (walk_on_ms >= 0.0)
    walk_on.push_back(walk_on_ms);
  else
    ++halted;
}

/// Replanning latency: walk open floor, drop a block on the landing of the 5th uncommitted step.
void benchReplanning(const PlanningSetup& setup, const std::string& robot, const BenchOptions& opt,
                     std::ostringstream* json_out, std::ostringstream* md_out) {
  std::ostringstream& json = *json_out;
  std::ostringstream& md = *md_out;
  Scenario sc;
  std::string error;
  ReplanTally t;
  if (opt.replanning && loadScenario(opt.scenes_dir + "/open_floor_4m.yaml", &sc, &error) == ScenarioStatus::kOk)
    for (int trial = 0; trial < 20; ++trial) replanTrial(setup, sc, opt, trial, &t);
  const auto& [latency, planning, splicing, cpu, walk_on, emitted, stops, trials, searched_on, halted, changes] = t;
  json << ", \"replanning\": {\"robot\": \"" << robot << "\", \"trials\": " << trials << ", \"emitted\": " << emitted
       << ", \"stops\": " << stops << ", \"latency_ms_p50\": " << percentile(latency, 0.5)
       << ", \"latency_ms_p95\": " << percentile(latency, 0.95) << ", \"latency_ms_max\": " << percentile(latency, 1.0)
       << ", \"cpu_ms_p50\": " << percentile(cpu, 0.5) << ", \"cpu_ms_p95\": " << percentile(cpu, 0.95)
       << ", \"planning_ms_p50\": " << percentile(planning, 0.5)
       << ", \"planning_ms_p95\": " << percentile(planning, 0.95)
       << ", \"splice_ms_p50\": " << percentile(splicing, 0.5) << ", \"splice_ms_p95\": " << percentile(splicing, 0.95)
       << ", \"searched_on\": " << searched_on << ", \"walk_on\": " << walk_on.size() << ", \"halted\": " << halted
       << ", \"walk_on_ms_p50\": " << percentile(walk_on, 0.5) << ", \"walk_on_ms_p95\": " << percentile(walk_on, 0.95)
       << ", \"changes\": {";
  for (auto it = changes.begin(); it != changes.end(); ++it)
    json << (it == changes.begin() ? "" : ", ") << "\"" << it->first << "\": " << it->second;
  json << "}}";
  if (opt.replanning)
    md << "\nReplanning (" << robot
       << ", open_floor_4m, a block dropped on the 5th uncommitted step mid-walk, update() timed): " << trials
       << " trials, " << emitted << " trajectories emitted (" << stops << " stops), latency p50 "
       << fmt("%.1f", percentile(latency, 0.5)) << " ms, p95 " << fmt("%.1f", percentile(latency, 0.95)) << " ms, max "
       << fmt("%.1f", percentile(latency, 1.0)) << " ms; CPU time of update() p50 " << fmt("%.1f", percentile(cpu, 0.5))
       << " / p95 " << fmt("%.1f", percentile(cpu, 0.95)) << " ms (planning p50 "
       << fmt("%.1f", percentile(planning, 0.5)) << " / p95 " << fmt("%.1f", percentile(planning, 0.95))
       << " ms, gait splice p50 " << fmt("%.1f", percentile(splicing, 0.5)) << " / p95 "
       << fmt("%.1f", percentile(splicing, 0.95)) << " ms); " << searched_on
       << " searched on after a stop; a walk-on trajectory in " << walk_on.size() << " trials (p50 "
       << fmt("%.1f", percentile(walk_on, 0.5)) << " ms, p95 " << fmt("%.1f", percentile(walk_on, 0.95))
       << " ms from the update), none in " << halted << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions o;
  std::string json_path, md_path, only, methods_arg = "rrt,footprint,legbox,astar", robots_arg = "hrp2c";
  CommandLine cl("bench_planner", "Plans every scene of the suite with several seeds and methods; prints JSON.");
  cl.option("--scenes", &o.scenes_dir, "DIR", "scenario folder")
      .option("--seeds", &o.seeds, "N", "seeds per scene")
      .option("--baseline-seeds", &o.baseline_seeds, "N", "seeds per scene for the baselines")
      .option("--budget", &o.budget, "S", "planning time limit in s")
      .option("--json", &json_path, "OUT", "JSON result file")
      .option("--markdown", &md_path, "OUT", "Markdown table file")
      .option("--random", &o.random_scenes, "N", "random clutter scenes after the suite's")
      .option("--random-seed", &o.random_seed, "N", "seed of the random scenes")
      .option("--improve", &o.improve, "S", "the RRT's improvement time after its first plan")
      .option("--replanning", &o.replanning, "0|1", "the replanning-latency trials (the first robot)")
      .option("--replan-guided", &o.replan_guided, "0|1", "the replanning trials with the cost-to-go field")
      .option("--suite", &o.suite, "0|1", "the scene suite's scenes")
      .option("--moving", &o.moving_scenes, "N",
              "random scenes with crates crossing the way (the RRT, the first robot)")
      .option("--moving-seeds", &o.moving_seeds, "N", "seeds per moving scene")
      .option("--only", &only, "NAME", "only the scene of that name")
      .option("--methods", &methods_arg, "LIST", "comma-separated methods")
      .option("--robots", &robots_arg, "LIST",
              "comma-separated robots of replan_description (or config paths), side by side; all: every config");
  if (const int status = cl.run(argc, argv, 1); status >= 0) return status;
  setMinLogLevel(LogLevel::kWarn);
  std::string error;
  std::vector<RobotRuns> runs;
  for (const std::string& robot : robotList(robots_arg)) {
    runs.emplace_back();
    runs.back().robot = robot;
    if (!loadPlanningSetup(robot, "", &runs.back().setup, &error)) {
      std::fprintf(stderr, "bench_planner: %s: %s\n", robot.c_str(), error.c_str());
      return 1;
    }
  }
  if (runs.empty()) {
    std::fprintf(stderr, "bench_planner: no robot in --robots %s\n", robots_arg.c_str());
    return 1;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(o.scenes_dir)) {
    if (!o.suite) break;
    if (e.path().extension() == ".yaml" && (only.empty() || e.path().stem() == only)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Scenario> scenes;
  std::vector<double> references;  // m, the random scenes' 2D shortest path; -1 for the suite's
  for (const std::string& f : files) {
    Scenario sc;
    if (loadScenario(f, &sc, &error) != ScenarioStatus::kOk) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    scenes.push_back(sc);
    references.push_back(-1.0);
  }
  for (int i = 0; i < o.random_scenes && only.empty(); ++i) {
    double ref = -1.0;
    scenes.push_back(randomClutter(i, o.random_seed, &ref));
    references.push_back(ref);
  }
  std::stringstream ss(methods_arg);
  for (std::string m; std::getline(ss, m, ',');) {
    if (m != "rrt" && m != "unguided" && m != "footprint" && m != "legbox" && m != "astar") {
      std::fprintf(stderr, "unknown method %s\n", m.c_str());
      return 1;
    }
    o.methods.push_back(m);
  }
  std::ostringstream json, md, facts;
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  json << "{\"load_average_1min_at_start\": " << load[0] << ", \"budget_s\": " << o.budget << ", \"seeds\": " << o.seeds
       << ", \"baseline_seeds\": " << o.baseline_seeds << ", \"robots\": [";
  md << "| robot | scene | method | success | median ms | p95 ms | median steps | exact check (colliding/checked) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (size_t ri = 0; ri < runs.size(); ++ri) {
    RobotRuns& rr = runs[ri];
    json << (ri ? ", " : "") << "{\"robot\": \"" << rr.robot << "\", " << robotFacts(rr, &facts) << ", \"scenes\": [";
    for (size_t si = 0; si < scenes.size(); ++si) {
      if (si) json << ", ";
      if (!benchScene(scenes[si], references[si], o, &rr, &json, &md, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
      }
    }
    json << "], \"summary\": " << summaryJson(rr.summary) << "}";
  }
  json << "]";
  md << "\nThe robots (the action sets' bounds on the scenes they can pass):\n\n" << facts.str();
  if (!scenes.empty()) sideBySide(runs, scenes, references, o, &json, &md);
  if (!benchMoving(runs.front().setup, runs.front().robot, o, &json, &md, &error)) return 1;
  benchReplanning(runs.front().setup, runs.front().robot, o, &json, &md);
  json << "}\n";
  std::printf("%s", json.str().c_str());
  if (!json_path.empty()) std::ofstream(json_path) << json.str();
  if (!md_path.empty()) std::ofstream(md_path) << md.str();
  std::fprintf(stderr, "\n%s", md.str().c_str());
  return 0;
}
