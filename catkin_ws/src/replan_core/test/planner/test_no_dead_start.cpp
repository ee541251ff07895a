// No dead start: a robot standing 0.25 to 0.6 m from a crate or a wall with a doorway, at several headings, with the
// planner's own hrp2c swept volumes (the default cache, as the planner loads them). Wherever some step from the stance
// is free under the exact 1 ms check, the robot must get going: at 0.6 m the planner alone finds a plan to the goal
// beyond the obstacle; closer in, where the swept volumes refuse every step from the standing stance although steps
// back, aside and turns pass the exact check (docs/DESIGN.md, "Swept volumes"), escape steps (planner/escape_step.h)
// lead to a stance the planner leaves. Every plan's and escape step's motion must pass the exact check.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/escape_step.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/planner/plan_verification.h"
#include "replan_core/planner/planning_setup.h"

namespace replan {
namespace {

const PlanningSetup& setup(std::string* error) {
  static PlanningSetup s;
  static std::string why;
  static bool loaded = false;
  if (!loaded) {
    loaded = true;
    if (!loadPlanningSetup("hrp2c", "", &s, &why)) s.volumes.reset();
  }
  *error = why;
  return s;
}

enum class Kind { kCrate, kDoorway };

const char* name(Kind k) { return k == Kind::kCrate ? "crate" : "wall with a doorway"; }

/// A scene in the robot's frame (feet centre at the origin, facing +x), turned by `heading` and moved to `at` in the
/// map: the obstacle's face `distance` m ahead of the feet centre, and the goal 1.5 m beyond it.
/// With the planner's checker on that map and the request from the standing stance at the start.
struct Scene {
  std::shared_ptr<OccupancyMap> map = std::make_shared<OccupancyMap>();
  Pose2D frame, start, goal;
  std::shared_ptr<EnvironmentStepChecker> checker;
  PlanRequest request;
  std::string what;

