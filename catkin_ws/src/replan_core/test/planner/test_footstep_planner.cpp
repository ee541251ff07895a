#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "grid_step_checker.h"
#include "replan_core/planner/action_table.h"
#include "replan_core/planner/astar_footstep_planner.h"
#include "replan_core/planner/footstep_control_sampler.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/planner/footstep_state_space.h"
#include "replan_core/planner/stance_grid.h"

namespace replan {
namespace {

using testing::block;
using testing::GridStepChecker;

PlannerParameters fastParameters(uint32_t seed = 1) {
  PlannerParameters p;
  p.time_budget = 5.0;  // generous: the machine is shared; assertions never depend on time
  p.improvement_time = 0.0;
  p.seed = seed;
  return p;
}

PlanRequest requestFrom(const Pose2D& start, const Pose2D& goal, double separation = 0.19) {
  PlanRequest r;
  stanceAround(start, separation, &r.left, &r.right);
  r.goal = goal;
  return r;
}

// Every step follows from the previous support by its action, is valid, and the last one closes at the goal.
void expectConsistentPlan(const GridStepChecker& checker, const PlanRequest& req, const PlanResult& res) {
  ASSERT_EQ(res.status, PlanStatus::kSolved) << res.message;
  ASSERT_GE(res.steps.size(), 1u);
  Footstep support = res.steps.front().foot.side == Side::kLeft ? req.right : req.left;
  int previous = 0;
  for (size_t i = 0; i < res.steps.size(); ++i) {
    const PlannedStep& s = res.steps[i];
    ASSERT_GE(s.action, 0);
    EXPECT_NE(s.foot.side, support.side) << "step " << i << " lands the support foot";
    const Footstep expected = checker.landing(support, s.action);
    EXPECT_NEAR(expected.pose.x, s.foot.pose.x, 1e-9);
    EXPECT_NEAR(expected.pose.y, s.foot.pose.y, 1e-9);
    EXPECT_TRUE(checker.checkStep(support, previous, s.action).valid()) << "step " << i;
    support = s.foot;
    previous = s.action;
  }
  const Footstep& last = res.steps.back().foot;
  const Footstep& before =
      res.steps.size() >= 2 ? res.steps[res.steps.size() - 2].foot : (last.side == Side::kLeft ? req.right : req.left);
  // Feet parallel, side by side, at the separation.
  const Pose2D rel = before.pose.relative(last.pose);
  EXPECT_NEAR(rel.x, 0.0, 0.016);
  EXPECT_NEAR(std::abs(rel.y), 0.19, 0.016);
  EXPECT_NEAR(rel.yaw, 0.0, 0.031);
  const Pose2D c = feetCentre(before, last);
  EXPECT_LE(std::hypot(c.x - req.goal.x, c.y - req.goal.y), req.tolerance_xy + 1e-9);
  EXPECT_LE(std::abs(wrapAngle(c.yaw - req.goal.yaw)), req.tolerance_yaw + 1e-9);
}

TEST(StanceGrid, NearestMatchesBruteForce) {
  StanceGrid grid(0.25, 0.3);
  std::vector<Pose2D> pts;
  for (int i = 0; i < 300; ++i) {
    pts.emplace_back(std::sin(i * 1.7) * 3.0, std::cos(i * 0.37) * 2.0, std::sin(i * 0.11) * 3.0);
    grid.add(pts.back(), i);
  }
  for (int q = 0; q < 200; ++q) {
    const Pose2D p(std::sin(q * 2.3) * 4.0, std::cos(q * 1.1) * 4.0, std::cos(q * 0.7) * 3.0);
    double best = 1e9;
    for (const Pose2D& x : pts) best = std::min(best, grid.distance(p, x));
    double d = 0.0;
    const int id = grid.nearest(p, &d);
    ASSERT_GE(id, 0);
    EXPECT_NEAR(d, best, 1e-12);
  }
}

TEST(StanceGrid, NearestPassesOverSkippedStances) {
  StanceGrid grid(0.25, 0.3);
  std::vector<Pose2D> pts;
  for (int i = 0; i < 100; ++i) {
    pts.emplace_back(std::sin(i * 1.7) * 2.0, std::cos(i * 0.37) * 2.0, 0.0);
    grid.add(pts.back(), i);
  }
  std::vector<char> skip(60, 0);  // shorter than the grid: ids beyond it are never skipped
  for (int i = 0; i < 60; i += 2) skip[i] = 1;
  for (int q = 0; q < 50; ++q) {
    const Pose2D p(std::sin(q * 2.3) * 3.0, std::cos(q * 1.1) * 3.0, 0.0);
    double best = 1e9;
    int best_id = -1;
    for (int i = 0; i < 100; ++i) {
      if (i < 60 && skip[i]) continue;
      const double d = grid.distance(p, pts[i]);
      if (d < best) best = d, best_id = i;
    }
    double d = 0.0;
    EXPECT_EQ(grid.nearest(p, &d, &skip), best_id);
    EXPECT_NEAR(d, best, 1e-12);
  }
  std::vector<char> all(100, 1);
  EXPECT_EQ(grid.nearest(Pose2D(0, 0, 0), nullptr, &all), -1);
}

TEST(ActionTable, FindsTheClosingActionsAndTheLargestAdvance) {
  GridStepChecker checker;
  ActionTable table(checker, 0.19);
  for (Side s : {Side::kLeft, Side::kRight}) {
    ASSERT_FALSE(table.closingActions(s).empty());
    const Pose2D rel = table.relativeLanding(s, table.closingActions(s).front());
    EXPECT_NEAR(rel.x, 0.0, 1e-9);
    EXPECT_NEAR(rel.y, -sideSign(s) * 0.19, 0.011);
    EXPECT_NEAR(rel.yaw, 0.0, 1e-9);
  }
  // The advance bounds every step from any support pose (the step-count heuristic relies on it), and is attained.
  double largest = 0.0;
  Footstep support;
  support.pose = Pose2D(1.3, -0.7, 2.1);
  for (Side s : {Side::kLeft, Side::kRight}) {
    support.side = s;
    const Pose2D c0 = stanceCentre(support, 0.19);
    for (int a = 0; a < checker.actionCount(); ++a) {
      const Pose2D c1 = stanceCentre(checker.landing(support, a), 0.19);
      const double d = std::hypot(c1.x - c0.x, c1.y - c0.y);
      EXPECT_LE(d, table.maxCentreAdvance() + 1e-9);
      largest = std::max(largest, d);
    }
  }
  EXPECT_NEAR(largest, table.maxCentreAdvance(), 1e-9);
  EXPECT_GT(largest, 0.25);  // at least the longest straight step
}

// The sampler checks the best-ranked actions in ranking order, each at most once per source, and a landing the
// planner refuses (a dead end, a duplicate) passes the check on to the next-ranked action, within the same number of
// checks per extension.
TEST(FootstepControlSampler, ChecksTheBestRankedInOrderAndPassesRefusedLandingsOn) {
  auto checker = std::make_shared<GridStepChecker>();
  auto table = std::make_shared<ActionTable>(*checker, 0.19);
  const auto si = makeFootstepSpaceInformation(checker, checker->floorBounds());
  FootstepControlSampler sampler(si.get(), checker, table, 0.25, 3);
  Footstep source;
  source.side = Side::kLeft;
  source.pose = Pose2D(0.3, 0.2, 0.4);
  const Pose2D target(1.5, 0.9, 0.2);
  // The ranking order, one action at a time: the best one, then the best one with it marked as used, and so on.
  std::vector<bool> used;
  std::vector<int> order;
  for (int i = 0; i < 3; ++i) order.push_back(sampler.bestValidAction(source, 0, target, &used, nullptr));
  EXPECT_NE(order[0], order[1]);
  EXPECT_NE(order[1], order[2]);
  EXPECT_NE(order[0], order[2]);
  // Refusing the first two landings gives the third, having offered them in that order.
  std::vector<int> offered;
  std::vector<bool> used2;
  const int64_t before = sampler.checks();
  const int a = sampler.bestValidAction(source, 0, target, &used2, nullptr, false, false, [&](int action) {
    offered.push_back(action);
    return offered.size() >= 3;
  });
  EXPECT_EQ(a, order[2]);
  EXPECT_EQ(offered, order);
  EXPECT_EQ(sampler.checks() - before, 3);
  EXPECT_EQ(std::count(used2.begin(), used2.end(), true), 3);
  // Refusing every landing ends the extension after its three checks.
  std::vector<bool> used3;
  EXPECT_EQ(sampler.bestValidAction(source, 0, target, &used3, nullptr, false, false, [](int) { return false; }), -1);
  EXPECT_EQ(std::count(used3.begin(), used3.end(), true), 3);
  // The first-ranked action lands the stance nearest the target among all actions (up to the apex ranking).
  const Pose2D best = stanceCentre(checker->landing(source, order[0]), 0.19);
  for (int b = 0; b < checker->actionCount(); ++b) {
    if (checker->landing(source, b).apex_height != checker->landing(source, order[0]).apex_height) continue;
    const Pose2D c = stanceCentre(checker->landing(source, b), 0.19);
    EXPECT_LE(std::hypot(best.x - target.x, best.y - target.y) + 0.25 * std::abs(wrapAngle(best.yaw - target.yaw)),
              std::hypot(c.x - target.x, c.y - target.y) + 0.25 * std::abs(wrapAngle(c.yaw - target.yaw)) + 1e-9)
        << "action " << b;
  }
}

TEST(FootstepPlanner, WalksStraightAcrossOpenFloor) {
  auto checker = std::make_shared<GridStepChecker>();
  FootstepPlanner planner(checker, fastParameters());
  const PlanRequest req = requestFrom(Pose2D(-2, 0, 0), Pose2D(2, 0, 0));
  const PlanResult res = planner.plan(req);
  expectConsistentPlan(*checker, req, res);
  // 4 m less the tolerance at most the set's largest advance per step; an RRT wanders, but not by a factor of 3.
  const double advance = ActionTable(*checker, checker->feetSeparation(), 1.0).maxCentreAdvance();
  EXPECT_GE(res.steps.size(), static_cast<size_t>(std::ceil((4.0 - req.tolerance_xy) / advance)));
  EXPECT_LE(res.steps.size(), 48u);
  EXPECT_GE(res.path_length, 3.9);
}

TEST(FootstepPlanner, TurnsAroundForAGoalBehind) {
  auto checker = std::make_shared<GridStepChecker>();
  FootstepPlanner planner(checker, fastParameters(3));
  const PlanRequest req = requestFrom(Pose2D(0, 0, 0), Pose2D(-1.5, 0.2, M_PI));
  expectConsistentPlan(*checker, req, planner.plan(req));
}

TEST(FootstepPlanner, GoesThroughTheGapInAWall) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.0, -5.0, 0.2, -0.4));
  checker->boxes.push_back(block(0.0, 0.4, 0.2, 5.0));
  FootstepPlanner planner(checker, fastParameters(5));
  const PlanRequest req = requestFrom(Pose2D(-1.5, 2.0, 0), Pose2D(1.5, 2.0, 0));
  const PlanResult res = planner.plan(req);
  expectConsistentPlan(*checker, req, res);
  bool through_gap = false;
  for (const auto& s : res.steps) through_gap |= (s.foot.pose.x > 0.2 && std::abs(s.foot.pose.y) < 0.6);
  EXPECT_TRUE(through_gap);
}

