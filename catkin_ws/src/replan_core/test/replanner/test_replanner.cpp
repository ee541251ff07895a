#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../planner/grid_step_checker.h"
#include "replan_core/replanner/replanner.h"

namespace replan {
namespace {

using testing::block;
using testing::GridStepChecker;

class ReplannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    robot_ = loadRobotShared("hrp2c", &error);
    ASSERT_TRUE(robot_) << error;
    GaitParameters gait;
    ASSERT_TRUE(GaitParameters::forRobot(*robot_, &gait, &error)) << error;
    generator_ = std::make_shared<WalkingPatternGenerator>(robot_, gait);
    // Steps well inside what the gait walks.
    checker_ = std::make_shared<GridStepChecker>(Eigen::AlignedBox2d(Eigen::Vector2d(-3, -3), Eigen::Vector2d(6, 3)),
                                                 0.20, 0.20);
    planner_.time_budget = 2.0;
    planner_.improvement_time = 0.0;
    params_.improvement_budget = 0.0;  // no opportunistic replans: every replan below has a cause
    replanner_ = std::make_unique<Replanner>(checker_, generator_, planner_, params_, [this] { return clock_; });
    Footstep l, r;
    stanceAround(Pose2D(0, 0, 0), 0.19, &l, &r);
    replanner_->setStance(l, r);
  }
  // A new replanner with the fixture's (maybe changed) parameters, standing at the origin, its goal 3 m ahead.
  void restart() {
    replanner_ = std::make_unique<Replanner>(checker_, generator_, planner_, params_, [this] { return clock_; });
    Footstep l, r;
    stanceAround(Pose2D(0, 0, 0), 0.19, &l, &r);
    replanner_->setStance(l, r);
    replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  }
  // Walking to the goal 3 m ahead, during step 1's swing (cycle *k, first uncommitted step *u): a block lands on the
  // landing of step u + 1 and the replanner updates. `before`: the trajectory it had.
  ReplanOutcome blockUncommittedStep(LowerBodyTrajectory* before, int64_t* k, int* u) {
    *k = walkIntoStepOne(before);
    *u = replanner_->firstUncommitted(*k);
    const Footstep target = before->footsteps[static_cast<size_t>(*u) + 3];
    checker_->boxes.push_back(
        block(target.pose.x - 0.1, target.pose.y - 0.1, target.pose.x + 0.1, target.pose.y + 0.1));
    return replanner_->update(*k, "obstacle moved");
  }
  // Walking to the goal 3 m ahead: returns a cycle 10 into step 1's swing (steps 1 and 2 committed); `before`: the
  // trajectory.
  int64_t walkIntoStepOne(LowerBodyTrajectory* before) {
    replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
    EXPECT_TRUE(replanner_->update(0, "").emitted);
    *before = replanner_->trajectory();
    return before->timing[1].swing_begin + 10;
  }
  // The landing of trajectory step j.
  const Footstep& step(int j) const { return replanner_->trajectory().footsteps[static_cast<size_t>(j) + 2]; }
  // Feet centre after the whole plan: the trajectory's steps, then the pending ones beyond the gait horizon.
  Pose2D finalCentre() const {
    const auto& f = replanner_->trajectory().footsteps;
    Footstep last[2] = {f[0], f[1]};
    for (int j = 0; j < replanner_->plannedStepCount(); ++j) {
      const Footstep s = replanner_->plannedStep(j).foot;
      last[static_cast<int>(s.side)] = s;
    }
    return feetCentre(last[0], last[1]);
  }

  std::shared_ptr<const Robot> robot_;
  std::shared_ptr<WalkingPatternGenerator> generator_;
  std::shared_ptr<GridStepChecker> checker_;
  PlannerParameters planner_;
  ReplannerParameters params_;
  std::unique_ptr<Replanner> replanner_;
  double clock_ = 0.0;
};

TEST_F(ReplannerTest, PlansFromStandingAndEmitsATrajectoryToTheGoal) {
  EXPECT_EQ(replanner_->update(0, "").emitted, false);  // no goal yet
  replanner_->setGoal(Pose2D(2.0, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome o = replanner_->update(0, "");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_EQ(o.id, 1u);
  EXPECT_EQ(replanner_->state(), ReplannerState::kExecuting);
  EXPECT_EQ(replanner_->actions().size(), replanner_->trajectory().timing.size());
  EXPECT_GE(replanner_->trajectory().start_index, 1);  // after the server margin, never in the past
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 2.0, c.y), 0.1);
  // Nothing changed: the next update does nothing.
  EXPECT_FALSE(replanner_->update(10, "periodic").replanned);
}

// The planner plans to the goal tolerance less the allowance, so that the robot, which ends a little off its planned
// stance, is still inside the full tolerance. A goal 0.14 rad off the start heading is within the 0.15 rad tolerance
// of a straight walk, but not within the planned 0.12 rad.
TEST_F(ReplannerTest, PlansInsideTheToleranceByTheAllowance) {
  replanner_->setGoal(Pose2D(2.0, 0.05, 0.14), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 2.0, c.y - 0.05), 0.1 - 0.02 + 1e-9);
  EXPECT_LE(std::abs(wrapAngle(c.yaw - 0.14)), 0.15 - 0.03 + 1e-9);
  ReplannerParameters bad = params_;
  bad.goal_allowance_yaw = -0.01;
  std::string error;
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_NE(error.find("goal_allowance_yaw"), std::string::npos) << error;
}

// A retry on an unchanged world must search anew: each query takes the next seed. The same sequence of updates
// draws the same seeds (a replayed run plans the same).
TEST_F(ReplannerTest, EachQueryTakesTheNextSeed) {
  checker_->boxes.push_back(block(1.0, -3.0, 1.1, 3.0, 2.0));  // a wall across the floor: every query fails
  planner_.max_iterations = 300;
  planner_.seed = 7;
  std::vector<uint32_t> seeds[2];
  for (auto& run : seeds) {
    Replanner r(checker_, generator_, planner_, params_, [this] { return clock_; });
    Footstep l, rt;
    stanceAround(Pose2D(0, 0, 0), 0.19, &l, &rt);
    r.setStance(l, rt);
    r.setGoal(Pose2D(2.0, 0.0, 0.0), 0.1, 0.15);
    for (int i = 0; i < 3; ++i) {
      const ReplanOutcome o = r.update(0, "retry");
      ASSERT_TRUE(o.replanned);
      EXPECT_FALSE(o.emitted);
      run.push_back(o.plan_seed);
    }
  }
  EXPECT_EQ(seeds[0], (std::vector<uint32_t>{7, 8, 9}));
  EXPECT_EQ(seeds[0], seeds[1]);
}

TEST_F(ReplannerTest, AnObstacleOnAnUncommittedStepIsAvoidedAndCommittedStepsAreKept) {
  LowerBodyTrajectory before;
  int64_t k = 0;
  int u = 0;
  const ReplanOutcome o = blockUncommittedStep(&before, &k, &u);
  ASSERT_EQ(u, 3);
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_FALSE(o.stop) << o.message << " / " << toString(o.plan_status) << " budget " << o.budget_ms;
  EXPECT_EQ(o.invalid_step, u + 1);
  EXPECT_NE(o.reason.find("step 4"), std::string::npos) << o.reason;
  const LowerBodyTrajectory& after = replanner_->trajectory();
  // The past and the committed steps are untouched; the new trajectory continues the old one at its first sample.
  for (int j = 0; j < u; ++j) {
    EXPECT_EQ(after.footsteps[static_cast<size_t>(j) + 2].pose.x, before.footsteps[static_cast<size_t>(j) + 2].pose.x);
  }
  ASSERT_TRUE(before.contains(after.start_index));
  EXPECT_GT(after.start_index, k);
  for (int q = 0; q < 12; ++q) EXPECT_NEAR(after.samples[0].q[q], before.at(after.start_index).q[q], 1e-9);
  // Every step from u on avoids the block, and the walk still ends at the goal.
  for (int j = u; j < replanner_->plannedStepCount(); ++j) {
    EXPECT_TRUE(checker_->placement(replanner_->plannedStep(j).foot).valid()) << "step " << j;
  }
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 3.0, c.y), 0.1);
  EXPECT_EQ(replanner_->actions().size(), after.timing.size());
}

