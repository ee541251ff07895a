// Swing foot: end points, apex, vertical lift-off and touch-down, continuity of position and velocity.
#include <gtest/gtest.h>

#include "replan_core/gait/swing_trajectory.h"

using namespace replan;

TEST(SwingTrajectory, ReachesTheApexAndTheLandingPose) {
  for (double apex : {0.02, 0.05, 0.25}) {
    const SwingTrajectory s(Pose2D(-0.2, 0.1, 0.0), Pose2D(0.2, 0.12, 0.3), apex, 0.7);
    EXPECT_TRUE(s.pose(0.0).isApprox(Pose2D(-0.2, 0.1, 0.0).toIsometry(), 1e-12));
    EXPECT_TRUE(s.pose(0.7).isApprox(Pose2D(0.2, 0.12, 0.3).toIsometry(), 1e-12));
    double top = 0.0;
    for (int i = 0; i <= 700; ++i) top = std::max(top, s.pose(i * 0.001).translation().z());
    EXPECT_NEAR(top, apex, 1e-6);
    EXPECT_NEAR(s.pose(0.35).translation().z(), apex, 1e-12);  // halfway, where an obstacle would be
    EXPECT_NEAR(s.pose(0.35).translation().x(), 0.0, 1e-12);
  }
}

TEST(SwingTrajectory, LiftsOffAndTouchesDownVertically) {
  const SwingTrajectory s(Pose2D(-0.2, 0.1, 0.0), Pose2D(0.2, 0.1, 0.0), 0.25, 1.0);
  for (double t = 0.0; t <= SwingTrajectory::kLiftFraction; t += 0.01) {
    EXPECT_NEAR(s.pose(t).translation().x(), -0.2, 1e-12);
    EXPECT_NEAR(s.pose(1.0 - t).translation().x(), 0.2, 1e-12);
  }
  EXPECT_GT(s.pose(SwingTrajectory::kLiftFraction).translation().z(), 0.5 * SwingTrajectory::kClearance - 1e-12);
  // The foot is not yet high while it is still behind: over the first 15 % of its path it stays below 40 % of
  // the apex (a quintic rise over the first half of the swing would already be at 60 %).
  for (double t = 0.0; t < 0.5; t += 0.01) {
    const Eigen::Vector3d p = s.pose(t).translation();
    if (p.x() < -0.2 + 0.15 * 0.4) {
      EXPECT_LT(p.z(), 0.4 * 0.25) << t;
    }
  }
}

TEST(SwingTrajectory, PositionAndVelocityAreContinuous) {
  const SwingTrajectory s(Pose2D(0.0, -0.1, -0.2), Pose2D(0.35, -0.05, 0.2), 0.1, 0.7);
  const double h = 1e-6;
  Eigen::Vector3d prev_v = s.velocity(0.0);
  EXPECT_LT(prev_v.norm(), 1e-12);
  EXPECT_LT(s.velocity(0.7).norm(), 1e-12);
  for (int i = 1; i < 700; ++i) {
    const double t = i * 0.001;
    double yaw_rate = 0.0;
    const Eigen::Vector3d v = s.velocity(t, &yaw_rate);
    const Eigen::Vector3d numeric = (s.pose(t + h).translation() - s.pose(t - h).translation()) / (2 * h);
    EXPECT_LT((v - numeric).norm(), 1e-5) << t;
    // No velocity jump from one millisecond to the next (bounded acceleration).
    EXPECT_LT((v - prev_v).norm(), 0.03) << t;
    prev_v = v;
  }
}