// A corridor whose walls leave the support soles a 0.2 m wide band (the arms' sweep of the real volumes): a stance
// that drifts out of it is a dead end that no step can leave. The RRT drops such landings instead of growing from
// them; every seed walks the corridor within the same iteration limit.
TEST(FootstepPlanner, DropsDeadEndStancesAndWalksANarrowCorridor) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(-0.5, 0.6, 4.0, 0.7, 1.5));
  checker->boxes.push_back(block(-0.5, -0.7, 4.0, -0.6, 1.5));
  checker->boxes.push_back(block(-0.7, -0.7, -0.5, 0.7, 1.5));
  checker->liftoff_clearance = 0.4;  // support soles at |y| < 0.2 only
  int64_t dead_ends = 0;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    PlannerParameters p = fastParameters(seed);
    p.time_budget = 60.0;
    p.max_iterations = 4000;
    p.guided = false;  // the field's walk down the corridor's middle never lands on a dead end
    FootstepPlanner planner(checker, p);
    const PlanRequest req = requestFrom(Pose2D(0, 0, 0), Pose2D(3.0, 0, 0));
    const PlanResult res = planner.plan(req);
    expectConsistentPlan(*checker, req, res);
    dead_ends += res.dead_ends;
    for (const auto& s : res.steps) EXPECT_LT(std::abs(s.foot.pose.y), 0.2 + 1e-9) << "seed " << seed;
  }
  EXPECT_GT(dead_ends, 0);  // the search did land outside the band, and dropped those stances
}

