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
  // The landing of trajectory step j.
  const Footstep& step(int j) const { return replanner_->trajectory().footsteps[static_cast<size_t>(j) + 2]; }
  Pose2D finalCentre() const {
    const auto& f = replanner_->trajectory().footsteps;
    Footstep last[2] = {f[0], f[1]};
    for (size_t i = 2; i < f.size(); ++i) last[static_cast<int>(f[i].side)] = f[i];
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

TEST_F(ReplannerTest, AnObstacleOnAnUncommittedStepIsAvoidedAndCommittedStepsAreKept) {
  replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  const int64_t k = before.timing[1].swing_begin + 10;  // during step 1's swing
  const int u = replanner_->firstUncommitted(k);
  ASSERT_EQ(u, 3);
  // A block on the landing of step u + 1.
  const Footstep target = before.footsteps[static_cast<size_t>(u) + 3];
  checker_->boxes.push_back(block(target.pose.x - 0.1, target.pose.y - 0.1, target.pose.x + 0.1, target.pose.y + 0.1));
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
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
  for (size_t j = static_cast<size_t>(u); j < after.timing.size(); ++j) {
    EXPECT_TRUE(checker_->placement(after.footsteps[j + 2]).valid()) << "step " << j;
  }
  const Pose2D c = finalCentre();
  EXPECT_LE(std::hypot(c.x - 3.0, c.y), 0.1);
  EXPECT_EQ(replanner_->actions().size(), after.timing.size());
}

TEST_F(ReplannerTest, NoPlanMeansAStopWithTheFeetTogetherBeforeTheInvalidStep) {
  replanner_->setGoal(Pose2D(3.0, 0.0, 0.0), 0.1, 0.15);
  ASSERT_TRUE(replanner_->update(0, "").emitted);
  const LowerBodyTrajectory before = replanner_->trajectory();
  const int64_t k = before.timing[1].swing_begin + 10;
  const int u = replanner_->firstUncommitted(k);
  // A wall right after the committed steps, across the whole floor.
  const double x =
      std::max(before.footsteps[static_cast<size_t>(u) + 1].pose.x, before.footsteps[static_cast<size_t>(u)].pose.x) +
      0.2;
  checker_->boxes.push_back(block(x, -3.0, x + 0.1, 3.0, 2.0));
  const ReplanOutcome o = replanner_->update(k, "obstacle moved");
  ASSERT_TRUE(o.emitted) << o.message;
  EXPECT_TRUE(o.stop);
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

}  // namespace
}  // namespace replan
