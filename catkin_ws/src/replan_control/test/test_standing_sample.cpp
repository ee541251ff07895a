// The posture the controller holds before its first trajectory must be the one the walking pattern generator
// starts from, or the server refuses every first trajectory as discontinuous.
#include <gtest/gtest.h>

#include "replan_control/standing_posture.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

TEST(StandingSample, MatchesTheFirstSampleOfAGeneratedWalk) {
  for (const std::string name : {"hrp2c", "mini_biped"}) {
    std::string error;
    auto robot = loadRobotShared(name, &error);
    ASSERT_TRUE(robot) << error;
    GaitParameters params;
    ASSERT_TRUE(GaitParameters::forRobot(*robot, &params, &error)) << error;
    WalkingPatternGenerator gait(robot, params);
    const Pose2D centre(0.4, -0.2, 0.3);
    control::ControlSample held;
    ASSERT_TRUE(control::standingSample(*robot, centre, &held, &error)) << error;

    const WalkState start = gait.standingState(centre);
    const Pose2D stance = start.feet[static_cast<int>(Side::kLeft)];
    Footstep step;
    step.side = Side::kLeft;
    step.pose = stance.compose(Pose2D(0.1, 0.0, 0.0));
    LowerBodyTrajectory walk;
    ASSERT_EQ(gait.generate(start, {step}, 0, &walk, &error), GaitStatus::kOk) << error;
    const LowerBodySample& first = walk.samples.front();
    // The server's default continuity tolerances: 0.02 rad per joint, 0.02 m of base position.
    for (int i = 0; i < 12; ++i) EXPECT_NEAR(first.q[i], held.q[i], 0.02) << name << " joint " << i;
    EXPECT_NEAR((first.base.translation() - held.base_position).norm(), 0.0, 0.02) << name;
  }
}