TEST(FootstepPlanner, StepsOverALowBarWithAHighApex) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.5, -5.0, 0.55, 5.0, 0.10));  // bar 10 cm high across the whole floor
  FootstepPlanner planner(checker, fastParameters(2));
  const PlanRequest req = requestFrom(Pose2D(0, 0, 0), Pose2D(1.2, 0, 0));
  const PlanResult res = planner.plan(req);
  expectConsistentPlan(*checker, req, res);
  int high = 0;
  for (const auto& s : res.steps) high += s.foot.apex_height > 0.2;
  EXPECT_GE(high, 1);  // both feet must cross, but one crossing is the minimum to assert
}

// A cup open away from the goal: the straight line to the goal runs into its bottom, the way out is behind the
// start. The cost-to-go leads out of the cup and round it; without it the goal-directed connects hit the bottom
// and only the random samples find the way out. Same seeds, same iteration limit.
TEST(FootstepPlanner, TheCostToGoLeadsOutOfACupTheUnguidedSearchIsStuckIn) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(1.0, -1.5, 1.2, 1.5, 1.5));  // the bottom, between the start and the goal
  checker->boxes.push_back(block(-1.5, 1.3, 1.2, 1.5, 1.5));  // the sides
  checker->boxes.push_back(block(-1.5, -1.5, 1.2, -1.3, 1.5));
  const PlanRequest req = requestFrom(Pose2D(0, 0, 0), Pose2D(3.0, 0, 0));
  int guided = 0, unguided = 0;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    PlannerParameters p = fastParameters(seed);
    p.time_budget = 60.0;
    p.max_iterations = 150;
    const PlanResult with_field = FootstepPlanner(checker, p).plan(req);
    if (with_field.status == PlanStatus::kSolved) {
      expectConsistentPlan(*checker, req, with_field);
      ++guided;
    }
    p.guided = false;
    unguided += FootstepPlanner(checker, p).plan(req).status == PlanStatus::kSolved;
  }
  EXPECT_EQ(guided, 5);
  EXPECT_LE(unguided, 1);
}

