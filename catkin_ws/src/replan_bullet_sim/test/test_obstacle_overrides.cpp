// Pose overrides of the simulator's obstacles: validation, replacement, counters.
#include <gtest/gtest.h>

#include <limits>

#include "replan_bullet_sim/obstacle_overrides.h"

using namespace replan::sim;

namespace {

const Eigen::Quaterniond kYaw90(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));

TEST(ObstacleOverrides, NothingOverriddenAtFirst) {
  ObstacleOverrides o({"bar", "box"});
  EXPECT_EQ(o.pose(0), nullptr);
  EXPECT_EQ(o.pose(1), nullptr);
}

TEST(ObstacleOverrides, AcceptedOverrideHoldsItsObstacleOnly) {
  ObstacleOverrides o({"bar", "box"});
  ASSERT_EQ(o.set("map", "box", Eigen::Vector3d(1.0, 2.0, 0.3), kYaw90), OverrideStatus::kOk);
  EXPECT_EQ(o.pose(0), nullptr);
  ASSERT_NE(o.pose(1), nullptr);
  EXPECT_TRUE(o.pose(1)->translation().isApprox(Eigen::Vector3d(1.0, 2.0, 0.3)));
  EXPECT_NEAR((o.pose(1)->linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  // The next override replaces the first.
  ASSERT_EQ(o.set("map", "box", Eigen::Vector3d(-1.0, 0.0, 0.3), Eigen::Quaterniond::Identity()), OverrideStatus::kOk);
  EXPECT_TRUE(o.pose(1)->translation().isApprox(Eigen::Vector3d(-1.0, 0.0, 0.3)));
  EXPECT_EQ(o.accepted(), 2u);
  EXPECT_EQ(o.rejected(), 0u);
}

TEST(ObstacleOverrides, RejectsBadOverridesAndKeepsThePreviousPose) {
  ObstacleOverrides o({"box"});
  ASSERT_EQ(o.set("map", "box", Eigen::Vector3d(1.0, 0.0, 0.3), Eigen::Quaterniond::Identity()), OverrideStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(o.set("map", "crate", Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Quaterniond::Identity()),
            OverrideStatus::kUnknownObstacle);
  EXPECT_EQ(o.set("map", "box", Eigen::Vector3d(nan, 0.0, 0.0), Eigen::Quaterniond::Identity()),
            OverrideStatus::kNonFinitePose);
  EXPECT_EQ(o.set("map", "box", Eigen::Vector3d(0.0, inf, 0.0), Eigen::Quaterniond::Identity()),
            OverrideStatus::kNonFinitePose);
  EXPECT_EQ(o.set("map", "box", Eigen::Vector3d::Zero(), Eigen::Quaterniond(nan, 0.0, 0.0, 0.0)),
            OverrideStatus::kNonFinitePose);
  EXPECT_EQ(o.set("map", "box", Eigen::Vector3d::Zero(), Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0)),
            OverrideStatus::kNotUnitQuaternion);
  EXPECT_EQ(o.set("map", "box", Eigen::Vector3d::Zero(), Eigen::Quaterniond(1.01, 0.0, 0.0, 0.0)),
            OverrideStatus::kNotUnitQuaternion);
  EXPECT_EQ(o.set("odom", "box", Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), OverrideStatus::kWrongFrame);
  EXPECT_EQ(o.rejected(), 7u);
  EXPECT_EQ(o.accepted(), 1u);
  EXPECT_TRUE(o.pose(0)->translation().isApprox(Eigen::Vector3d(1.0, 0.0, 0.3)));
  EXPECT_TRUE(o.pose(0)->linear().isApprox(Eigen::Matrix3d::Identity()));
}

TEST(ObstacleOverrides, NearlyUnitQuaternionIsNormalized) {
  ObstacleOverrides o({"box"});
  const Eigen::Quaterniond q(1.0005 * kYaw90.w(), 0.0, 0.0, 1.0005 * kYaw90.z());
  ASSERT_EQ(o.set("map", "box", Eigen::Vector3d::Zero(), q), OverrideStatus::kOk);
  const Eigen::Matrix3d r = o.pose(0)->linear();
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

}  // namespace
