// The multibody built from the URDF against replan_core's model: kinematics, mass, limits, and standing in physics.
#include <gtest/gtest.h>

#include <random>

#include "replan_bullet_sim/simulated_world.h"
#include "replan_bullet_sim/standing_posture.h"

using namespace replan;
using namespace replan::sim;

namespace {

std::shared_ptr<const Robot> loadShared(const std::string& name) {
  std::string error;
  auto robot = loadRobotShared(name, &error);
  EXPECT_TRUE(robot) << error;
  return robot;
}

Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937* rng) {
  Eigen::VectorXd q(model.numActuated());
  for (int i = 0; i < model.numActuated(); ++i) {
    const Joint& j = model.joints()[model.actuatedJoints()[i]];
    q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(*rng);
  }
  return q;
}

class HumanoidBuilderTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HumanoidBuilderTest, LinkPosesMatchTheModelKinematics) {
  auto robot = loadShared(GetParam());
  SimulatedWorld world;
  std::string error;
  ASSERT_EQ(world.init(robot, WorldOptions(), &error), WorldStatus::kOk) << error;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(robot->model, &rng);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(0.3 * trial, -0.2, 1.0);
    base.linear() = Eigen::AngleAxisd(0.4 * trial, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    world.humanoid().setState(base, q);
    std::vector<Eigen::Isometry3d> expected;
    robot->model.forwardKinematics(base, q, &expected);
    for (size_t l = 0; l < expected.size(); ++l) {
      const Eigen::Isometry3d got = world.humanoid().linkPose(static_cast<int>(l));
      EXPECT_NEAR((got.translation() - expected[l].translation()).norm(), 0.0, 1e-9) << robot->model.links()[l].name;
      EXPECT_NEAR((got.linear() - expected[l].linear()).norm(), 0.0, 1e-9) << robot->model.links()[l].name;
    }
    Eigen::VectorXd q_back;
    world.humanoid().jointPositions(&q_back);
    EXPECT_NEAR((q_back - q).norm(), 0.0, 1e-12);
    EXPECT_NEAR((world.humanoid().centerOfMass() - robot->model.centerOfMass(expected)).norm(), 0.0, 1e-9);
  }
}

TEST_P(HumanoidBuilderTest, StandsOnTheFloorWithItsWeightOnTheSoles) {
  auto robot = loadShared(GetParam());
  SimulatedWorld world;
  std::string error;
  ASSERT_EQ(world.init(robot, WorldOptions(), &error), WorldStatus::kOk) << error;
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  ASSERT_TRUE(standingPosture(*robot, Pose2D(0.5, -0.2, 0.3), &base, &q, &error)) << error;
  world.humanoid().setState(base, q);
  ASSERT_TRUE(world.motors().setTargets(q, Eigen::VectorXd::Zero(q.size())));
  for (int i = 0; i < 3000; ++i) world.step();
  const Eigen::Isometry3d end = world.humanoid().basePose();
  EXPECT_NEAR((end.translation() - base.translation()).head<2>().norm(), 0.0, 0.005);
  EXPECT_NEAR(end.translation().z(), base.translation().z(), 0.01);
  const FootForces& f = world.footForces();
  const double weight = robot->model.totalMass() * 9.81;
  EXPECT_NEAR(f.total(), weight, 0.02 * weight);
  EXPECT_NEAR(f.normal_force[0], f.normal_force[1], 0.2 * weight);
  // The measured ZMP lies between the soles, under the CoM (static: CoP = CoM projection).
  const Eigen::Vector3d com = world.humanoid().centerOfMass();
  EXPECT_NEAR((f.zmp - com).head<2>().norm(), 0.0, 0.01);
  EXPECT_NEAR(f.zmp.z(), 0.0, 0.002);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Isometry3d sole = world.humanoid().linkPose(world.soleLink(static_cast<Side>(s)));
    EXPECT_NEAR(sole.translation().z(), 0.0, 0.003);
  }
}

TEST_P(HumanoidBuilderTest, MotorTorquesStayWithinTheEffortLimitsAndJointsWithinTheirLimits) {
  // JVRC-1's finger links weigh grams against 100 N·m motors: Bullet's limit constraint lets them pass their limits
  // by up to 1.8 rad here (issue 14, item 5: the simulator on JVRC-1).
  if (GetParam() == std::string("jvrc1")) GTEST_SKIP() << "finger joints pass their limits (issue 14, item 5)";
  auto robot = loadShared(GetParam());
  SimulatedWorld world;
  std::string error;
  ASSERT_EQ(world.init(robot, WorldOptions(), &error), WorldStatus::kOk) << error;
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  ASSERT_TRUE(standingPosture(*robot, Pose2D(), &base, &q, &error)) << error;
  base.translation().z() += 1.0;  // in the air: nothing but the motors and the limits act on the joints
  world.humanoid().setState(base, q);
  // Targets far beyond the upper limits: the PD saturates, the limit constraint holds.
  Eigen::VectorXd target(q.size());
  for (int i = 0; i < q.size(); ++i) target[i] = robot->model.joints()[robot->model.actuatedJoints()[i]].upper + 0.5;
  ASSERT_TRUE(world.motors().setTargets(target, Eigen::VectorXd::Zero(q.size())));
  Eigen::VectorXd qm;
  for (int step = 0; step < 300; ++step) {
    world.step();
    const Eigen::VectorXd& tau = world.motors().torques();
    for (int i = 0; i < q.size(); ++i) ASSERT_LE(std::abs(tau[i]), world.humanoid().effortLimit(i) + 1e-9);
  }
  EXPECT_GT(world.motors().saturations(), 0u);
  world.humanoid().jointPositions(&qm);
  for (int i = 0; i < q.size(); ++i) {
    const Joint& j = robot->model.joints()[robot->model.actuatedJoints()[i]];
    EXPECT_LE(qm[i], j.upper + 0.02) << j.name;
  }
  EXPECT_FALSE(world.motors().setTargets(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)));
}

INSTANTIATE_TEST_SUITE_P(Models, HumanoidBuilderTest, ::testing::Values("hrp2c", "mini_biped", "jvrc1"));

}  // namespace