TEST(FootstepPlanner, AWallAcrossTheFloorMakesTheGoalUnreachable) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.5, -5.0, 0.6, 5.0, 1.5));
  PlannerParameters p = fastParameters();
  p.time_budget = 60.0;
  p.max_iterations = 3000;
  FootstepPlanner planner(checker, p);
  const PlanResult res = planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(1.5, 0, 0)));
  EXPECT_EQ(res.status, PlanStatus::kTimeout);
  EXPECT_TRUE(res.steps.empty());
  EXPECT_EQ(res.iterations, 3000);
}

TEST(FootstepPlanner, RejectsBadStartsAndGoals) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(1.9, -0.3, 2.1, 0.3));
  checker->boxes.push_back(
      testing::FloorBox{Eigen::AlignedBox2d(Eigen::Vector2d(-2.1, -0.3), Eigen::Vector2d(-1.9, 0.3)), 0.0, true});
  FootstepPlanner planner(checker, fastParameters());
  EXPECT_EQ(planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(2, 0, 0))).status, PlanStatus::kGoalInvalid);
  const PlanResult zone = planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(-2, 0, 0)));
  EXPECT_EQ(zone.status, PlanStatus::kGoalInvalid);
  EXPECT_EQ(zone.goal_check.status, StepStatus::kFloorZone);
  EXPECT_EQ(planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(7, 0, 0))).status, PlanStatus::kGoalOutsideMap);
  const PlanResult start = planner.plan(requestFrom(Pose2D(2, 0, 0), Pose2D(0, 0, 0)));
  EXPECT_EQ(start.status, PlanStatus::kStartInvalid);
  EXPECT_EQ(start.start_check.status, StepStatus::kCollision);
  EXPECT_EQ(planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(NAN, 0, 0))).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(planner.plan(requestFrom(Pose2D(0, INFINITY, 0), Pose2D(1, 0, 0))).status, PlanStatus::kInvalidInput);
  PlanRequest tol = requestFrom(Pose2D(0, 0, 0), Pose2D(1, 0, 0));
  tol.tolerance_xy = 0.0;
  EXPECT_EQ(planner.plan(tol).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(planner.plan(requestFrom(Pose2D(0, 0, 0), Pose2D(0.02, 0, 0.05))).status, PlanStatus::kAlreadyAtGoal);
}

