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

TEST(SwingTrajectory, ToePitchPivotsAboutTheToeAndIsFlatAtBothEnds) {
  const double l = 0.12, phi = 0.6, T = 1.2;
  const SwingTrajectory flat(Pose2D(-0.3, 0.1, 0.1), Pose2D(0.0, 0.1, 0.1), 0.2, T, SwingShape::kLiftTraverseLower);
  const SwingTrajectory toe(Pose2D(-0.3, 0.1, 0.1), Pose2D(0.0, 0.1, 0.1), 0.2, T, SwingShape::kLiftTraverseLower, phi,
                            l);
  EXPECT_TRUE(toe.pose(0.0).isApprox(flat.pose(0.0), 1e-12));
  EXPECT_TRUE(toe.pose(T).isApprox(flat.pose(T), 1e-12));
  double top = 0.0, prev = 0.0;
  const double h = 1e-6;
  for (int i = 0; i <= 1200; ++i) {
    const double t = i * 0.001;
    // The toe edge follows the flat sole's toe edge: the rest of the sole is higher.
    const Eigen::Vector3d toe_edge = toe.pose(t) * Eigen::Vector3d(l, 0, 0);
    EXPECT_LT((toe_edge - flat.pose(t) * Eigen::Vector3d(l, 0, 0)).norm(), 1e-12) << t;
    EXPECT_GE((toe.pose(t) * Eigen::Vector3d(-l, 0, 0)).z(), toe_edge.z() - 1e-12) << t;
    const double p = toe.pitch(t);
    top = std::max(top, p);
    // Flat over the last kTraverseFraction, continuous (bounded rate) elsewhere.
    if (t >= (1.0 - SwingTrajectory::kTraverseFraction) * T) {
      EXPECT_NEAR(p, 0.0, 1e-12) << t;
    }
    if (i > 0) {
      EXPECT_LT(std::abs(p - prev), 0.01) << t;
    }
    prev = p;
    if (i > 0 && i < 1200) {
      const Eigen::Vector3d numeric = (toe.pose(t + h).translation() - toe.pose(t - h).translation()) / (2 * h);
      EXPECT_LT((toe.velocity(t) - numeric).norm(), 1e-5) << t;
    }
  }
  EXPECT_NEAR(top, phi, 1e-9);
  // Toe down: the heel is above the toe at the top of the lift.
  const Eigen::Isometry3d at_top = toe.pose(SwingTrajectory::kRiseFraction * T);
  EXPECT_NEAR((at_top * Eigen::Vector3d(-l, 0, 0)).z() - (at_top * Eigen::Vector3d(l, 0, 0)).z(), 2 * l * std::sin(phi),
              1e-9);
  // The bump ignores a pitch.
  const SwingTrajectory bump(Pose2D(-0.3, 0.1, 0.1), Pose2D(0.0, 0.1, 0.1), 0.05, 0.7, SwingShape::kBump, phi, l);
  EXPECT_EQ(bump.toePitch(), 0.0);
}