  Scene(const PlanningSetup& s, Kind kind, double distance, double heading) {
    frame = Pose2D(1.0, 1.0, heading);
    start = frame;
    goal = frame.compose(Pose2D(distance + 1.5, 0.0, 0.0));
    switch (kind) {
      case Kind::kCrate:
        put("crate", ObstacleShape::box(0.5, 0.5, 0.5), distance + 0.25, 0.0, 0.25);
        break;
      case Kind::kDoorway:  // a 1.2 m opening centred 0.9 m to the left
        put("wall_right", ObstacleShape::box(0.1, 2.0, 2.0), distance + 0.05, -0.7, 1.0);
        put("wall_left", ObstacleShape::box(0.1, 1.0, 2.0), distance + 0.05, 2.0, 1.0);
        break;
    }
    checker =
        std::make_shared<EnvironmentStepChecker>(s.volumes, map, std::make_shared<FloorZones>(), s.robot->config,
                                                 Eigen::AlignedBox2d(Eigen::Vector2d(-4, -4), Eigen::Vector2d(6, 6)));
    stanceAround(start, s.robot->config.feet_separation, &request.left, &request.right);
    request.goal = goal;
    what = std::string(name(kind)) + " " + std::to_string(distance) + " m ahead, heading " + std::to_string(heading) +
           " rad";
  }
  void put(const std::string& id, const ObstacleShape& shape, double x, double y, double z) {
    const Pose2D p = frame.compose(Pose2D(x, y, 0.0));
    ASSERT_EQ(map->setObstacle(id, shape, ObstaclePose::fromXyzRpy(p.x, p.y, z, 0, 0, p.yaw)), MapStatus::kOk);
  }
};

/// Does some step that leaves the obstacle alone (a step back, a side step to either side, a turn in place either
/// way, with either foot) pass the exact 1 ms check from the start stance? `why` lists what the planner's check says
/// of each such step (the colliding piece's half and link).
bool someStepFreeUnderTheExactCheck(const PlanningSetup& s, const EnvironmentStepChecker& checker, const Scene& scene,
                                    const PlanRequest& request, std::string* why) {
  bool free = false;
  const ActionSet& actions = s.volumes->actions();
  const double sep = s.robot->config.feet_separation;
  const std::vector<Pose2D> rel = {Pose2D(-0.1, sep, 0.0), Pose2D(0.0, sep + 0.08, 0.0), Pose2D(0.0, sep, 0.3),
                                   Pose2D(0.0, sep, -0.3)};
  for (const Footstep& support : {request.right, request.left})
    for (const Pose2D& r : rel) {
      const int a = actions.nearest(r, 0.05);
      if (a < 0) continue;
      const std::vector<PlannedStep> steps = {{checker.landing(support, a), a}};
      PlanVerification v;
      verifyMotion(*s.generator, s.bodies, *scene.map, request, steps, 0.001, &v);
      if (!v.motion_checked || !v.motion_free) continue;
      free = true;
      PieceHit hit;
      const int previous = s.volumes->actions().standingAction(s.robot->config.feet_separation);
      *why += "\n  action " + std::to_string(a) + ": " +
              (checker.collidingPiece(support, previous, a, &hit)
                   ? std::string("refused, ") + toString(hit.phase) + " half, " + hit.link
                   : std::string("free"));
    }
  return free;
}

TEST(NoDeadStart, PlansFromStancesNearACrateOrAWallWithADoorway) {
  std::string error;
  const PlanningSetup& s = setup(&error);
  ASSERT_TRUE(s.volumes) << error;
  PlannerParameters params;
  params.time_budget = 10.0;  // generous: the machine is shared; nothing asserts on time
  params.improvement_time = 0.0;
  params.seed = 1;
  int cases_with_a_free_step = 0, cases = 0;
  const double distance = 0.6;
  for (Kind kind : {Kind::kCrate, Kind::kDoorway})
    for (double heading : {0.0, 2.1, -1.2}) {
      const Scene scene(s, kind, distance, heading);
      const auto& checker = scene.checker;
      const PlanRequest& request = scene.request;
      const std::string& what = scene.what;
      ++cases;
      std::string exact_free;
      if (!someStepFreeUnderTheExactCheck(s, *checker, scene, request, &exact_free)) continue;
      ++cases_with_a_free_step;
      const PlanResult r = FootstepPlanner(checker, params).plan(request);
      EXPECT_EQ(r.status, PlanStatus::kSolved) << what << ": " << r.message << " (tree size " << r.tree_size
                                               << "); steps free under the exact check:" << exact_free;
      if (r.steps.empty()) continue;
      PlanVerification v;
      verifyMotion(*s.generator, s.bodies, *scene.map, request, r.steps, 0.001, &v);
      EXPECT_TRUE(v.motion_checked && v.motion_free)
          << what << ": the plan's motion touches " << v.motion_hit_body << " at " << v.motion_hit_t << " s";
      const Footstep& last = r.steps.back().foot;
      const Footstep& before = r.steps.size() >= 2 ? r.steps[r.steps.size() - 2].foot
                                                   : (last.side == Side::kLeft ? request.right : request.left);
      const Pose2D c = feetCentre(before, last);
      EXPECT_LE(std::hypot(c.x - scene.goal.x, c.y - scene.goal.y), request.tolerance_xy + 1e-9) << what;
    }
  std::printf("%d of %d stances have a step free under the exact check\n", cases_with_a_free_step, cases);
  // The scenes leave the robot room to move: otherwise the test would prove nothing.
  EXPECT_GE(cases_with_a_free_step, cases * 2 / 3);
}

// Closer in (0.25 and 0.4 m, where every first step from the standing stance may be refused by the swept volumes):
// wherever some step passes the exact check, planning with escape steps gets the robot going. Each round plans from
// rest; when the planner finds no plan, the escape finder must give a step whose motion alone is free under the exact
// check, and the next round plans from the stance it leaves. Within four rounds a plan to the goal must come, and its
// motion must pass the exact check too.
TEST(NoDeadStart, EscapeStepsGetTheRobotGoingFromCloserStances) {
  std::string error;
  const PlanningSetup& s = setup(&error);
  ASSERT_TRUE(s.volumes) << error;
  PlannerParameters params;
  params.time_budget = 1.0;  // the node's default budget: a round that misses a plan takes an escape step
  params.improvement_time = 0.0;
  params.seed = 1;
  int cases = 0, cases_with_a_free_step = 0, escapes = 0;
  double escape_ms = 0.0;
  for (Kind kind : {Kind::kCrate, Kind::kDoorway})
    for (double distance : {0.25, 0.4})
      for (double heading : {0.0, 2.1}) {
        const Scene scene(s, kind, distance, heading);
        const auto& checker = scene.checker;
        const EscapeStepFinder escape(checker, s.generator, s.bodies, scene.map);
        PlanRequest request = scene.request;  // the stance moves with each escape step
        const std::string& what = scene.what;
        ++cases;
        std::string exact_free;
        if (!someStepFreeUnderTheExactCheck(s, *checker, scene, request, &exact_free)) continue;
        ++cases_with_a_free_step;
        bool solved = false;
        for (int round = 0; round < 4 && !solved; ++round) {
          const PlanResult r = FootstepPlanner(checker, params).plan(request);
          if (r.status == PlanStatus::kSolved) {
            solved = true;
            PlanVerification v;
            verifyMotion(*s.generator, s.bodies, *scene.map, request, r.steps, 0.001, &v);
            EXPECT_TRUE(v.motion_checked && v.motion_free)
                << what << ", round " << round << ": the plan's motion touches " << v.motion_hit_body;
            break;
          }
          const auto field = buildCostToGo(*checker, params, feetCentre(request.left, request.right), request.goal);
          const EscapeStepResult e =
              escape.find(request, field.get(), ompl::base::timedPlannerTerminationCondition(20.0));
          ASSERT_TRUE(e.found) << what << ", round " << round << ": no escape step among " << e.checked << " of "
                               << e.candidates << " candidates (last hit " << e.hit_body << ")";
          ++escapes;
          escape_ms += e.time_ms;
          PlanVerification v;  // independently of the finder
          verifyMotion(*s.generator, s.bodies, *scene.map, request, {e.step}, 0.001, &v);
          EXPECT_TRUE(v.motion_checked && v.motion_free)
              << what << ": the escape step's motion touches " << v.motion_hit_body;
          (e.step.foot.side == Side::kLeft ? request.left : request.right) = e.step.foot;
        }
        EXPECT_TRUE(solved) << what << ": no plan after four rounds; steps free under the exact check:" << exact_free;
      }
  std::printf("%d of %d stances have a step free under the exact check; %d escape steps, %.0f ms on average\n",
              cases_with_a_free_step, cases, escapes, escapes ? escape_ms / escapes : 0.0);
  EXPECT_GE(cases_with_a_free_step, cases / 2);
}

}  // namespace
}  // namespace replan