// No plan, and the wall so close after the committed steps that no shorter or turned landing of the next step fits
// before it (a sole reaches 0.12 m ahead of its centre, the shortest step ahead is 0.05 m): the graded changes come
// to the stop, before a step back, and the outcome says what was refused on the way.
TEST_F(ReplannerTest, NoPlanMeansAStopWithTheFeetTogetherBeforeTheInvalidStep) {
  LowerBodyTrajectory before;
  const int64_t k = walkIntoStepOne(&before);
  const int u = replanner_->firstUncommitted(k);
  // A wall right after the committed steps, across the whole floor.
  const double x =
      std::max(before.footsteps[static_cast<size_t>(u) + 1].pose.x, before.footsteps[static_cast<size_t>(u)].pose.x) +
      0.15;
  checker_->boxes.push_back(block(x, -3.0, x + 0.1, 3.0, 2.0));
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_TRUE(o.stop);
  EXPECT_EQ(o.invalid_step, u);
  EXPECT_EQ(o.changed_step, u);
  EXPECT_EQ(o.change, StepChange::kStop) << o.refused;
  EXPECT_NE(o.reason.find("step 3 now collision, change: stop with the feet together"), std::string::npos) << o.reason;
  const size_t way_on = o.refused.find("new way on: no plan within the reaction budget");
  const size_t shorter = o.refused.find("shorter landing: ");
  const size_t turned = o.refused.find("turned landing: ");
  EXPECT_NE(way_on, std::string::npos) << o.refused;
  EXPECT_NE(shorter, std::string::npos) << o.refused;
  EXPECT_NE(turned, std::string::npos) << o.refused;
  EXPECT_LT(way_on, shorter);
  EXPECT_LT(shorter, turned);
  EXPECT_EQ(o.refused.find("step back"), std::string::npos) << o.refused;  // the stop came first
  EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
  const LowerBodyTrajectory& stop = replanner_->trajectory();
  ASSERT_LE(stop.timing.size(), static_cast<size_t>(u) + 1);  // committed steps, then at most a closing step
  const Footstep& a = stop.footsteps[stop.footsteps.size() - 1];
  const Footstep& b = stop.footsteps[stop.footsteps.size() - 2];
  const Pose2D rel = b.pose.relative(a.pose);
  EXPECT_NEAR(std::abs(rel.y), 0.19, 0.02);
  EXPECT_NEAR(rel.x, 0.0, 0.02);
  for (const Footstep& f : stop.footsteps) EXPECT_LT(f.pose.x, x);
  // Keeps trying without sending another stop.
  const ReplanOutcome again = replanner_->update(k + 20, "periodic");
  EXPECT_TRUE(again.replanned);
  EXPECT_FALSE(again.emitted);
  EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
}

// No plan (a wall across the floor), and the next step's landing reaches into the wall, but a shorter landing of
// that step stops short of it: the change is that landing, then the feet together, before a stop is tried.
TEST_F(ReplannerTest, ABlockedNextLandingIsShortenedWhenAShorterOneIsFree) {
  LowerBodyTrajectory before;
  const int64_t k = walkIntoStepOne(&before);
  const int u = replanner_->firstUncommitted(k);
  ASSERT_EQ(u, 3);
  const Footstep support = step(u - 1), planned = step(u);
  const Pose2D planned_rel = support.pose.relative(planned.pose);
  // A long step; the same step 0.10 m shorter keeps its sole 1.5 cm short of the wall.
  ASSERT_GE(planned_rel.x, 0.15);
  Footstep short_of_wall = planned;
  short_of_wall.pose = support.pose.compose(Pose2D(planned_rel.x - 0.10, planned_rel.y, planned_rel.yaw));
  double x = -1e9;
  for (double side : {-1.0, 1.0}) x = std::max(x, short_of_wall.pose.compose(Pose2D(0.12, side * 0.07, 0.0)).x);
  x += 0.015;
  checker_->boxes.push_back(block(x, -3.0, x + 0.1, 3.0, 2.0));
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message << " / " << o.refused;
  EXPECT_EQ(o.invalid_step, u);
  EXPECT_EQ(o.changed_step, u);
  EXPECT_EQ(o.change, StepChange::kShorterLanding) << o.refused;
  EXPECT_TRUE(o.stop);
  EXPECT_TRUE(o.search_pending);
  EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
  // Step u lands with the same foot, shorter, and clear of the wall; then the other foot closes beside it.
  const LowerBodyTrajectory& t = replanner_->trajectory();
  ASSERT_EQ(t.timing.size(), static_cast<size_t>(u) + 2);
  const Footstep& shorter = step(u);
  EXPECT_EQ(shorter.side, planned.side);
  const Pose2D rel = support.pose.relative(shorter.pose);
  EXPECT_GT(rel.x, 0.01);
  EXPECT_LT(rel.x, planned_rel.x - 0.01);
  EXPECT_GE(rel.x, planned_rel.x - 0.10 - 1e-6);  // the free one 0.10 m shorter comes before any shorter still
  const Pose2D closing = step(u).pose.relative(step(u + 1).pose);
  EXPECT_NEAR(std::abs(closing.y), 0.19, 0.02);
  EXPECT_NEAR(closing.x, 0.0, 0.02);
  for (int j = 0; j < u; ++j) EXPECT_EQ(step(j).pose.x, before.footsteps[static_cast<size_t>(j) + 2].pose.x);
  for (const Footstep& f : t.footsteps) EXPECT_TRUE(checker_->placement(f).valid()) << f.pose.x;
  EXPECT_EQ(replanner_->actions().size(), t.timing.size());
  // Which step, what changed, and what could not be.
  EXPECT_NE(o.reason.find("obstacle moved: step 3 now collision, change: shorter landing"), std::string::npos)
      << o.reason;
  EXPECT_NE(o.refused.find("new way on: no plan within the reaction budget"), std::string::npos) << o.refused;
  EXPECT_EQ(o.refused.find("stop"), std::string::npos) << o.refused;  // not tried: the shorter landing came first
  EXPECT_NE(o.message.find("shorter landing at step 3, searching on"), std::string::npos) << o.message;
}

