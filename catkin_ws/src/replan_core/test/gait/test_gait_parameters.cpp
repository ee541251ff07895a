// Gait parameters: defaults, ranges, robot overrides, the timing stretched for the effort limits.
#include <gtest/gtest.h>

#include <cmath>

#include "replan_core/gait/gait_parameters.h"
#include "replan_core/gait/multibody_zmp.h"
#include "replan_core/gait/walking_pattern_generator.h"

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

// JVRC-1's URDF limits every joint to 100 N m; at hrp2c's timing its gait plans the stance knee near that. forRobot
// stretches its timing until a nominal walk plans within max_stance_effort; hrp2c's limits (150 to 300 N m) leave its
// timing as it is, and max_stance_effort 0 takes the timing as configured.
TEST(GaitParameters, ForRobotStretchesTheTimingUntilTheStanceLegPlansWithinItsEffortLimits) {
  const GaitParameters defaults;
  Robot hrp2c, jvrc1;
  std::string error;
  ASSERT_EQ(loadRobot("hrp2c", &hrp2c, &error), ConfigStatus::kOk) << error;
  ASSERT_EQ(loadRobot("jvrc1", &jvrc1, &error), ConfigStatus::kOk) << error;
  GaitParameters p;
  ASSERT_TRUE(GaitParameters::forRobot(hrp2c, &p, &error)) << error;
  EXPECT_EQ(p.single_support, defaults.single_support);
  EXPECT_EQ(p.double_support, defaults.double_support);
  ASSERT_TRUE(GaitParameters::forRobot(jvrc1, &p, &error)) << error;
  EXPECT_GT(p.single_support, defaults.single_support);
  EXPECT_LE(p.single_support, defaults.single_support * defaults.max_effort_slowdown + 1e-9);
  // One factor for both phases, to a cycle.
  EXPECT_NEAR(p.double_support / defaults.double_support, p.single_support / defaults.single_support,
              p.dt / defaults.double_support);
  EXPECT_TRUE(p.validate(&error)) << error;
  jvrc1.config.gait["max_stance_effort"] = 0.0;
  ASSERT_TRUE(GaitParameters::forRobot(jvrc1, &p, &error)) << error;
  EXPECT_EQ(p.single_support, defaults.single_support);
  jvrc1.config.gait["max_stance_effort"] = 1.5;
  EXPECT_FALSE(GaitParameters::forRobot(jvrc1, &p, &error));
  EXPECT_NE(error.find("max_stance_effort"), std::string::npos);
}

// The planned stance-leg torques of a walk fall as its timing is stretched (its accelerations with the square of the
// factor), towards the static torque of the bent stance leg; at rest in single support only the static part is left.
TEST(StanceEffortPeak, FallsWithTheTimingTowardsTheStaticTorque) {
  auto robot = loadRobotShared("jvrc1", nullptr);
  ASSERT_TRUE(robot);
  std::string error;
  LinkMasses masses;
  ASSERT_TRUE(masses.build(*robot, &error)) << error;
  double previous = 1e9;
  for (double factor : {1.0, 1.4, 2.0}) {
    GaitParameters p;
    p.max_stance_effort = 0.0;
    p.single_support = std::round(p.single_support * factor / p.dt) * p.dt;
    p.double_support = std::round(p.double_support * factor / p.dt) * p.dt;
    WalkingPatternGenerator gen(robot, p);
    std::vector<Footstep> steps;
    for (int i = 0; i < 6; ++i) {
      Footstep f;
      f.side = i % 2 ? Side::kRight : Side::kLeft;
      f.pose = Pose2D(0.2 * (i + 1), sideSign(f.side) * 0.5 * robot->config.feet_separation, 0.0);
      steps.push_back(f);
    }
    LowerBodyTrajectory walk;
    ASSERT_EQ(gen.generate(gen.standingState(Pose2D()), steps, 0, &walk, &error), GaitStatus::kOk) << error;
    const StanceEffortPeak peak = stanceEffortPeak(masses, *robot, walk);
    EXPECT_LT(peak.ratio, previous) << factor;
    EXPECT_GT(peak.torque, 0.0);
    EXPECT_GE(peak.joint, 0);
    previous = peak.ratio;
    // At rest on one leg, a sample held three times: the torques are gravity's alone, and no larger than the walk's.
    LowerBodyTrajectory still;
    still.dt = walk.dt;
    for (const LowerBodySample& s : walk.samples) {
      if (s.support != SupportPhase::kDouble) {
        still.samples.assign(3, s);
        break;
      }
    }
    const StanceEffortPeak rest = stanceEffortPeak(masses, *robot, still);
    EXPECT_GT(rest.ratio, 0.0);
    EXPECT_LE(rest.ratio, peak.ratio + 1e-9);
  }
}
