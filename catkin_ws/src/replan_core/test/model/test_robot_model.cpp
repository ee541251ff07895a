// Checks of the shipped robot models: structure, physical plausibility and config consistency.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <fstream>

#include "replan_core/model/robot_config.h"

using namespace replan;

namespace {

Robot load(const std::string& name) {
  Robot robot;
  std::string error;
  const ConfigStatus status = loadRobot(name, &robot, &error);
  EXPECT_EQ(status, ConfigStatus::kOk) << error;
  return robot;
}

// Highest point of any collision primitive in the zero configuration with the soles on the floor.
double standingHeight(const Robot& robot) {
  std::vector<Eigen::Isometry3d> poses;
  robot.model.forwardKinematics(Eigen::Isometry3d::Identity(), robot.model.neutralConfiguration(), &poses);
  const double sole_z = poses[robot.leg(Side::kLeft).soleLink()].translation().z();
  double top = -1e9;
  for (size_t i = 0; i < robot.model.links().size(); ++i) {
    for (const auto& g : robot.model.links()[i].collisions) {
      const Eigen::Isometry3d t = poses[i] * g.origin;
      double extent = 0.0;
      switch (g.type) {
        case CollisionGeometry::Type::kBox:
          extent = (t.linear().cwiseAbs() * (0.5 * g.size)).z();
          break;
        case CollisionGeometry::Type::kCylinder:
          extent = std::abs(t.linear()(2, 2)) * 0.5 * g.size.y() +
                   g.size.x() * std::sqrt(std::max(0.0, 1.0 - t.linear()(2, 2) * t.linear()(2, 2)));
          break;
        case CollisionGeometry::Type::kSphere:
          extent = g.size.x();
          break;
        case CollisionGeometry::Type::kMesh:
          break;
      }
      top = std::max(top, t.translation().z() + extent);
    }
  }
  return top - sole_z;
}

}  // namespace

TEST(Hrp2cModel, HasThirtyActuatedJointsAsInEquationOne) {
  const Robot robot = load("hrp2c");
  EXPECT_EQ(robot.model.name(), "hrp2c");
  EXPECT_EQ(robot.model.numActuated(), 30);
  EXPECT_EQ(robot.legJointNames().size(), 12u);
  EXPECT_EQ(robot.config.upper_body_posture.size(), 18u);  // 2 chest, 2 neck, 2x6 arm, 2 hand
}

TEST(Hrp2cModel, EveryInertiaIsPositiveDefiniteAndSatisfiesTheTriangleInequality) {
  for (const std::string name : {"hrp2c", "mini_biped"}) {
    const Robot robot = load(name);
    int massive = 0;
    for (const Link& link : robot.model.links()) {
      if (link.mass <= 0.0) continue;
      ++massive;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertia);
      const Eigen::Vector3d p = eig.eigenvalues();
      EXPECT_GT(p.minCoeff(), 0.0) << name << "/" << link.name;
      EXPECT_LE(p[0], p[1] + p[2] + 1e-12) << link.name;
      EXPECT_LE(p[1], p[0] + p[2] + 1e-12) << link.name;
      EXPECT_LE(p[2], p[0] + p[1] + 1e-12) << link.name;
      // Consistent with the link's own primitive: no principal moment exceeds m*r^2 of its largest extent.
      ASSERT_FALSE(link.collisions.empty()) << link.name << " has mass but no collision geometry";
      const double r = link.collisions[0].size.maxCoeff();
      EXPECT_LT(p.maxCoeff(), link.mass * r * r) << link.name;
    }
    EXPECT_GT(massive, 10) << name;
  }
}

TEST(Hrp2cModel, MassAndHeightWithinFivePercentOfHrp2Figures) {
  const Robot robot = load("hrp2c");
  EXPECT_NEAR(robot.model.totalMass(), 58.0, 0.05 * 58.0);
  EXPECT_NEAR(standingHeight(robot), 1.54, 0.05 * 1.54);
}

