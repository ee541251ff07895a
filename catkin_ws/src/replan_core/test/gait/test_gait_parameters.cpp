// Gait parameters: defaults, ranges, robot overrides.
#include <gtest/gtest.h>

#include "replan_core/gait/gait_parameters.h"
#include "replan_core/gait/multibody_zmp.h"

using namespace replan;

TEST(GaitParameters, DefaultsAreValidAndRangesNameTheParameter) {
  GaitParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error)) << error;
  p.preview_horizon = 1.0;  // below the 1.6 s the issue requires
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("preview_horizon"), std::string::npos);
  p = GaitParameters();
  p.single_support = NAN;
  EXPECT_FALSE(p.validate(&error));
  p = GaitParameters();
  p.double_support = 0.1025;  // not a whole number of 5 ms cycles
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("double_support"), std::string::npos);
  p = GaitParameters();
  p.default_apex_height = 0.4;
  EXPECT_FALSE(p.validate(&error));
}

TEST(GaitParameters, RobotOverridesApplyAndUnknownKeysFail) {
  Robot robot;
  std::string error;
  ASSERT_EQ(loadRobot("hrp2c", &robot, &error), ConfigStatus::kOk) << error;
  robot.config.gait["single_support"] = 0.8;
  GaitParameters p;
  ASSERT_TRUE(GaitParameters::forRobot(robot, &p, &error)) << error;
  EXPECT_EQ(p.single_support, 0.8);
  robot.config.gait["swing_time"] = 0.8;
  EXPECT_FALSE(GaitParameters::forRobot(robot, &p, &error));
  EXPECT_NE(error.find("swing_time"), std::string::npos);
  robot.config.gait.erase("swing_time");
  robot.config.gait["final_settle"] = 0.1;
  EXPECT_FALSE(GaitParameters::forRobot(robot, &p, &error));
}

TEST(LinkMasses, AgreeWithTheModelAndGiveTheStaticZmp) {
  for (const char* name : {"hrp2c", "mini_biped"}) {
    Robot robot;
    std::string error;
    ASSERT_EQ(loadRobot(name, &robot, &error), ConfigStatus::kOk) << error;
    LinkMasses masses;
    ASSERT_TRUE(masses.build(robot, &error)) << error;
    EXPECT_NEAR(masses.totalMass(), robot.model.totalMass(), 1e-9);
    Vector6d ql, qr;
    ql << 0.1, 0.05, -0.4, 0.8, -0.3, 0.02;
    qr << -0.05, -0.02, -0.6, 1.1, -0.5, -0.03;
    Eigen::Isometry3d base = Pose2D(0.3, -0.2, 0.7).toIsometry(0.6);
    std::vector<Eigen::Isometry3d> poses;
    robot.model.forwardKinematics(base, robot.composeConfiguration(ql, qr), &poses);
    std::vector<Eigen::Vector3d> coms(masses.size());
    masses.linkComs(base, ql, qr, coms.data());
    const Eigen::Vector3d com = masses.centerOfMass(coms.data());
    EXPECT_LT((com - robot.model.centerOfMass(poses)).norm(), 1e-12) << name;
    // Standing still the multibody ZMP is the CoM's floor projection.
    const Eigen::Vector2d zmp = multibodyZmp(masses.masses(), coms.data(), coms.data(), coms.data(), 0.005);
    EXPECT_LT((zmp - com.head<2>()).norm(), 1e-12);
  }
}