TEST(FootstepPlanner, SameSeedSamePlanOtherSeedOtherPlan) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.4, -0.6, 0.8, 0.6));
  const PlanRequest req = requestFrom(Pose2D(-1, 0, 0), Pose2D(2, 0.3, 0.5));
  FootstepPlanner a(checker, fastParameters(11)), b(checker, fastParameters(11)), c(checker, fastParameters(12));
  const PlanResult ra = a.plan(req), rb = b.plan(req), rc = c.plan(req);
  ASSERT_EQ(ra.status, PlanStatus::kSolved);
  ASSERT_EQ(rb.status, PlanStatus::kSolved);
  ASSERT_EQ(ra.steps.size(), rb.steps.size());
  for (size_t i = 0; i < ra.steps.size(); ++i) {
    EXPECT_EQ(ra.steps[i].action, rb.steps[i].action);
    EXPECT_EQ(ra.steps[i].foot.pose.x, rb.steps[i].foot.pose.x);
  }
  EXPECT_EQ(ra.iterations, rb.iterations);
  ASSERT_EQ(rc.status, PlanStatus::kSolved);
  bool differs = rc.steps.size() != ra.steps.size() || rc.iterations != ra.iterations;
  for (size_t i = 0; !differs && i < ra.steps.size(); ++i) differs = rc.steps[i].action != ra.steps[i].action;
  EXPECT_TRUE(differs);
}

TEST(FootstepPlanner, AnytimeImprovesOnTheFirstSolution) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.4, -0.6, 0.8, 0.6));
  const PlanRequest req = requestFrom(Pose2D(-1.5, 0, 0), Pose2D(2.5, 0, 0));
  int improved = 0;
  double best = 1e9, worst = 0.0;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    PlannerParameters first = fastParameters(seed);
    first.guided = false;  // the walk down the cost-to-go field is near the best plan at once
    PlannerParameters anytime = first;
    anytime.improvement_time = 60.0;  // bounded by the iteration limit below
    anytime.max_iterations = 6000;
    const PlanResult r1 = FootstepPlanner(checker, first).plan(req);
    const PlanResult r2 = FootstepPlanner(checker, anytime).plan(req);
    ASSERT_EQ(r1.status, PlanStatus::kSolved);
    ASSERT_EQ(r2.status, PlanStatus::kSolved);
    expectConsistentPlan(*checker, req, r2);
    EXPECT_LE(r2.cost, r1.cost + 1e-9);  // the first solution is the same; later ones only improve
    improved += r2.cost < r1.cost - 1e-9;
    best = std::min(best, r2.cost);
    worst = std::max(worst, r2.cost);
  }
  EXPECT_GE(improved, 1);
  EXPECT_LE(worst, 1.25 * best);  // improved plans agree across seeds
}