TEST(Hrp2cModel, LegGeometryMatchesPublicFigures) {
  const Robot robot = load("hrp2c");
  const LegChain& left = robot.leg(Side::kLeft);
  const LegChain& right = robot.leg(Side::kRight);
  const Eigen::Isometry3d l = left.forward(Vector6d::Zero());
  const Eigen::Isometry3d r = right.forward(Vector6d::Zero());
  EXPECT_NEAR((l.translation() - r.translation()).y(), 0.19, 0.01);  // feet ~0.19 m apart
  EXPECT_NEAR(robot.config.sole_length, 0.24, 1e-9);
  EXPECT_NEAR(robot.config.sole_width, 0.14, 1e-9);
  // Thigh and shank: distances hip-pitch -> knee -> ankle-pitch.
  Eigen::Isometry3d poses[6];
  left.linkPoses(Vector6d::Zero(), poses);
  EXPECT_NEAR((poses[3].translation() - poses[2].translation()).norm(), 0.30, 0.02);
  EXPECT_NEAR((poses[4].translation() - poses[3].translation()).norm(), 0.30, 0.02);
  // Hip yaw-roll-pitch, knee pitch, ankle pitch-roll.
  const Eigen::Vector3d expected[6] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(left.axis(i).isApprox(expected[i])) << i;
  // Arms: about 0.62 m across.
  std::vector<Eigen::Isometry3d> all;
  robot.model.forwardKinematics(Eigen::Isometry3d::Identity(), robot.model.neutralConfiguration(), &all);
  double ymin = 1e9, ymax = -1e9;
  for (size_t i = 0; i < robot.model.links().size(); ++i)
    for (const auto& g : robot.model.links()[i].collisions) {
      const Eigen::Isometry3d t = all[i] * g.origin;
      const double half = g.type == CollisionGeometry::Type::kBox ? 0.5 * g.size.y() : g.size.x();
      ymin = std::min(ymin, t.translation().y() - half);
      ymax = std::max(ymax, t.translation().y() + half);
    }
  EXPECT_NEAR(ymax - ymin, 0.62, 0.05 * 0.62);
}

TEST(Hrp2cModel, JointsHaveLimitsAndEfforts) {
  const Robot robot = load("hrp2c");
  for (int idx : robot.model.actuatedJoints()) {
    const Joint& j = robot.model.joints()[idx];
    EXPECT_LT(j.lower, j.upper) << j.name;
    EXPECT_GT(j.effort, 0.0) << j.name;
    EXPECT_GT(j.velocity, 0.0) << j.name;
  }
}

TEST(RobotConfig, EveryNameInTheConfigExistsInTheUrdf) {
  for (const std::string name : {"hrp2c", "mini_biped"}) {
    const Robot robot = load(name);
    EXPECT_GE(robot.model.linkIndex(robot.config.base_link), 0);
    for (int s = 0; s < 2; ++s) {
      EXPECT_GE(robot.model.linkIndex(robot.config.legs[s].sole_frame), 0);
      for (const auto& j : robot.config.legs[s].joints) EXPECT_GE(robot.model.jointIndex(j), 0) << j;
    }
    for (const auto& kv : robot.config.upper_body_posture) EXPECT_GE(robot.model.jointIndex(kv.first), 0);
    // Every actuated joint is either a leg joint or held by the posture.
    EXPECT_EQ(robot.model.numActuated(), 12 + static_cast<int>(robot.config.upper_body_posture.size())) << name;
  }
}

TEST(RobotConfig, SecondModelUsesOtherNamesAndAxisOrder) {
  const Robot robot = load("mini_biped");
  const Eigen::Vector3d expected[6] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                       Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(robot.leg(Side::kLeft).axis(i).isApprox(expected[i])) << i;
  for (const auto& name : robot.legJointNames()) EXPECT_EQ(name.find("hip"), std::string::npos);
}