// A committed step whose support sole can no longer lift the other foot (something stands right beside it): no
// change leaves that stance, and the step is reported lost with every change tried, in order, and why each failed.
TEST_F(ReplannerTest, ACommittedStepNothingCanChangeSaysWhatWasTriedAndWhy) {
  LowerBodyTrajectory before;
  const int64_t k = walkIntoStepOne(&before);
  ASSERT_EQ(replanner_->firstUncommitted(k), 3);
  // Beside step 1's landing, outwards: step 1 itself stays valid, nothing lifts off from it.
  const Footstep s1 = step(1);
  const Pose2D beside = s1.pose.compose(Pose2D(0.0, sideSign(s1.side) * 0.25, 0.0));
  checker_->liftoff_clearance = 0.30;
  checker_->boxes.push_back(block(beside.x - 0.03, beside.y - 0.03, beside.x + 0.03, beside.y + 0.03));
  ASSERT_TRUE(checker_->placement(s1).valid());
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  EXPECT_EQ(o.committed_invalid, 2);
  EXPECT_EQ(o.changed_step, 2);
  EXPECT_TRUE(o.committed_lost);
  EXPECT_FALSE(o.committed_saved);
  EXPECT_EQ(o.change, StepChange::kNone);
  EXPECT_EQ(replanner_->committedLost(), 1u);
  EXPECT_NE(o.reason.find("committed step 2 now collision, nothing could be changed"), std::string::npos) << o.reason;
  size_t at = 0;
  for (const char* kind :
       {"new way on: ", "shorter landing: ", "turned landing: ", "stop with the feet together: ", "step back: "}) {
    const size_t found = o.refused.find(kind, at);
    ASSERT_NE(found, std::string::npos) << kind << " in " << o.refused;
    at = found;
  }
  EXPECT_NE(o.refused.find("0 free"), std::string::npos) << o.refused;  // every landing's step fails alone
  EXPECT_NE(o.message.find("no change could be sent (new way on: "), std::string::npos) << o.message;
}

TEST_F(ReplannerTest, AGoalChangeMidWalkIsSplicedInAndARejectionRollsBack) {
  replanner_->setGoal(Pose2D(2.5, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory first = replanner_->trajectory();
  const int64_t k = first.timing[0].swing_begin + 5;
  replanner_->setGoal(Pose2D(1.5, 1.0, 1.2), 0.1, 0.15);
  const ReplanOutcome o = replanner_->update(k, "");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_EQ(o.reason, "goal changed");
  EXPECT_EQ(o.id, 2u);
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 1.5, c.y - 1.0), 0.1);
  EXPECT_LE(std::abs(wrapAngle(c.yaw - 1.2)), 0.15);
  // The server refused trajectory 2: the controller still plays 1, and so does the replanner, which tries again.
  replanner_->accepted(1);
  replanner_->rejected(2);
  EXPECT_EQ(replanner_->trajectory().samples.size(), first.samples.size());
  const ReplanOutcome retry = replanner_->update(k + 4, "server rejected");
  EXPECT_TRUE(retry.emitted) << retry.message;
  EXPECT_EQ(retry.id, 3u);
}

TEST_F(ReplannerTest, AnInvalidGoalFailsWithAReasonAndSendsNothing) {
  checker_->boxes.push_back(block(1.9, -0.3, 2.1, 0.3));
  replanner_->setGoal(Pose2D(2.0, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome o = replanner_->update(0, "");
  EXPECT_FALSE(o.emitted);
  EXPECT_EQ(o.plan_status, PlanStatus::kGoalInvalid);
  EXPECT_EQ(replanner_->state(), ReplannerState::kFailed);
  EXPECT_FALSE(o.message.empty());
}

TEST(ReplannerParameters, RejectsOutOfRangeValues) {
  ReplannerParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error));
  p.committed_steps = 0;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("committed_steps"), std::string::npos);
  p = ReplannerParameters();
  p.horizon_steps = 3;
  p.extend_below = 4;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("extend_below"), std::string::npos);
  p = ReplannerParameters();
  p.replan_horizon_steps = p.horizon_steps + 1;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("replan_horizon_steps"), std::string::npos);
  p = ReplannerParameters();
  p.reaction_budget = -0.01;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("reaction_budget"), std::string::npos);
  p = ReplannerParameters();
  p.max_search_preemption = -1.0;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("max_search_preemption"), std::string::npos);
}

// The reaction to an invalid step: a query of reaction_budget; finding nothing (here: a wall across the floor, no
// plan exists), the stop walks the plan's valid steps up to the invalid one and brings the feet together before
// the wall, every step valid under the replanner's own check. The search goes on with the whole budget in the next
// update (no second stop while nothing changes), and once the wall is gone a walk-on plan is spliced into the stop.
TEST_F(ReplannerTest, AReactionThatFindsNothingStopsAfterTheValidStepsAndSearchesOn) {
  planner_.max_iterations = 2000;  // a bounded search: the same steps in both runs below
  std::vector<std::vector<Footstep>> stops;
  for (int run = 0; run < 2; ++run) {
    restart();
    ASSERT_TRUE(replanner_->update(0, "").emitted);
    const LowerBodyTrajectory before = replanner_->trajectory();
    const std::vector<int> actions_before = replanner_->actions();
    const int64_t k = before.timing[1].swing_begin + 10;
    const int u = replanner_->firstUncommitted(k);
    ASSERT_EQ(u, 3);
    ASSERT_GE(replanner_->plannedStepCount(), u + 4);
    // A wall across the floor just past the landing of step u + 2: steps u and u + 1 stay valid.
    const double x = std::max(step(u + 1).pose.x, step(u).pose.x) + 0.15;
    ASSERT_GT(step(u + 2).pose.x + 0.12, x);  // the sole of step u + 2 reaches into it
    checker_->boxes.push_back(block(x, -3.0, x + 0.1, 3.0, 2.0));
    const ReplanOutcome o = replanner_->update(k, "obstacle moved");
    EXPECT_EQ(o.invalid_step, u + 2);
    EXPECT_LE(o.budget_ms, 1e3 * params_.reaction_budget + 1e-9);
    ASSERT_TRUE(o.emitted) << o.message;
    EXPECT_TRUE(o.stop);
    EXPECT_TRUE(o.search_pending);
    EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
    const LowerBodyTrajectory& stop = replanner_->trajectory();
    // The committed steps and the two valid ones are walked as planned, then at most a closing step.
    ASSERT_GE(stop.timing.size(), static_cast<size_t>(u + 2));
    ASSERT_LE(stop.timing.size(), static_cast<size_t>(u + 3));
    for (int j = 0; j < u + 2; ++j) {
      EXPECT_EQ(step(j).pose.x, before.footsteps[static_cast<size_t>(j) + 2].pose.x) << "step " << j;
      EXPECT_EQ(step(j).pose.y, before.footsteps[static_cast<size_t>(j) + 2].pose.y) << "step " << j;
      EXPECT_EQ(replanner_->actions()[static_cast<size_t>(j)], actions_before[static_cast<size_t>(j)]);
    }
    const Pose2D rel = stop.footsteps[stop.footsteps.size() - 2].pose.relative(stop.footsteps.back().pose);
    EXPECT_NEAR(std::abs(rel.y), 0.19, 0.02);
    EXPECT_NEAR(rel.x, 0.0, 0.02);
    for (const Footstep& f : stop.footsteps) EXPECT_LT(f.pose.x + 0.12, x);
    EXPECT_EQ(replanner_->actions().size(), stop.timing.size());
    // The replanner's own check passes every step of the stop.
    Footstep last[2] = {stop.footsteps[0], stop.footsteps[1]};
    int previous = -1;
    for (size_t j = 0; j < stop.timing.size(); ++j) {
      const Footstep& f = stop.footsteps[j + 2];
      const Footstep& support = last[static_cast<int>(otherSide(f.side))];
      const int prev = previous >= 0 ? previous : checker_->stanceAction(support, last[static_cast<int>(f.side)]);
      if (static_cast<int>(j) >= u) {
        EXPECT_TRUE(checker_->checkStep(support, prev, replanner_->actions()[j]).valid()) << "step " << j;
      }
      last[static_cast<int>(f.side)] = f;
      previous = replanner_->actions()[j];
    }
    stops.push_back(stop.footsteps);
    // Searching on: the whole budget the commit horizon leaves, nothing new to send while the wall stands.
    const ReplanOutcome again = replanner_->update(k + 2, "search pending");
    EXPECT_TRUE(again.replanned);
    EXPECT_GT(again.budget_ms, 1e3 * params_.reaction_budget);
    EXPECT_FALSE(again.emitted);
    EXPECT_FALSE(again.search_pending);
    EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
    // The wall goes: the next search finds the way on and splices it into the stop, from the same step u.
    checker_->boxes.pop_back();
    const ReplanOutcome on = replanner_->update(k + 4, "periodic");
    ASSERT_TRUE(on.emitted) << on.message;
    EXPECT_FALSE(on.stop);
    EXPECT_EQ(on.first_uncommitted, u);
    EXPECT_EQ(replanner_->state(), ReplannerState::kExecuting);
    const Pose2D c = finalCentre();
    EXPECT_LE(std::hypot(c.x - 3.0, c.y), 0.1);
  }
  ASSERT_EQ(stops[0].size(), stops[1].size());
  for (size_t i = 0; i < stops[0].size(); ++i) {
    EXPECT_EQ(stops[0][i].pose.x, stops[1][i].pose.x);
    EXPECT_EQ(stops[0][i].pose.y, stops[1][i].pose.y);
  }
}

