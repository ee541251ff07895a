// The multibody built from the URDF against replan_core's model: kinematics, mass, limits, welds, contacts, and
// standing in physics.
#include <gtest/gtest.h>

#include <cmath>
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

// Uniform within the limits; a welded joint at its weld.
Eigen::VectorXd randomConfiguration(const SimulatedHumanoid& humanoid, std::mt19937* rng) {
  const RobotModel& model = humanoid.robot().model;
  Eigen::VectorXd q(model.numActuated());
  for (int i = 0; i < model.numActuated(); ++i) {
    const Joint& j = model.joints()[model.actuatedJoints()[i]];
    q[i] = humanoid.isWelded(i) ? humanoid.weldedPosition(i)
                                : std::uniform_real_distribution<double>(j.lower, j.upper)(*rng);
  }
  return q;
}

// A robot, with or without the upper body welded.
class HumanoidBuilderTest : public ::testing::TestWithParam<std::tuple<std::string, bool>> {
 protected:
  void SetUp() override {
    robot_ = loadShared(std::get<0>(GetParam()));
    ASSERT_TRUE(robot_);
    WorldOptions options;
    options.humanoid.weld_upper_body = std::get<1>(GetParam());
    std::string error;
    ASSERT_EQ(world_.init(robot_, options, &error), WorldStatus::kOk) << error;
  }
  bool welding() const { return std::get<1>(GetParam()); }
  std::shared_ptr<const Robot> robot_;
  SimulatedWorld world_;
};

TEST_P(HumanoidBuilderTest, LinkPosesMatchTheModelKinematics) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(world_.humanoid(), &rng);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(0.3 * trial, -0.2, 1.0);
    base.linear() = Eigen::AngleAxisd(0.4 * trial, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    ASSERT_TRUE(world_.humanoid().setState(base, q));
    std::vector<Eigen::Isometry3d> expected;
    robot_->model.forwardKinematics(base, q, &expected);
    for (size_t l = 0; l < expected.size(); ++l) {
      const Eigen::Isometry3d got = world_.humanoid().linkPose(static_cast<int>(l));
      EXPECT_NEAR((got.translation() - expected[l].translation()).norm(), 0.0, 1e-9) << robot_->model.links()[l].name;
      EXPECT_NEAR((got.linear() - expected[l].linear()).norm(), 0.0, 1e-9) << robot_->model.links()[l].name;
    }
    Eigen::VectorXd q_back;
    world_.humanoid().jointPositions(&q_back);
    EXPECT_NEAR((q_back - q).norm(), 0.0, 1e-12);
    EXPECT_NEAR((world_.humanoid().centerOfMass() - robot_->model.centerOfMass(expected)).norm(), 0.0, 1e-9);
  }
}

TEST_P(HumanoidBuilderTest, WeldsEveryJointButTheLegsAtTheConfigPosture) {
  const SimulatedHumanoid& h = world_.humanoid();
  const Eigen::VectorXd posture = robot_->composeConfiguration(Vector6d::Zero(), Vector6d::Zero());
  std::vector<bool> leg(robot_->model.numActuated(), false);
  for (const LegChain& chain : robot_->legs) {
    for (int i : chain.qIndices()) leg[i] = true;
  }
  int movable = 0;
  for (int i = 0; i < h.numJoints(); ++i) {
    const std::string& name = robot_->model.joints()[robot_->model.actuatedJoints()[i]].name;
    EXPECT_EQ(h.isWelded(i), welding() && !leg[i]) << name;
    EXPECT_EQ(h.jointBody(i) < 0, h.isWelded(i)) << name;
    if (h.isWelded(i)) {
      EXPECT_EQ(h.weldedPosition(i), posture[i]) << name;
    }
    movable += h.isWelded(i) ? 0 : 1;
  }
  EXPECT_EQ(h.numWelded(), h.numJoints() - movable);
  // One degree of freedom per movable joint besides the free flyer, and no servo on a welded joint.
  EXPECT_EQ(h.multibody()->getNumDofs(), movable);
  if (welding()) {
    EXPECT_EQ(movable, 12);
  }
}

