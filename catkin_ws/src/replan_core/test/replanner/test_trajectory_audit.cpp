// The trajectory audit on real walks from the gait: free and colliding walks, jumps, step indices, splices.
#include <gtest/gtest.h>

#include <limits>

#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/replanner/trajectory_audit.h"

namespace replan {
namespace {

class TrajectoryAuditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    robot_ = loadRobotShared("hrp2c", &error);
    ASSERT_TRUE(robot_) << error;
    GaitParameters gait;
    ASSERT_TRUE(GaitParameters::forRobot(*robot_, &gait, &error)) << error;
    generator_ = std::make_shared<WalkingPatternGenerator>(robot_, gait);
    auto bodies = std::make_shared<RobotBodies>();
    ASSERT_TRUE(RobotBodies::fromRobot(robot_, bodies.get(), &error)) << error;
    bodies_ = bodies;
    // Three forward steps of 0.2 m from the origin.
    const double half = 0.5 * robot_->config.feet_separation;
    steps_ = {{Side::kLeft, Pose2D(0.2, half, 0.0), 0.05},
              {Side::kRight, Pose2D(0.4, -half, 0.0), 0.05},
              {Side::kLeft, Pose2D(0.4, half, 0.0), 0.05}};
    ASSERT_EQ(generator_->generate(generator_->standingState(Pose2D()), steps_, 100, &walk_, &error), GaitStatus::kOk)
        << error;
  }

  void addBox(const std::string& id, double x, double y, double z, double sx, double sy, double sz) {
    ObstacleUpdate u;
    std::string error;
    ASSERT_EQ(
        map_.setObstacle(id, ObstacleShape::box(sx, sy, sz), ObstaclePose::fromXyzRpy(x, y, z, 0, 0, 0), &u, &error),
        MapStatus::kOk)
        << error;
  }

  std::shared_ptr<const Robot> robot_;
  std::shared_ptr<WalkingPatternGenerator> generator_;
  std::shared_ptr<const RobotBodies> bodies_;
  std::vector<Footstep> steps_;
  LowerBodyTrajectory walk_;
  OccupancyMap map_;
  TrajectoryAuditParameters params_;
};

TEST_F(TrajectoryAuditTest, FreeWalkPasses) {
  addBox("far", 3.0, 0.0, 0.3, 0.4, 0.4, 0.6);
  TrajectoryAudit audit(bodies_, params_);
  const AuditResult r = audit.check(walk_, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kOk) << r.detail;
  EXPECT_EQ(audit.checked(), 1u);
}

TEST_F(TrajectoryAuditTest, BoxOnThePathCollides) {
  // A low box where the left foot lands at 0.4 m: the sole passes through it.
  addBox("block", 0.4, 0.5 * robot_->config.feet_separation, 0.05, 0.1, 0.1, 0.1);
  TrajectoryAudit audit(bodies_, params_);
  const AuditResult r = audit.check(walk_, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kCollides) << r.detail;
  EXPECT_EQ(audit.failures(AuditVerdict::kCollides), 1u);
}

TEST_F(TrajectoryAuditTest, SpliceContinuousWithTheTrajectoryInEffect) {
  TrajectoryAudit audit(bodies_, params_);
  ASSERT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  // Replan from the middle of the walk on: the same first steps, then a shorter last one.
  std::vector<Footstep> rest = {steps_[1], steps_[2]};
  rest[1].pose.x = 0.3;
  LowerBodyTrajectory replanned;
  std::string error;
  const int64_t k0 = walk_.timing[1].double_support_begin;
  ASSERT_EQ(generator_->splice(walk_, k0, rest, &replanned, &error), GaitStatus::kOk) << error;
  const AuditResult r = audit.check(replanned, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kOk) << r.detail;
}

TEST_F(TrajectoryAuditTest, JointOffsetAtTheSpliceIsDiscontinuous) {
  TrajectoryAudit audit(bodies_, params_);
  ASSERT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  LowerBodyTrajectory other;
  std::string error;
  const int64_t k0 = walk_.timing[1].double_support_begin;
  ASSERT_EQ(generator_->splice(walk_, k0, {steps_[1], steps_[2]}, &other, &error), GaitStatus::kOk) << error;
  for (auto& s : other.samples) s.q[3] += 0.05;  // a knee off by 0.05 rad everywhere: smooth, but not where it was
  const AuditResult r = audit.check(other, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kDiscontinuous) << r.detail;
}

