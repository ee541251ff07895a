// replan_plan: plans a scenario at t = 0 from start to goal and writes the `plan` result JSON of docs/DESIGN.md
// ("Result files").
//
//   replan_plan SCENE.yaml --json OUT [--seed N] [--budget S] [--improve S] [--cache DIR] [--no-motion-check]
//
// Exit status: 0 when a plan was found and is collision-free, 2 when no plan was found, 1 on errors (bad scene,
// bad arguments, or a plan that the exact check says collides).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "replan_core/common/command_line.h"
#include "replan_core/common/json.h"
#include "replan_core/common/logger.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/planner/plan_verification.h"
#include "replan_core/planner/planning_setup.h"
#include "replan_core/planner/scenario_world.h"
#include "replan_core/scenario/scenario.h"

namespace {

constexpr double kFloorMargin = 1.0;  // m around start, goal and obstacles

}  // namespace

int main(int argc, char** argv) {
  using namespace replan;
  std::string scene, json_path, cache;
  PlannerParameters params;
  bool no_motion_check = false;
  CommandLine cl("replan_plan", "Plans a scenario's walk with the footstep planner and writes the result as JSON.");
  cl.positional("SCENE.yaml", &scene, "the scenario")
      .option("--json", &json_path, "OUT", "result file (required)")
      .option("--seed", &params.seed, "N", "RNG seed")
      .option("--budget", &params.time_budget, "S", "planning time limit in s")
      .option("--improve", &params.improvement_time, "S", "time spent improving after the first plan, s")
      .option("--cache", &cache, "DIR", "swept-volume cache folder (default $REPLAN_CACHE_DIR or ~/.cache/replan)")
      .flag("--no-motion-check", &no_motion_check, "skip the 1 ms sampled check of the plan's real motion");
  if (const int status = cl.run(argc, argv, 1); status >= 0) return status;
  if (json_path.empty()) return cl.fail("--json is required", 1);
  const bool motion_check = !no_motion_check;
  std::string error;
  if (!params.validate(&error)) {
    std::fprintf(stderr, "replan_plan: %s\n", error.c_str());
    return 1;
  }
  Scenario scenario;
  if (loadScenario(scene, &scenario, &error) != ScenarioStatus::kOk) {
    std::fprintf(stderr, "replan_plan: %s\n", error.c_str());
    return 1;
  }
  PlanningSetup setup;
  if (!loadPlanningSetup(scenario.robot, cache, &setup, &error)) {
    std::fprintf(stderr, "replan_plan: %s\n", error.c_str());
    return 1;
  }
  ScenarioWorld world;
  if (buildScenarioWorld(scenario, 0.0, OccupancyMapParameters(), kFloorMargin, &world, &error) != MapStatus::kOk) {
    std::fprintf(stderr, "replan_plan: %s: %s\n", scene.c_str(), error.c_str());
    return 1;
  }
  auto checker =
      std::make_shared<EnvironmentStepChecker>(setup.volumes, world.map, world.zones, setup.robot->config, world.floor);
  FootstepPlanner planner(checker, params);
  PlanRequest request;
  stanceAround(scenario.start, setup.robot->config.feet_separation, &request.left, &request.right);
  request.goal = scenario.goal;
  request.tolerance_xy = scenario.goal_tolerance_xy;
  request.tolerance_yaw = scenario.goal_tolerance_yaw;
  const PlanResult result = planner.plan(request);
  const bool solved = result.status == PlanStatus::kSolved;

  PlanVerification verification;
  if (solved) {
    verifySteps(*checker, request, result.steps, &verification);
    if (motion_check) {
      verifyMotion(*setup.generator, setup.bodies, *world.map, request, result.steps, 0.001, &verification);
    }
  }
  const bool collision_free = solved && verification.steps_valid && (!motion_check || verification.motion_free);

  std::ofstream out(json_path);
  if (!out) {
    std::fprintf(stderr, "replan_plan: cannot write %s\n", json_path.c_str());
    return 1;
  }
  char buf[256];
  out << "{\"scenario\": " << jsonString(scenario.name) << ", \"solved\": " << (solved ? "true" : "false");
  std::snprintf(buf, sizeof(buf), ", \"planning_time_ms\": %.2f, \"steps\": %zu, \"path_length_m\": %.3f",
                result.planning_time_ms, result.steps.size(), result.path_length);
  out << buf << ", \"collision_free\": " << (collision_free ? "true" : "false");
  out << ", \"status\": " << jsonString(toString(result.status)) << ", \"message\": " << jsonString(result.message);
  std::snprintf(buf, sizeof(buf),
                ", \"first_solution_ms\": %.2f, \"best_solution_ms\": %.2f, \"iterations\": %lld, \"step_checks\": %lld"
                ", \"solutions\": %d, \"seed\": %u, \"actions\": %d, \"tree_size\": %zu, \"dead_ends\": %lld",
                result.first_solution_ms, result.best_solution_ms, static_cast<long long>(result.iterations),
                static_cast<long long>(result.step_checks), result.solutions, params.seed, checker->actionCount(),
                result.tree_size, static_cast<long long>(result.dead_ends));
  out << buf;
  out << ", \"motion_check\": {\"performed\": " << (verification.motion_checked ? "true" : "false")
      << ", \"period_s\": 0.001, \"collision_free\": " << (verification.motion_free ? "true" : "false");
  if (verification.motion_checked && !verification.motion_free) {
    std::snprintf(buf, sizeof(buf), ", \"first_hit_t\": %.3f", verification.motion_hit_t);
    out << buf << ", \"first_hit_body\": " << jsonString(verification.motion_hit_body);
  }
  if (solved && verification.gait_status != GaitStatus::kOk) {
    out << ", \"gait_error\": " << jsonString(verification.gait_error);
  }
  out << "}";
  std::snprintf(buf, sizeof(buf),
                ", \"start_stance\": [{\"side\": \"left\", \"x\": %.4f, \"y\": %.4f, \"yaw\": %.4f}, {\"side\": "
                "\"right\", \"x\": %.4f, \"y\": %.4f, \"yaw\": %.4f}]",
                request.left.pose.x, request.left.pose.y, request.left.pose.yaw, request.right.pose.x,
                request.right.pose.y, request.right.pose.yaw);
  out << buf << ", \"footsteps\": [";
  for (size_t i = 0; i < result.steps.size(); ++i) {
    const Footstep& f = result.steps[i].foot;
    std::snprintf(buf, sizeof(buf),
                  "%s{\"side\": \"%s\", \"x\": %.4f, \"y\": %.4f, \"yaw\": %.4f, \"apex_height\": %.3f}", i ? ", " : "",
                  sideName(f.side), f.pose.x, f.pose.y, f.pose.yaw, f.apex_height);
    out << buf;
  }
  out << "]}\n";
  out.close();

  std::printf("%s: %s, %zu steps, %.2f m, %.1f ms, collision-free: %s\n", scenario.name.c_str(),
              toString(result.status), result.steps.size(), result.path_length, result.planning_time_ms,
              collision_free ? "yes" : "no");
  if (!solved) return 2;
  return collision_free ? 0 : 1;
}