// An environment update waiting (the preemption says so) ends a search on after a stop, without a failure and with
// the search still pending, but never the reaction itself; once searches have been preempted for
// max_search_preemption in a row, one runs to its end, so that something that never stops moving cannot keep the
// robot standing.
TEST_F(ReplannerTest, ASearchOnIsPreemptedByAWaitingUpdateButNotTheReactionNorForever) {
  planner_.max_iterations = 2000;
  params_.max_search_preemption = 0.5;
  restart();
  bool waiting = false;
  int polled = 0;
  replanner_->setPreemption([&] {
    ++polled;
    return waiting;
  });
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  EXPECT_EQ(polled, 0);  // a plan for a new goal answers the goal: never preempted
  const int64_t k = replanner_->trajectory().timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  const double x = std::max(step(u + 1).pose.x, step(u).pose.x) + 0.15;
  checker_->boxes.push_back(block(x, -3.0, x + 0.1, 3.0, 2.0));
  waiting = true;  // another update is already waiting: the reaction goes out all the same
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_TRUE(o.stop);
  EXPECT_FALSE(o.preempted);
  EXPECT_EQ(polled, 0);
  const uint64_t failures = replanner_->failures();
  for (int i = 1; i <= 2; ++i) {
    clock_ = 0.3 * (i - 1);  // 0.3 s after the first preemption: within max_search_preemption
    const ReplanOutcome again = replanner_->update(k + 2 * i, "search pending");
    EXPECT_TRUE(again.replanned);
    EXPECT_TRUE(again.preempted);
    EXPECT_TRUE(again.search_pending);
    EXPECT_FALSE(again.emitted);
    EXPECT_NE(again.message.find("preempted"), std::string::npos) << again.message;
    EXPECT_EQ(replanner_->failures(), failures);
    EXPECT_EQ(replanner_->preemptions(), static_cast<uint64_t>(i));
    EXPECT_EQ(replanner_->state(), ReplannerState::kStopping);
  }
  // 0.6 s of preemptions: the next search runs to its end although an update still waits; it finds nothing (the
  // wall).
  clock_ = 0.6;
  polled = 0;
  const ReplanOutcome full = replanner_->update(k + 6, "search pending");
  EXPECT_TRUE(full.replanned);
  EXPECT_FALSE(full.preempted);
  EXPECT_EQ(polled, 0);
  EXPECT_EQ(replanner_->failures(), failures + 1);
  EXPECT_FALSE(full.search_pending);
  // The count starts again: preemptible again.
  clock_ = 0.7;
  EXPECT_TRUE(replanner_->update(k + 8, "search pending").preempted);
  // Nothing waits and the wall is gone: the search on splices the way on into the stop.
  waiting = false;
  checker_->boxes.pop_back();
  const ReplanOutcome on = replanner_->update(k + 10, "periodic");
  ASSERT_TRUE(on.emitted) << on.message;
  EXPECT_FALSE(on.stop);
  EXPECT_FALSE(on.preempted);
  EXPECT_EQ(replanner_->state(), ReplannerState::kExecuting);
  EXPECT_EQ(replanner_->preemptions(), 3u);
}

// A search for a shorter plan is optional: a waiting update ends it and nothing is sent.
TEST_F(ReplannerTest, ASearchForAShorterPlanIsPreemptedByAWaitingUpdate) {
  params_.improvement_budget = 0.05;
  params_.improvement_period = 0.1;
  restart();
  replanner_->setPreemption([] { return true; });
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const uint32_t id = replanner_->trajectoryId();
  clock_ = 1.0;
  const ReplanOutcome o = replanner_->update(replanner_->trajectory().timing[0].swing_begin, "periodic");
  EXPECT_TRUE(o.replanned);
  EXPECT_TRUE(o.preempted);
  EXPECT_FALSE(o.emitted);
  EXPECT_EQ(replanner_->trajectoryId(), id);
  EXPECT_EQ(replanner_->state(), ReplannerState::kExecuting);
  EXPECT_EQ(replanner_->failures(), 0u);
}

// A replan's trajectory walks at most replan_horizon_steps uncommitted steps (its splice is part of the reaction
// latency); the rest of the new plan is pending and walked on as usual.
TEST_F(ReplannerTest, AReplanWalksTheShorterReplanHorizon) {
  replanner_->setGoal(Pose2D(4.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  ASSERT_EQ(static_cast<int>(before.timing.size()), params_.horizon_steps);
  const int64_t k = before.timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  const Footstep target = step(u + 1);
  checker_->boxes.push_back(block(target.pose.x - 0.1, target.pose.y - 0.1, target.pose.x + 0.1, target.pose.y + 0.1));
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message;
  ASSERT_FALSE(o.stop) << o.message;
  const int walked = static_cast<int>(replanner_->trajectory().timing.size()) - u;
  EXPECT_GE(walked, 1);
  EXPECT_LE(walked, params_.replan_horizon_steps + 2);  // a later cut when the gait refuses the first one
  EXPECT_LT(walked, params_.horizon_steps);
  EXPECT_FALSE(replanner_->pending().empty());
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 4.0, c.y), 0.1);
}

TEST_F(ReplannerTest, TheGaitWalksABoundedHorizonAndWalksOnIntoThePendingSteps) {
  const int horizon = ReplannerParameters().horizon_steps;
  replanner_->setGoal(Pose2D(4.0, 0.0, 0.0), 0.1, 0.15);  // about 20 steps of at most 0.2 m
  const ReplanOutcome first = replanner_->update(0, "");
  ASSERT_TRUE(first.emitted) << first.message;
  ASSERT_EQ(static_cast<int>(replanner_->trajectory().timing.size()), horizon);
  ASSERT_FALSE(replanner_->pending().empty());
  const int planned = replanner_->plannedStepCount();
  const Pose2D goal_centre = finalCentre();
  EXPECT_LE(std::hypot(goal_centre.x - 4.0, goal_centre.y), 0.1);
  // The trajectory ends at rest after its last step, whatever follows: the CoM settles between the feet.
  const LowerBodyTrajectory& t0 = replanner_->trajectory();
  EXPECT_LT(t0.samples.back().com_velocity.norm(), 1e-3);
  // Periodic updates while walking: before the horizon runs short nothing happens; then the pending steps are
  // spliced on, continuously, the footsteps unchanged, until the whole plan is in the trajectory.
  int walked_on = 0;
  uint32_t id = first.id;
  for (int64_t k = 0; k < 200 * 40 && !replanner_->pending().empty(); k += 40) {
    const LowerBodyTrajectory before = replanner_->trajectory();
    const ReplanOutcome o = replanner_->update(k, "periodic");
    EXPECT_FALSE(o.stop);
    EXPECT_FALSE(o.replanned) << o.reason;  // walking on needs no planning
    if (!o.emitted) continue;
    ++walked_on;
    EXPECT_EQ(o.id, ++id);
    EXPECT_NE(o.reason.find("walking on"), std::string::npos) << o.reason;
    const LowerBodyTrajectory& after = replanner_->trajectory();
    EXPECT_LE(static_cast<int>(after.timing.size()), o.first_uncommitted + horizon);
    ASSERT_TRUE(before.contains(after.start_index));
    for (int q = 0; q < 12; ++q) EXPECT_NEAR(after.samples[0].q[q], before.at(after.start_index).q[q], 1e-9);
    EXPECT_EQ(replanner_->plannedStepCount(), planned);
  }
  EXPECT_GE(walked_on, 1);
  EXPECT_TRUE(replanner_->pending().empty());
  const Pose2D c = finalCentre();
  EXPECT_NEAR(c.x, goal_centre.x, 1e-9);
  EXPECT_NEAR(c.y, goal_centre.y, 1e-9);
}

