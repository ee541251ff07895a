// replan_crossing_check: why a robot does, or does not, step over a bar. Checks every crossing of the robot's action
// set (prep, lead, trail) against a scenario's map from support stances along the straight line from the start
// towards the goal, and counts, per colliding step, the body part and the height of its first colliding piece.
// Prints JSON.
//
//   replan_crossing_check SCENE.yaml [--robot NAME] [--from M] [--to M] [--step M]
//
// The support is the right foot of a stance whose centre lies `from` to `to` m along the line (default: the whole
// line) every `step` m, facing the goal; each lead is tried after each prep that it may follow, each trail after each
// free lead. The swept volumes come from the default cache (precomputed on a miss).
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "replan_core/common/command_line.h"
#include "replan_core/common/json.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/planner/planning_setup.h"
#include "replan_core/planner/scenario_world.h"
#include "replan_core/scenario/scenario.h"

using namespace replan;

namespace {

struct Tally {
  long tried = 0, free = 0;
  std::map<std::string, long> hits;  ///< "link phase z [lo, hi]" of the first colliding piece -> steps
};

void count(const EnvironmentStepChecker& checker, const Footstep& support, int previous, int action, Tally* tally,
           bool* free) {
  ++tally->tried;
  PieceHit hit;
  *free = !checker.collidingPiece(support, previous, action, &hit);
  if (*free) {
    ++tally->free;
    return;
  }
  const double z = hit.pose.translation().z(), h = hit.half_extents.z();
  char key[160];
  std::snprintf(key, sizeof(key), "%s %s z [%.2f, %.2f] m", hit.link.c_str(),
                hit.phase == StepPhase::kUp ? "lift-off" : "landing", z - h, z + h);
  ++tally->hits[key];
}

void print(const char* name, const Tally& t, bool last) {
  std::printf("  \"%s\": {\"tried\": %ld, \"free\": %ld, \"first_colliding_piece\": {", name, t.tried, t.free);
  bool first = true;
  for (const auto& kv : t.hits) {
    std::printf("%s\n    %s: %ld", first ? "" : ",", jsonString(kv.first).c_str(), kv.second);
    first = false;
  }
  std::printf("}}%s\n", last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene, robot_name;
  double from = 0.0, to = -1.0, step = 0.01;
  CommandLine cl("replan_crossing_check",
                 "Which crossing steps pass a scenario's bar, and what stops the rest (JSON).");
  cl.positional("SCENE.yaml", &scene, "the scenario")
      .option("--robot", &robot_name, "NAME", "robot name or config (default: the scenario's)")
      .option("--from", &from, "M", "first support stance along the line to the goal")
      .option("--to", &to, "M", "last support stance (default: at the goal)")
      .option("--step", &step, "M", "between support stances");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  if (!(step > 0.0)) return cl.fail("--step must be > 0");
  std::string error;
  Scenario scenario;
  if (loadScenario(scene, &scenario, &error) != ScenarioStatus::kOk) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  PlanningSetup setup;
  ScenarioWorld world;
  if (!loadPlanningSetup(robot_name.empty() ? scenario.robot : robot_name, "", &setup, &error) ||
      buildScenarioWorld(scenario, 0.0, OccupancyMapParameters(), 1.0, &world, &error) != MapStatus::kOk) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const EnvironmentStepChecker checker(setup.volumes, world.map, world.zones, setup.robot->config, world.floor);
  const ActionSet& set = setup.volumes->actions();
  const double dx = scenario.goal.x - scenario.start.x, dy = scenario.goal.y - scenario.start.y;
  const double length = std::hypot(dx, dy), heading = std::atan2(dy, dx);
  if (to < 0.0) to = length;
  Tally leads, trails;
  for (double d = from; d <= to + 1e-9; d += step) {
    Footstep left, support;  // the right foot supports
    stanceAround(Pose2D(scenario.start.x + d * std::cos(heading), scenario.start.y + d * std::sin(heading), heading),
                 setup.robot->config.feet_separation, &left, &support);
    for (int prep = 0; prep < static_cast<int>(set.size()); ++prep) {
      if (set.action(prep).kind != ActionKind::kCrossingPrep) continue;
      for (int lead = 0; lead < static_cast<int>(set.size()); ++lead) {
        if (set.action(lead).kind != ActionKind::kCrossingLead || !set.canFollow(prep, lead)) continue;
        bool free = false;
        count(checker, support, prep, lead, &leads, &free);
        if (!free) continue;
        const Footstep landed = set.apply(support.pose, support.side, lead);
        for (int trail = 0; trail < static_cast<int>(set.size()); ++trail)
          if (set.action(trail).kind == ActionKind::kCrossingTrail && set.canFollow(lead, trail))
            count(checker, landed, lead, trail, &trails, &free);
      }
    }
  }
  std::printf("{\"robot\": %s, \"scenario\": %s, \"stances_m\": [%.3f, %.3f, %.3f],\n",
              jsonString(setup.robot->config.name).c_str(), jsonString(scenario.name).c_str(), from, to, step);
  print("leads", leads, false);
  print("trails_after_free_leads", trails, true);
  std::printf("}\n");
  return 0;
}
