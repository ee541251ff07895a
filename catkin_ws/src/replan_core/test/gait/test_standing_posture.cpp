// The standing posture shared by the controller (its rest posture) and the simulator (its start state).
#include <gtest/gtest.h>

#include "replan_core/gait/standing_posture.h"

using namespace replan;

TEST(StandingPosture, SolesFlatAtTheStanceWithTheCoMOverTheFeetCentre) {
  for (const std::string name : {"hrp2c", "mini_biped"}) {
    std::string error;
    auto robot = loadRobotShared(name, &error);
    ASSERT_TRUE(robot) << error;
    const Pose2D centre(0.5, -0.2, 0.7);
    StandingPosture posture;
    ASSERT_TRUE(solveStandingPosture(*robot, centre, &posture, &error)) << error;
    for (int s = 0; s < 2; ++s) {
      const Pose2D expected =
          centre.compose(Pose2D(0.0, sideSign(static_cast<Side>(s)) * 0.5 * robot->config.feet_separation, 0.0));
      const Eigen::Isometry3d sole = posture.base * robot->legs[s].forward(posture.legs[s]);
      EXPECT_NEAR((sole.translation() - expected.toIsometry(0.0).translation()).norm(), 0.0, 1e-6) << name << s;
      // Flat: the sole's z axis is the world's, and its yaw is the centre's.
      EXPECT_NEAR(sole.linear().col(2).z(), 1.0, 1e-9) << name << s;
      EXPECT_NEAR(std::atan2(sole.linear()(1, 0), sole.linear()(0, 0)), centre.yaw, 1e-6) << name << s;
      EXPECT_TRUE(robot->legs[s].withinLimits(posture.legs[s])) << name << s;
    }
    EXPECT_NEAR((posture.com.head<2>() - centre.position()).norm(), 0.0, 1e-6) << name;
    EXPECT_NEAR(posture.base.translation().z(), robot->config.standing_waist_height, 1e-12) << name;
    // The base is upright and faces the centre's yaw.
    EXPECT_NEAR(posture.base.linear().col(2).z(), 1.0, 1e-12) << name;
    // The CoM shift is a small correction (the upper body's posture), not a stance change.
    EXPECT_LT((posture.base.translation().head<2>() - centre.position()).norm(), 0.05) << name;
  }
}

TEST(StandingPosture, AWaistAboveTheLegsReachIsRefusedWithAReason) {
  std::string error;
  Robot robot;
  ASSERT_EQ(loadRobot("hrp2c", &robot, &error), ConfigStatus::kOk) << error;
  robot.config.standing_waist_height = 1.5;  // legs are 0.6 m long
  StandingPosture posture;
  posture.com = Eigen::Vector3d(7.0, 7.0, 7.0);
  EXPECT_FALSE(solveStandingPosture(robot, Pose2D(), &posture, &error));
  EXPECT_NE(error.find("leg"), std::string::npos) << error;
  EXPECT_EQ(posture.com, Eigen::Vector3d(7.0, 7.0, 7.0));  // untouched on failure
}