TEST_P(HumanoidBuilderTest, RefusesStatesAndTargetsThatMoveAWeldedJoint) {
  SimulatedHumanoid& h = world_.humanoid();
  if (h.numWelded() == 0) GTEST_SKIP() << "nothing welded";
  int w = 0;
  while (!h.isWelded(w)) ++w;
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(standingPosture(*robot_, Pose2D(), &base, &q, &error)) << error;
  ASSERT_TRUE(h.setState(base, q));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  Eigen::VectorXd off = q;
  off[w] += 0.01;
  EXPECT_EQ(h.weldViolation(off, nullptr), w);
  Eigen::Isometry3d moved = base;
  moved.translation().x() += 1.0;
  EXPECT_FALSE(h.setState(moved, off));
  EXPECT_NEAR((h.basePose().translation() - base.translation()).norm(), 0.0, 1e-12);  // unchanged
  EXPECT_FALSE(world_.motors().setTargets(off, zero));
  Eigen::VectorXd qd = zero;
  qd[w] = 0.1;
  EXPECT_FALSE(world_.motors().setTargets(q, qd));
  EXPECT_EQ(world_.motors().targetPositions()[w], q[w]);
  // Within the tolerance is at the weld (a value through a float32 field).
  off[w] = q[w] + 0.1 * SimulatedHumanoid::kWeldTolerance;
  EXPECT_TRUE(world_.motors().setTargets(off, zero));
  EXPECT_TRUE(h.setState(moved, off));
}

TEST_P(HumanoidBuilderTest, StandsOnTheFloorWithItsWeightOnTheSoles) {
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(standingPosture(*robot_, Pose2D(0.5, -0.2, 0.3), &base, &q, &error)) << error;
  ASSERT_TRUE(world_.humanoid().setState(base, q));
  ASSERT_TRUE(world_.motors().setTargets(q, Eigen::VectorXd::Zero(q.size())));
  for (int i = 0; i < 3000; ++i) world_.step();
  const Eigen::Isometry3d end = world_.humanoid().basePose();
  EXPECT_NEAR((end.translation() - base.translation()).head<2>().norm(), 0.0, 0.005);
  EXPECT_NEAR(end.translation().z(), base.translation().z(), 0.01);
  const FootForces& f = world_.footForces();
  const double weight = robot_->model.totalMass() * 9.81;
  EXPECT_NEAR(f.total(), weight, 0.02 * weight);
  EXPECT_NEAR(f.normal_force[0], f.normal_force[1], 0.2 * weight);
  // The measured ZMP lies between the soles, under the CoM (static: CoP = CoM projection).
  const Eigen::Vector3d com = world_.humanoid().centerOfMass();
  EXPECT_NEAR((f.zmp - com).head<2>().norm(), 0.0, 0.01);
  EXPECT_NEAR(f.zmp.z(), 0.0, 0.002);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Isometry3d sole = world_.humanoid().linkPose(world_.soleLink(static_cast<Side>(s)));
    EXPECT_NEAR(sole.translation().z(), 0.0, 0.003);
  }
}

// A command taken `age` after the instant it is stamped for starts that far along its feed-forward velocity: the
// servos then move exactly as for the command of that later instant taken on time, so delivery delay on the wall
// clock does not become a jump of the target.
TEST_P(HumanoidBuilderTest, ALateCommandStartsAlongItsVelocityAsIfTakenOnTime) {
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(standingPosture(*robot_, Pose2D(), &base, &q, &error)) << error;
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(q.size());
  for (int i = 0; i < q.size(); ++i)
    if (!world_.humanoid().isWelded(i)) qd[i] = 0.2 * ((i % 3) - 1.0);  // rad/s, a slow bend of every leg joint
  const double age = 0.003;
  SimulatedWorld on_time;
  WorldOptions options;
  options.humanoid.weld_upper_body = welding();
  ASSERT_EQ(on_time.init(robot_, options, &error), WorldStatus::kOk) << error;
  Eigen::VectorXd q_now = q + age * qd;
  for (int i = 0; i < q.size(); ++i)
    if (world_.humanoid().isWelded(i)) q_now[i] = q[i];
  for (SimulatedWorld* w : {&world_, &on_time}) ASSERT_TRUE(w->humanoid().setState(base, q));
  ASSERT_TRUE(world_.motors().setTargets(q, qd, age));
  ASSERT_TRUE(on_time.motors().setTargets(q_now, qd, 0.0));
  for (int i = 0; i < 5; ++i) {
    world_.step();
    on_time.step();
  }
  Eigen::VectorXd late_q, on_time_q;
  world_.humanoid().jointPositions(&late_q);
  on_time.humanoid().jointPositions(&on_time_q);
  EXPECT_LT((late_q - on_time_q).cwiseAbs().maxCoeff(), 1e-5);  // rad: the solver's rounding, not the lag below
  // The same command taken with no age lags behind by the velocity times the age.
  SimulatedWorld no_age;
  ASSERT_EQ(no_age.init(robot_, options, &error), WorldStatus::kOk) << error;
  ASSERT_TRUE(no_age.humanoid().setState(base, q));
  ASSERT_TRUE(no_age.motors().setTargets(q, qd, 0.0));
  for (int i = 0; i < 5; ++i) no_age.step();
  Eigen::VectorXd no_age_q;
  no_age.humanoid().jointPositions(&no_age_q);
  EXPECT_GT((no_age_q - on_time_q).cwiseAbs().maxCoeff(), 0.2 * age * qd.cwiseAbs().maxCoeff());
  EXPECT_FALSE(world_.motors().setTargets(q, qd, std::nan("")));
}