TEST_F(ReplannerTest, AnObstacleOnAPendingStepIsAvoidedBeforeTheGaitReachesIt) {
  replanner_->setGoal(Pose2D(4.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  ASSERT_GE(replanner_->pending().size(), 2u);
  const int n = static_cast<int>(replanner_->trajectory().timing.size());
  const Footstep target = replanner_->pending()[0].foot;
  checker_->boxes.push_back(block(target.pose.x - 0.1, target.pose.y - 0.1, target.pose.x + 0.1, target.pose.y + 0.1));
  const int64_t k = replanner_->trajectory().timing[1].swing_begin + 10;
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_FALSE(o.stop) << o.message << " / " << o.reason << " / " << toString(o.plan_status);
  EXPECT_EQ(o.invalid_step, n);
  for (int j = o.first_uncommitted; j < replanner_->plannedStepCount(); ++j) {
    EXPECT_TRUE(checker_->placement(replanner_->plannedStep(j).foot).valid()) << "step " << j;
  }
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 4.0, c.y), 0.1);
}

TEST_F(ReplannerTest, ARefusedFirstTrajectoryIsPlannedAgainFromStanding) {
  replanner_->setGoal(Pose2D(2.0, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome first = replanner_->update(0, "");
  ASSERT_TRUE(first.emitted) << first.message;
  const LowerBodySample standing = replanner_->trajectory().samples.front();
  // The server refused it (say, too late): the robot never moved, so the retry must start from standing again,
  // later, and not splice into the refused walk.
  replanner_->rejected(first.id);
  const int64_t k_retry = 400;  // 2 s later: the refused walk would be in its second step by now
  const ReplanOutcome retry = replanner_->update(k_retry, "server rejected");
  ASSERT_TRUE(retry.emitted) << retry.message;
  EXPECT_GT(retry.id, first.id);
  const LowerBodyTrajectory& t = replanner_->trajectory();
  EXPECT_GE(t.start_index, k_retry);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(t.samples.front().q[i], standing.q[i], 1e-9) << i;
  EXPECT_NEAR((t.samples.front().base.translation() - standing.base.translation()).norm(), 0.0, 1e-9);
}

TEST_F(ReplannerTest, RefusalsFallBackToTheLastAcceptedTrajectoryNotToAPendingOne) {
  replanner_->setGoal(Pose2D(2.5, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome a = replanner_->update(0, "");
  ASSERT_TRUE(a.emitted) << a.message;
  replanner_->accepted(a.id);
  const LowerBodyTrajectory played = replanner_->trajectory();
  const int64_t k = played.timing[0].swing_begin + 5;
  replanner_->setGoal(Pose2D(1.5, 1.0, 1.2), 0.1, 0.15);
  const ReplanOutcome b = replanner_->update(k, "");
  ASSERT_TRUE(b.emitted) << b.message;
  // A third one goes out before the server has answered the second; then both are refused.
  replanner_->setGoal(Pose2D(2.0, -0.5, 0.0), 0.1, 0.15);
  const ReplanOutcome c = replanner_->update(k + 2, "");
  ASSERT_TRUE(c.emitted) << c.message;
  replanner_->rejected(b.id);  // no longer the current one: ignored
  replanner_->rejected(c.id);
  ASSERT_TRUE(replanner_->hasTrajectory());
  EXPECT_EQ(replanner_->trajectory().start_index, played.start_index);
  EXPECT_EQ(replanner_->trajectory().samples.size(), played.samples.size());
  // The retry splices into what the controller plays: its first sample is the played one at its k0.
  const ReplanOutcome retry = replanner_->update(k + 4, "server rejected");
  ASSERT_TRUE(retry.emitted) << retry.message;
  const LowerBodyTrajectory& t = replanner_->trajectory();
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(t.samples.front().q[i], played.at(t.start_index).q[i], 1e-9) << i;
}

// Bad input mid-walk (item 7): a clear status, nothing unsafe emitted: the current trajectory kept or a stop.
TEST_F(ReplannerTest, ANonFiniteOrCollidingGoalMidWalkStopsWithAReason) {
  replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const int64_t k = replanner_->trajectory().timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  replanner_->setGoal(Pose2D(NAN, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome nan_goal = replanner_->update(k, "goal");
  EXPECT_EQ(nan_goal.plan_status, PlanStatus::kInvalidInput);
  EXPECT_FALSE(nan_goal.message.empty());
  EXPECT_EQ(replanner_->state(), ReplannerState::kFailed);
  ASSERT_TRUE(nan_goal.emitted);  // towards no valid goal: stop before the first uncommitted step
  EXPECT_TRUE(nan_goal.stop);
  EXPECT_LE(replanner_->trajectory().timing.size(), static_cast<size_t>(u) + 1);
  EXPECT_TRUE(replanner_->pending().empty());
  // Then a goal inside an obstacle: still failed, with the reason, and no new walk.
  checker_->boxes.push_back(block(1.9, -0.3, 2.1, 0.3));
  replanner_->setGoal(Pose2D(2.0, 0.0, 0.0), 0.1, 0.15);
  const ReplanOutcome blocked = replanner_->update(k + 4, "goal");
  EXPECT_EQ(blocked.plan_status, PlanStatus::kGoalInvalid);
  EXPECT_NE(blocked.message.find("goal"), std::string::npos) << blocked.message;
  EXPECT_FALSE(blocked.emitted && !blocked.stop);
  EXPECT_EQ(replanner_->state(), ReplannerState::kFailed);
}

// Something lands on the last committed step while the step before it swings: that step's lift-off is still more
// than the server margin away, so it is changed there (the earliest splice the server accepts), not walked into.
TEST_F(ReplannerTest, AnObstacleOnACommittedStepIsAvoidedFromThatStep) {
  replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  const int64_t k = before.timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  ASSERT_EQ(u, 3);
  const Footstep landing = replanner_->plannedStep(u - 1).foot;
  checker_->boxes.push_back(
      block(landing.pose.x - 0.05, landing.pose.y - 0.05, landing.pose.x + 0.05, landing.pose.y + 0.05));
  const ReplanOutcome o = replanner_->update(k, "obstacle teleported");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_EQ(o.committed_invalid, u - 1);
  EXPECT_TRUE(o.committed_saved);
  EXPECT_FALSE(o.committed_lost) << o.message;
  EXPECT_EQ(replanner_->committedSaved(), 1u);
  EXPECT_NE(o.reason.find("committed step 2"), std::string::npos) << o.reason;
  const LowerBodyTrajectory& after = replanner_->trajectory();
  // Spliced before the lift-off of step 2, continuous with the trajectory the controller plays.
  ASSERT_TRUE(before.contains(after.start_index));
  EXPECT_GT(after.start_index, k);
  EXPECT_LE(after.start_index, before.timing[u - 1].swing_begin);
  for (int q = 0; q < 12; ++q) EXPECT_NEAR(after.samples[0].q[q], before.at(after.start_index).q[q], 1e-9);
  // Steps 0 and 1 are kept; from step 2 on every landing avoids the block.
  for (int j = 0; j < u - 1; ++j)
    EXPECT_EQ(after.footsteps[static_cast<size_t>(j) + 2].pose.x, before.footsteps[static_cast<size_t>(j) + 2].pose.x);
  for (int j = u - 1; j < replanner_->plannedStepCount(); ++j)
    EXPECT_TRUE(checker_->placement(replanner_->plannedStep(j).foot).valid()) << "step " << j;
  if (!o.stop) {
    const Pose2D c = finalCentre();
    EXPECT_LE(std::hypot(c.x - 3.0, c.y), 0.1);
  }
}

// Too late to change a committed step (its lift-off within the server margin), or its swing under way: the robot
// will take it, and the replanner says so, once.
TEST_F(ReplannerTest, ACommittedStepThatCannotBeChangedIsReportedLostOnce) {
  replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  const int64_t k = before.timing[2].swing_begin - 5;  // 25 ms before the lift-off of step 2 (margin: 100 ms)
  ASSERT_EQ(replanner_->stepInProgress(k), 2);
  const Footstep landing = replanner_->plannedStep(2).foot;
  checker_->boxes.push_back(
      block(landing.pose.x - 0.05, landing.pose.y - 0.05, landing.pose.x + 0.05, landing.pose.y + 0.05));
  ReplanOutcome o = replanner_->update(k, "obstacle moved");
  EXPECT_EQ(o.committed_invalid, 2);
  EXPECT_TRUE(o.committed_lost);
  EXPECT_FALSE(o.committed_saved);
  EXPECT_NE(o.message.find("too late"), std::string::npos) << o.message;
  EXPECT_EQ(replanner_->committedLost(), 1u);
  // The same step, later in its swing: reported again in the outcome, counted once.
  o = replanner_->update(before.timing[2].swing_begin + 20, "periodic");
  EXPECT_EQ(o.committed_invalid, 2);
  EXPECT_TRUE(o.committed_lost);
  EXPECT_NE(o.message.find("swing is under way"), std::string::npos) << o.message;
  EXPECT_EQ(replanner_->committedLost(), 1u);
  EXPECT_EQ(replanner_->committedSaved(), 0u);
}

// Walking to a goal beyond the gait horizon until the first walk-on: returns its cycle; `played`: the trajectory the
// controller plays before the walk-on's first sample.
int64_t walkUntilAWalkOn(Replanner* replanner, LowerBodyTrajectory* played) {
  replanner->setGoal(Pose2D(4.0, 0.0, 0.0), 0.1, 0.15);  // beyond the gait horizon: the walk goes on by walk-ons
  EXPECT_TRUE(replanner->update(0, "").emitted);
  *played = replanner->trajectory();
  for (int64_t k = 40; k < 200 * 40; k += 40) {
    const LowerBodyTrajectory before = replanner->trajectory();
    if (replanner->update(k, "periodic").emitted) {
      *played = before;
      return k;
    }
  }
  return -1;
}

// A walk-on spliced from after the lift-off of the last committed step starts later than a change of that step must:
// until its first sample the controller plays the trajectory before it, and the change is spliced into that one. With
// `later_plans` more plans emitted after the walk-on (each from after that lift-off too), the change still goes into
// the trajectory the controller plays there, the one before them all.
void expectCommittedStepChangedInThePlayedTrajectory(Replanner* replanner, GridStepChecker* checker, int later_plans) {
  LowerBodyTrajectory played;
  const int64_t kw = walkUntilAWalkOn(replanner, &played);
  ASSERT_GE(kw, 0) << "no walk-on";
  const LowerBodyTrajectory walk_on = replanner->trajectory();
  const int c = replanner->firstUncommitted(kw) - 1;  // the last committed step
  ASSERT_GT(walk_on.start_index, kw + 20);
  ASSERT_LT(walk_on.timing[static_cast<size_t>(c)].swing_begin, walk_on.start_index);
  for (int i = 1; i <= later_plans; ++i) {  // new goals a little aside: plans spliced from the same uncommitted step
    replanner->setGoal(Pose2D(4.0, 0.02 * i, 0.0), 0.1, 0.15);
    ASSERT_TRUE(replanner->update(kw + i, "goal changed").emitted);
    ASSERT_GT(replanner->trajectory().start_index, walk_on.timing[static_cast<size_t>(c)].swing_begin);
  }
  const Footstep landing = replanner->plannedStep(c).foot;
  checker->boxes.push_back(
      block(landing.pose.x - 0.05, landing.pose.y - 0.05, landing.pose.x + 0.05, landing.pose.y + 0.05));
  const int64_t k = kw + later_plans + 5;
  const ReplanOutcome o = replanner->update(k, "obstacle teleported");
  ASSERT_EQ(o.committed_invalid, c);
  ASSERT_TRUE(o.committed_saved) << o.message;
  EXPECT_FALSE(o.committed_lost) << o.message;
  const LowerBodyTrajectory& after = replanner->trajectory();
  // Spliced into the trajectory the controller plays before the walk-on, before the lift-off of step c.
  EXPECT_LT(after.start_index, walk_on.start_index);
  EXPECT_GT(after.start_index, k);
  ASSERT_TRUE(played.contains(after.start_index));
  for (int q = 0; q < 12; ++q) EXPECT_NEAR(after.samples[0].q[q], played.at(after.start_index).q[q], 1e-9);
  for (int j = c; j < replanner->plannedStepCount(); ++j)
    EXPECT_TRUE(checker->placement(replanner->plannedStep(j).foot).valid()) << "step " << j;
}

TEST_F(ReplannerTest, ACommittedStepIsChangedBeforeAWalkOnThatStartsAfterIt) {
  expectCommittedStepChangedInThePlayedTrajectory(replanner_.get(), checker_.get(), 0);
}

TEST_F(ReplannerTest, ACommittedStepIsChangedBeforeSeveralPlansThatStartAfterIt) {
  expectCommittedStepChangedInThePlayedTrajectory(replanner_.get(), checker_.get(), 3);
}

// ---- Warning time: from the first update that found a collision to the collision's time. ----

// A block lands on an uncommitted step: the reaction's warning runs from that update to the step's lift-off (the map
// says no more of when the step meets it), and it is given once, not again by the updates after it.
TEST_F(ReplannerTest, AReactionToABlockedStepHasTheWarningUpToItsLiftOff) {
  LowerBodyTrajectory before;
  int64_t k = 0;
  int u = 0;
  const ReplanOutcome o = blockUncommittedStep(&before, &k, &u);
  ASSERT_TRUE(o.emitted) << o.message;
  ASSERT_EQ(o.invalid_step, u + 1);
  EXPECT_NEAR(o.warning_time_s, (before.timing[static_cast<size_t>(u) + 1].swing_begin - k) * before.dt, 1e-9);
  EXPECT_NE(o.reason.find("warning"), std::string::npos) << o.reason;
  EXPECT_EQ(replanner_->warningTimeSamples(), 1u);
  const ReplanOutcome later = replanner_->update(k + 4, "periodic");
  EXPECT_TRUE(std::isnan(later.warning_time_s));
  EXPECT_EQ(replanner_->warningTimeSamples(), 1u);
}

// A checker that predicts a moving obstacle on one landing from a given time on: a timed check of a step landing there
// and lifting off then says the collision begins `after` s after its lift-off; untimed checks (the search's) see no
// obstacle.
class PredictingStepChecker : public GridStepChecker {
 public:
  using GridStepChecker::GridStepChecker;
  Footstep target;
  double from = 0.0, after = 0.3;  // s
  StepValidity checkStepAt(const Footstep& support, int previous, int action, double lift_off) const override {
    const Footstep l = landing(support, action);
    if (l.side == target.side && std::hypot(l.pose.x - target.pose.x, l.pose.y - target.pose.y) < 1e-6 &&
        lift_off >= from) {
      StepValidity v{StepStatus::kMovingObstacle, -1};
      v.collision_after_s = after;
      return v;
    }
    return checkStep(support, previous, action);
  }
};

// The prediction finds a collision on a committed step, ahead of its lift-off: the change sent there has the warning
// from that update to the predicted collision, the step's lift-off plus the piece's begin.
TEST_F(ReplannerTest, AReactionToAPredictedCollisionHasTheWarningUpToThePredictedTime) {
  auto predicting = std::make_shared<PredictingStepChecker>(
      Eigen::AlignedBox2d(Eigen::Vector2d(-3, -3), Eigen::Vector2d(6, 3)), 0.20, 0.20);
  checker_ = predicting;
  restart();
  const double dt = generator_->parameters().dt;
  replanner_->setCycleClock([dt](int64_t k) { return k * dt; });
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  const int64_t k = before.timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  predicting->target = replanner_->plannedStep(u - 1).foot;  // the last committed step
  predicting->from = 0.0;
  const ReplanOutcome o = replanner_->update(k, "obstacles moved");
  ASSERT_TRUE(o.emitted) << o.message;
  ASSERT_EQ(o.committed_invalid, u - 1);
  ASSERT_TRUE(o.committed_saved) << o.message;
  const int64_t collision = before.timing[static_cast<size_t>(u) - 1].swing_begin + std::lround(predicting->after / dt);
  EXPECT_NEAR(o.warning_time_s, (collision - k) * dt, 1e-9);
  EXPECT_EQ(replanner_->warningTimeSamples(), 1u);
}

// ---- Measured stance: planning from rest starts where the robot really stands. ----

class ReanchorTest : public ReplannerTest {
 protected:
  // Walks to `goal` in one trajectory (no pending steps) and returns its end; the model's final stance in `l`, `r`.
  int64_t walk(const Pose2D& goal, Footstep* l, Footstep* r) {
    replanner_->setGoal(goal, 0.1, 0.15);
    const ReplanOutcome o = replanner_->update(0, "");
    EXPECT_TRUE(o.emitted) << o.message;
    EXPECT_TRUE(replanner_->pending().empty());
    walk_ = replanner_->trajectory();
    finalStance(walk_, l, r);
    return walk_.endIndex();
  }
  // Where trajectory `t` leaves the feet.
  static void finalStance(const LowerBodyTrajectory& t, Footstep* l, Footstep* r) {
    Footstep last[2] = {t.footsteps[0], t.footsteps[1]};
    for (size_t j = 2; j < t.footsteps.size(); ++j) last[static_cast<int>(t.footsteps[j].side)] = t.footsteps[j];
    *l = last[0];
    *r = last[1];
  }
  // The model's stance `l`, `r` moved rigidly so that its feet centre is `centre`.
  static void movedTo(const Pose2D& centre, Footstep* l, Footstep* r) {
    Footstep ml = *l, mr = *r;
    stanceAround(centre, 0.19, l, r);  // any stance centred there: reanchoredStance keeps the placement
    reanchoredStance(ml, mr, *l, *r, l, r);
  }
  LowerBodyTrajectory walk_;
};

// The wall-clock demo's case: the walk ends 15 cm and 0.1 rad off its plan, outside the goal tolerance. The model
// is re-anchored on the measured feet and a correction walk goes out from there: same joints as the robot holds,
// base where the robot stands, ending at the goal.
TEST_F(ReanchorTest, ADriftedEndOfWalkIsReanchoredAndCorrected) {
  Footstep l, r;
  const int64_t k_end = walk(Pose2D(1.0, 0.0, 0.0), &l, &r);
  const Pose2D c = feetCentre(l, r);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(c.x + 0.02, c.y - 0.15, c.yaw + 0.1), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome o = replanner_->update(k_end, "periodic");
  EXPECT_TRUE(o.reanchored);
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_FALSE(o.stop);
  EXPECT_EQ(replanner_->reanchors(), 1u);
  EXPECT_NE(o.reason.find("re-anchored at rest: measured stance 15.1 cm / 0.100 rad off the plan's; correction walk"),
            std::string::npos)
      << o.reason;
  EXPECT_EQ(replanner_->state(), ReplannerState::kExecuting);
  const LowerBodyTrajectory& t = replanner_->trajectory();
  EXPECT_GE(t.start_index, k_end);
  EXPECT_NEAR(t.footsteps[0].pose.x, ql.pose.x, 1e-9);
  EXPECT_NEAR(t.footsteps[1].pose.y, qr.pose.y, 1e-9);
  EXPECT_NEAR(wrapAngle(t.footsteps[0].pose.yaw - ql.pose.yaw), 0.0, 1e-9);
  // What the server checks at k0: the joints continue the held posture within its 0.02 rad, the base moved by the
  // drift (15.1 cm, less what the heading change turns the standing posture's base offset by).
  const LowerBodySample& held = walk_.samples.back();
  for (int q = 0; q < 12; ++q) EXPECT_NEAR(t.samples.front().q[q], held.q[q], 0.02) << q;
  EXPECT_NEAR((t.samples.front().base.translation() - held.base.translation()).head<2>().norm(), 0.151, 0.01);
  const Pose2D end = finalCentre();
  EXPECT_LE(std::hypot(end.x - 1.0, end.y), 0.1);
  EXPECT_LE(std::abs(end.yaw), 0.15);
  // The correction walk's own end, measured where it was planned: nothing more to do.
  Footstep el, er;
  finalStance(t, &el, &er);
  replanner_->setMeasuredStance(el, er);
  const ReplanOutcome done = replanner_->update(t.endIndex(), "periodic");
  EXPECT_FALSE(done.emitted);
  EXPECT_FALSE(done.reanchored);
  EXPECT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  EXPECT_EQ(replanner_->reanchors(), 1u);
}

TEST_F(ReanchorTest, DriftBelowTheThresholdKeepsTheModel) {
  Footstep l, r;
  const int64_t k_end = walk(Pose2D(1.0, 0.0, 0.0), &l, &r);
  const Pose2D c = feetCentre(l, r);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(c.x + 0.02, c.y + 0.01, c.yaw + 0.03), &ql, &qr);  // 2.2 cm, 0.03 rad
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome o = replanner_->update(k_end, "periodic");
  EXPECT_FALSE(o.reanchored);
  EXPECT_FALSE(o.emitted);
  EXPECT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  EXPECT_DOUBLE_EQ(replanner_->stanceLeft().pose.x, l.pose.x);
  EXPECT_EQ(replanner_->reanchors(), 0u);
}

// Off the plan, but still within the goal tolerance: the model follows the robot, and it stays.
TEST_F(ReanchorTest, DriftWithinTheGoalToleranceReanchorsWithoutWalking) {
  Footstep l, r;
  const Pose2D goal(1.0, 0.0, 0.0);
  const int64_t k_end = walk(goal, &l, &r);
  const Pose2D c = feetCentre(l, r);
  // 5 cm from the goal, on the other side of it from the model's stance: more than 3 cm from the model.
  Eigen::Vector2d away(goal.x - c.x, goal.y - c.y);
  away = away.norm() > 1e-6 ? Eigen::Vector2d(away.normalized()) : Eigen::Vector2d(1.0, 0.0);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(goal.x + 0.05 * away.x(), goal.y + 0.05 * away.y(), c.yaw), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome o = replanner_->update(k_end, "periodic");
  EXPECT_TRUE(o.reanchored) << o.message;
  EXPECT_FALSE(o.emitted);
  EXPECT_FALSE(o.replanned);
  EXPECT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  EXPECT_NEAR(replanner_->stanceLeft().pose.x, ql.pose.x, 1e-9);
  EXPECT_EQ(replanner_->reanchors(), 1u);
}

// A measurement far off (a localization jump, wrong frames) or with the feet not where the joints hold them is not a
// drift of the stance: it is reported and counted, and the model is kept.
TEST_F(ReanchorTest, AnUnbelievableMeasurementIsNotUsed) {
  Footstep l, r;
  const int64_t k_end = walk(Pose2D(1.0, 0.0, 0.0), &l, &r);
  const Pose2D c = feetCentre(l, r);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(c.x + 0.8, c.y, c.yaw), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  ReplanOutcome o = replanner_->update(k_end, "periodic");
  EXPECT_FALSE(o.reanchored);
  EXPECT_FALSE(o.emitted);
  EXPECT_NE(o.message.find("80.0 cm / 0.000 rad off the plan's"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("not believed"), std::string::npos) << o.message;
  EXPECT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  ql = l;
  qr = r;
  ql.pose = l.pose.compose(Pose2D(0.14, 0.0, 0.0));  // the left foot alone 14 cm ahead: 7 cm off the placement
  replanner_->setMeasuredStance(ql, qr);
  o = replanner_->update(k_end + 10, "periodic");
  EXPECT_FALSE(o.reanchored);
  EXPECT_NE(o.message.find("with the feet 7.0 cm off the planned placement"), std::string::npos) << o.message;
  EXPECT_EQ(replanner_->measurementsRefused(), 2u);
  EXPECT_EQ(replanner_->reanchors(), 0u);
}

// While walking, the plan is followed as planned: the measurement is for planning from rest.
TEST_F(ReanchorTest, TheMeasurementIsNotUsedWhileWalking) {
  Footstep l, r;
  walk(Pose2D(1.0, 0.0, 0.0), &l, &r);
  const int64_t k = walk_.timing[1].swing_begin + 10;
  Footstep ql = walk_.footsteps[0], qr = walk_.footsteps[1];
  movedTo(Pose2D(0.2, 0.2, 0.2), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome o = replanner_->update(k, "periodic");
  EXPECT_FALSE(o.reanchored);
  EXPECT_FALSE(o.emitted);
  EXPECT_EQ(replanner_->reanchors(), 0u);
}

// At rest after the goal was reached: a push (or a slow slide) that carries the robot out of the tolerance is
// corrected, and a new goal is planned from where the robot stands.
TEST_F(ReanchorTest, AtRestAfterTheGoalAPushIsCorrectedAndANewGoalStartsFromTheMeasuredFeet) {
  Footstep l, r;
  const int64_t k_end = walk(Pose2D(1.0, 0.0, 0.0), &l, &r);
  ASSERT_FALSE(replanner_->update(k_end, "periodic").emitted);  // no measurement: the model says reached
  ASSERT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  const Pose2D c = feetCentre(l, r);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(c.x - 0.2, c.y, c.yaw), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome push = replanner_->update(k_end + 400, "periodic");
  EXPECT_TRUE(push.reanchored);
  ASSERT_TRUE(push.emitted) << push.message;
  EXPECT_NE(push.reason.find("correction walk"), std::string::npos) << push.reason;
  EXPECT_NEAR(replanner_->trajectory().footsteps[0].pose.x, ql.pose.x, 1e-9);

  // Walked, then the robot stands again (measured where planned) and gets a new goal after sliding 10 cm.
  const LowerBodyTrajectory correction = replanner_->trajectory();
  Footstep last[2];
  finalStance(correction, &last[0], &last[1]);
  replanner_->setMeasuredStance(last[0], last[1]);
  ASSERT_FALSE(replanner_->update(correction.endIndex(), "periodic").emitted);
  ASSERT_EQ(replanner_->state(), ReplannerState::kGoalReached);
  const Pose2D c2 = feetCentre(last[0], last[1]);
  ql = last[0];
  qr = last[1];
  movedTo(Pose2D(c2.x, c2.y + 0.1, c2.yaw), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  replanner_->setGoal(Pose2D(1.0, 0.8, 1.0), 0.1, 0.15);
  const ReplanOutcome o = replanner_->update(correction.endIndex() + 100, "goal changed");
  EXPECT_TRUE(o.reanchored);
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_NE(o.reason.find("; goal changed"), std::string::npos) << o.reason;
  EXPECT_NEAR(replanner_->trajectory().footsteps[1].pose.y, qr.pose.y, 1e-9);
  EXPECT_EQ(replanner_->reanchors(), 2u);
}

// A drift below the threshold that still carries the stance out of the goal tolerance (the plan ends near its edge)
// re-anchors: the goal counts as reached only where the robot really stands.
TEST_F(ReanchorTest, ADriftBelowTheThresholdThatMissesTheGoalIsCorrected) {
  params_.reanchor_xy = 0.05;  // above the drift below, whatever the plan's end within its 2 cm
  replanner_ = std::make_unique<Replanner>(checker_, generator_, planner_, params_, [this] { return clock_; });
  Footstep sl, sr;
  stanceAround(Pose2D(0, 0, 0), 0.19, &sl, &sr);
  replanner_->setStance(sl, sr);
  const Pose2D goal(1.0, 0.0, 0.0);
  replanner_->setGoal(goal, 0.04, 0.15);  // planned to 2 cm
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  walk_ = replanner_->trajectory();
  Footstep l, r;
  finalStance(walk_, &l, &r);
  const Pose2D c = feetCentre(l, r);
  ASSERT_LE(std::hypot(c.x - goal.x, c.y - goal.y), 0.02 + 1e-9);
  // 4.5 cm from the goal, on the model's side of it: at most 4.5 cm from the model's stance.
  Eigen::Vector2d dir(c.x - goal.x, c.y - goal.y);
  dir = dir.norm() > 1e-6 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(1.0, 0.0);
  Footstep ql = l, qr = r;
  movedTo(Pose2D(goal.x + 0.045 * dir.x(), goal.y + 0.045 * dir.y(), c.yaw), &ql, &qr);
  replanner_->setMeasuredStance(ql, qr);
  const ReplanOutcome o = replanner_->update(walk_.endIndex(), "periodic");
  EXPECT_TRUE(o.reanchored);
  EXPECT_NE(o.reason.find("out of the goal tolerance; correction walk"), std::string::npos) << o.reason;
  ASSERT_TRUE(o.emitted) << o.message;
  const Pose2D end = finalCentre();
  EXPECT_LE(std::hypot(end.x - goal.x, end.y - goal.y), 0.04);
}

TEST(ReplannerParameters, ReanchorThresholdsAreValidated) {
  ReplannerParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error)) << error;
  p.reanchor_xy = 0.0;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("reanchor_xy"), std::string::npos) << error;
  p = ReplannerParameters();
  p.reanchor_max_xy = 0.5 * p.reanchor_xy;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("reanchor_max_xy"), std::string::npos) << error;
  p = ReplannerParameters();
  p.reanchor_max_feet_mismatch = std::nan("");
  EXPECT_FALSE(p.validate(&error));
}

}  // namespace
}  // namespace replan