class ConfigErrors : public ::testing::Test {
 protected:
  std::string write(const std::string& body) {
    const std::string path = ::testing::TempDir() + "/bad_robot.yaml";
    std::ofstream(path) << body;
    return path;
  }
  std::string base() {
    return "name: t\nurdf: " + descriptionDirectory() +
           "/urdf/hrp2c.urdf\nbase_link: base_link\n"
           "legs:\n  left: {sole_frame: l_sole, joints: [l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch, "
           "l_ankle_roll]}\n"
           "  right: {sole_frame: r_sole, joints: [r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee, r_ankle_pitch, "
           "r_ankle_roll]}\n"
           "sole: {length: 0.24, width: 0.14}\nstanding: {feet_separation: 0.19, waist_height: 0.7}\n";
  }
};

TEST_F(ConfigErrors, ValidBaseLoads) {
  Robot robot;
  std::string error;
  EXPECT_EQ(loadRobot(write(base()), &robot, &error), ConfigStatus::kOk) << error;
}

TEST_F(ConfigErrors, UnknownKeyNamesFileLineAndKey) {
  Robot robot;
  std::string error;
  EXPECT_EQ(loadRobot(write(base() + "colour: red\n"), &robot, &error), ConfigStatus::kInvalid);
  EXPECT_NE(error.find("bad_robot.yaml:9"), std::string::npos) << error;
  EXPECT_NE(error.find("colour"), std::string::npos) << error;
}

TEST_F(ConfigErrors, WrongJointOrderIsRejected) {
  std::string body = base();
  body.replace(body.find("l_hip_yaw, l_hip_roll"), 21, "l_hip_roll, l_hip_yaw");
  Robot robot;
  std::string error;
  EXPECT_EQ(loadRobot(write(body), &robot, &error), ConfigStatus::kInvalid);
  EXPECT_NE(error.find("does not match"), std::string::npos) << error;
}

TEST_F(ConfigErrors, NanAndUnknownPostureJointAreRejected) {
  Robot robot;
  std::string error;
  std::string body = base();
  body.replace(body.find("0.24"), 4, ".nan");
  EXPECT_EQ(loadRobot(write(body), &robot, &error), ConfigStatus::kInvalid);
  EXPECT_NE(error.find("sole.length"), std::string::npos);
  EXPECT_NE(error.find("length"), std::string::npos) << error;
  EXPECT_EQ(loadRobot(write(base() + "upper_body_posture: {no_such_joint: 0.1}\n"), &robot, &error),
            ConfigStatus::kInvalid);
  EXPECT_NE(error.find("no_such_joint"), std::string::npos) << error;
  EXPECT_EQ(loadRobot(write(base() + "upper_body_posture: {l_knee: 0.1}\n"), &robot, &error), ConfigStatus::kInvalid);
  EXPECT_NE(error.find("leg joint"), std::string::npos) << error;
}

TEST(RobotModel, MissingFileAndGarbageAreErrors) {
  RobotModel model;
  std::string error;
  EXPECT_EQ(RobotModel::fromUrdfFile("/nonexistent.urdf", &model, &error), ModelStatus::kFileNotFound);
  EXPECT_EQ(RobotModel::fromUrdfString("<robot name='x'><link name=", &model, &error), ModelStatus::kParseError);
}

TEST(RobotModel, JacobianMatchesFiniteDifferences) {
  const Robot robot = load("mini_biped");
  const LegChain& leg = robot.leg(Side::kRight);
  Vector6d q;
  q << 0.1, -0.4, 0.2, 0.8, -0.1, -0.35;
  Matrix6d jac;
  const Eigen::Isometry3d t0 = leg.forward(q, &jac);
  for (int i = 0; i < 6; ++i) {
    Vector6d dq = Vector6d::Zero();
    dq[i] = 1e-6;
    const Eigen::Isometry3d t1 = leg.forward(q + dq);
    const Eigen::Vector3d dp = (t1.translation() - t0.translation()) / 1e-6;
    const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
    const Eigen::Vector3d dw = aa.axis() * aa.angle() / 1e-6;
    EXPECT_TRUE(dp.isApprox(jac.block<3, 1>(0, i), 1e-4)) << i;
    EXPECT_TRUE(dw.isApprox(jac.block<3, 1>(3, i), 1e-4)) << i;
  }
}