TEST_P(HumanoidBuilderTest, MotorTorquesStayWithinTheEffortLimitsAndJointsWithinTheirLimits) {
  // JVRC-1's finger links weigh grams against 100 N·m motors: Bullet's limit constraint lets them pass their limits
  // by up to 1.8 rad here (issue 14, item 5: the simulator on JVRC-1). Welded, they have neither motor nor limit.
  if (std::get<0>(GetParam()) == "jvrc1" && !welding()) GTEST_SKIP() << "finger joints pass their limits (issue 14)";
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(standingPosture(*robot_, Pose2D(), &base, &q, &error)) << error;
  base.translation().z() += 1.0;  // in the air: nothing but the motors and the limits act on the joints
  ASSERT_TRUE(world_.humanoid().setState(base, q));
  // Targets far beyond the upper limits: the PD saturates, the limit constraint holds. Welded joints stay welded.
  const SimulatedHumanoid& h = world_.humanoid();
  Eigen::VectorXd target(q.size());
  for (int i = 0; i < q.size(); ++i)
    target[i] = h.isWelded(i) ? q[i] : robot_->model.joints()[robot_->model.actuatedJoints()[i]].upper + 0.5;
  ASSERT_TRUE(world_.motors().setTargets(target, Eigen::VectorXd::Zero(q.size())));
  Eigen::VectorXd qm;
  for (int step = 0; step < 300; ++step) {
    world_.step();
    const Eigen::VectorXd& tau = world_.motors().torques();
    for (int i = 0; i < q.size(); ++i) ASSERT_LE(std::abs(tau[i]), h.effortLimit(i) + 1e-9);
  }
  EXPECT_GT(world_.motors().saturations(), 0u);
  h.jointPositions(&qm);
  for (int i = 0; i < q.size(); ++i) {
    const Joint& j = robot_->model.joints()[robot_->model.actuatedJoints()[i]];
    EXPECT_LE(qm[i], j.upper + 0.02) << j.name;
    if (h.isWelded(i)) {
      EXPECT_EQ(qm[i], q[i]) << j.name;
    }
  }
  EXPECT_FALSE(world_.motors().setTargets(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)));
}

// A box against the outside of the left hand: the contact names the hand's link, welded to the chest or not.
TEST_P(HumanoidBuilderTest, ReportsAContactOnTheLinkItTouches) {
  if (std::get<0>(GetParam()) != "hrp2c") GTEST_SKIP() << "the hand's geometry is hrp2c's";
  const int hand = robot_->model.linkIndex("l_hand_link");
  ASSERT_GE(hand, 0);
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(standingPosture(*robot_, Pose2D(), &base, &q, &error)) << error;
  ASSERT_TRUE(world_.humanoid().setState(base, q));
  ASSERT_TRUE(world_.motors().setTargets(q, Eigen::VectorXd::Zero(q.size())));
  const CollisionGeometry& g = robot_->model.links()[hand].collisions.at(0);
  ObstacleBody box;
  box.id = "box";
  box.size = Eigen::Vector3d(0.1, 0.1, 0.04);  // 4 cm along the hand: clear of the wrist
  // Beside the hand's box along its y axis (out of the body), overlapping it by 1 cm.
  box.pose = world_.humanoid().linkPose(hand) * g.origin;
  box.pose.translation() += box.pose.linear().col(1) * (0.5 * g.size.y() + 0.5 * box.size.y() - 0.01);
  ASSERT_EQ(world_.addObstacle(box, &error), 0) << error;
  int on_hand = 0;
  std::string elsewhere;
  for (int i = 0; i < 20; ++i) {
    world_.step();
    for (const RobotContact& c : world_.contacts()) {
      if (c.obstacle != 0) continue;
      if (c.link == hand) {
        ++on_hand;
      } else {
        elsewhere += " " + robot_->model.links()[c.link].name;
      }
    }
  }
  EXPECT_GT(on_hand, 0);
  EXPECT_EQ(elsewhere, "");
}

std::string caseName(const ::testing::TestParamInfo<std::tuple<std::string, bool>>& info) {
  return std::get<0>(info.param) + (std::get<1>(info.param) ? "_welded" : "_every_joint_free");
}

INSTANTIATE_TEST_SUITE_P(Models, HumanoidBuilderTest,
                         ::testing::Combine(::testing::Values("hrp2c", "mini_biped", "jvrc1"), ::testing::Bool()),
                         caseName);

}  // namespace