TEST(FootstepPlanner, StopsWhenTheTerminationConditionFires) {
  auto checker = std::make_shared<GridStepChecker>();
  FootstepPlanner planner(checker, fastParameters());
  const PlanResult res = planner.plan(requestFrom(Pose2D(-4, 0, 0), Pose2D(4, 0, 0)),
                                      ompl::base::PlannerTerminationCondition([] { return true; }));
  EXPECT_EQ(res.status, PlanStatus::kTimeout);
  EXPECT_EQ(res.iterations, 0);
}

TEST(FootstepPlanner, ReplanFromAMidWalkStanceSwingsTheRequestedFoot) {
  auto checker = std::make_shared<GridStepChecker>();
  FootstepPlanner planner(checker, fastParameters());
  PlanRequest req;
  req.left.side = Side::kLeft;
  req.left.pose = Pose2D(0.2, 0.1, 0.0);
  req.right.side = Side::kRight;
  req.right.pose = Pose2D(0.0, -0.1, 0.0);
  req.first_swing = PlanRequest::FirstSwing::kRight;
  req.goal = Pose2D(1.5, 0.0, 0.0);
  const PlanResult res = planner.plan(req);
  expectConsistentPlan(*checker, req, res);
  EXPECT_EQ(res.steps.front().foot.side, Side::kRight);
}

TEST(AstarFootstepPlanner, FindsAPlanAsShortAsTheRrts) {
  auto checker = std::make_shared<GridStepChecker>();
  checker->boxes.push_back(block(0.4, -0.6, 0.8, 0.6));
  const PlanRequest req = requestFrom(Pose2D(-0.5, 0, 0), Pose2D(1.6, 0, 0));
  AstarParameters ap;
  ap.time_budget = 60.0;
  ap.heuristic_weight = 1.5;
  ap.lattice_xy = 0.1;  // coarse: the fine default lattice takes minutes here
  ap.lattice_yaw = 0.3;
  const PlanResult astar = AstarFootstepPlanner(checker, ap).plan(req);
  expectConsistentPlan(*checker, req, astar);
  const PlanResult rrt = FootstepPlanner(checker, fastParameters()).plan(req);
  ASSERT_EQ(rrt.status, PlanStatus::kSolved);
  // Weighted A* with the field (not admissible: it charges clearance) is near the RRT's anytime plan, not below it.
  EXPECT_LE(astar.path_length, 1.15 * rrt.path_length);
  // Exhausts a closed pen instead of searching forever.
  auto closed =
      std::make_shared<GridStepChecker>(Eigen::AlignedBox2d(Eigen::Vector2d(-0.9, -0.5), Eigen::Vector2d(1, 0.5)));
  closed->boxes.push_back(block(0.0, -1.0, 0.1, 1.0));
  const PlanResult none = AstarFootstepPlanner(closed, ap).plan(requestFrom(Pose2D(-0.5, 0, 0), Pose2D(0.6, 0, 0)));
  EXPECT_EQ(none.status, PlanStatus::kTimeout);
  EXPECT_TRUE(none.steps.empty());
}

TEST(PlannerParameters, RejectsOutOfRangeValues) {
  PlannerParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error)) << error;
  p.goal_bias = 1.5;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("goal_bias"), std::string::npos);
  p = PlannerParameters();
  p.time_budget = NAN;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("time_budget"), std::string::npos);
}

}  // namespace
}  // namespace replan