// After the walk the planner may re-anchor on where the robot really stands: a new walk from rest whose base starts
// away from the held one is continuous; the same offset in the middle of the walk is not.
TEST_F(TrajectoryAuditTest, AWalkFromRestMayStartWhereTheRobotReallyStands) {
  TrajectoryAudit audit(bodies_, params_);
  ASSERT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  const Pose2D drifted(0.45, -0.1, 0.1);  // the feet centre 0.1 m and 0.1 rad off the walk's end (0.4, 0, 0)
  std::vector<Footstep> steps = {
      {Side::kLeft, drifted.compose(Pose2D(0.2, 0.5 * robot_->config.feet_separation, 0)), 0.05}};
  LowerBodyTrajectory from_rest, mid_walk;
  std::string error;
  ASSERT_EQ(generator_->generate(generator_->standingState(drifted), steps, walk_.endIndex() + 20, &from_rest, &error),
            GaitStatus::kOk)
      << error;
  mid_walk = from_rest;
  mid_walk.start_index = walk_.timing[1].double_support_begin;
  AuditResult r = audit.check(from_rest, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kOk) << r.detail;
  TrajectoryAudit other(bodies_, params_);
  ASSERT_EQ(other.check(walk_, map_).verdict, AuditVerdict::kOk);
  r = other.check(mid_walk, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kDiscontinuous) << r.detail;
  // Turned beyond the rest tolerance (0.6 rad), from rest: not a drift.
  const Pose2D turned(0.4, 0.0, 0.6);
  steps = {{Side::kLeft, turned.compose(Pose2D(0.2, 0.5 * robot_->config.feet_separation, 0)), 0.05}};
  LowerBodyTrajectory spun;
  ASSERT_EQ(generator_->generate(generator_->standingState(turned), steps, walk_.endIndex() + 20, &spun, &error),
            GaitStatus::kOk)
      << error;
  TrajectoryAudit third(bodies_, params_);
  ASSERT_EQ(third.check(walk_, map_).verdict, AuditVerdict::kOk);
  r = third.check(spun, map_);
  EXPECT_EQ(r.verdict, AuditVerdict::kDiscontinuous) << r.detail;
  EXPECT_NE(r.detail.find("0.6 rad"), std::string::npos) << r.detail;
}

TEST_F(TrajectoryAuditTest, StartBeforeTheTrajectoryInEffectRewritesThePast) {
  TrajectoryAudit audit(bodies_, params_);
  ASSERT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  LowerBodyTrajectory earlier = walk_;
  earlier.start_index -= 10;
  EXPECT_EQ(audit.check(earlier, map_).verdict, AuditVerdict::kRewritesPast);
}

TEST_F(TrajectoryAuditTest, JumpInsideATrajectory) {
  LowerBodyTrajectory t = walk_;
  for (size_t i = t.samples.size() / 2; i < t.samples.size(); ++i) t.samples[i].base.translation().x() += 0.05;
  TrajectoryAudit audit(bodies_, params_);
  EXPECT_EQ(audit.check(t, map_).verdict, AuditVerdict::kJump);
}

TEST_F(TrajectoryAuditTest, StepIndexMustNotGoBackOrSkip) {
  LowerBodyTrajectory back = walk_, skip = walk_;
  int max_step = -1;
  for (const auto& s : walk_.samples) max_step = std::max(max_step, s.step_index);
  ASSERT_GE(max_step, 1);
  back.samples.back().step_index = 0;
  for (auto& s : skip.samples) {
    if (s.step_index == max_step) s.step_index = max_step + 1;
  }
  TrajectoryAudit a(bodies_, params_), b(bodies_, params_);
  EXPECT_EQ(a.check(back, map_).verdict, AuditVerdict::kStepIndexBackwards);
  EXPECT_EQ(b.check(skip, map_).verdict, AuditVerdict::kStepIndexBackwards);
}

TEST_F(TrajectoryAuditTest, NonFiniteIsMalformedAndNotTakenIntoEffect) {
  TrajectoryAudit audit(bodies_, params_);
  ASSERT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  LowerBodyTrajectory bad = walk_;
  bad.start_index -= 50;  // would rewrite the past, but malformed comes first
  bad.samples[5].q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(audit.check(bad, map_).verdict, AuditVerdict::kMalformed);
  // The trajectory in effect is still the walk: its own replay is continuous.
  EXPECT_EQ(audit.check(walk_, map_).verdict, AuditVerdict::kOk);
  EXPECT_EQ(audit.failures(AuditVerdict::kMalformed), 1u);
}

TEST(TrajectoryAuditParameters, RejectsBadValues) {
  TrajectoryAuditParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error));
  p.period = 0.0;
  EXPECT_FALSE(p.validate(&error));
  p = TrajectoryAuditParameters();
  p.splice_joint_tolerance = -1.0;
  EXPECT_FALSE(p.validate(&error));
  p = TrajectoryAuditParameters();
  p.rest_base_tolerance = 0.5 * p.splice_base_tolerance;
  EXPECT_FALSE(p.validate(&error));
  p = TrajectoryAuditParameters();
  p.rest_base_turn_tolerance = 0.5 * p.splice_base_turn_tolerance;
  EXPECT_FALSE(p.validate(&error));
}

}  // namespace
}  // namespace replan
