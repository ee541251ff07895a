// Sole rectangles, support polygons, ZMP margins and foot overlap.
#include <gtest/gtest.h>

#include "replan_core/gait/support_polygon.h"
#include "replan_core/gait/zmp_reference.h"

using namespace replan;

TEST(SupportPolygon, SingleSoleMarginIsTheDistanceToTheNearestEdge) {
  const auto poly = supportPolygon(Pose2D(1.0, 2.0, 0.5), 0.24, 0.14);
  EXPECT_NEAR(polygonMargin(poly, Eigen::Vector2d(1.0, 2.0)), 0.07, 1e-12);
  const Eigen::Vector2d front = Eigen::Vector2d(1.0, 2.0) + 0.10 * Eigen::Vector2d(std::cos(0.5), std::sin(0.5));
  EXPECT_NEAR(polygonMargin(poly, front), 0.02, 1e-12);
  const Eigen::Vector2d outside = Eigen::Vector2d(1.0, 2.0) + 0.15 * Eigen::Vector2d(std::cos(0.5), std::sin(0.5));
  EXPECT_NEAR(polygonMargin(poly, outside), -0.03, 1e-12);
}

TEST(SupportPolygon, DoubleSupportIsTheHullOfBothSoles) {
  const auto hull = supportPolygon(Pose2D(0.0, 0.095, 0.0), Pose2D(0.2, -0.095, 0.0), 0.24, 0.14);
  EXPECT_EQ(hull.size(), 6u);  // two corners of the rectangles are inside the hull
  // Between the feet the margin is positive although neither sole is there.
  EXPECT_GT(polygonMargin(hull, Eigen::Vector2d(0.1, 0.0)), 0.05);
  EXPECT_NEAR(polygonMargin(hull, Eigen::Vector2d(0.0, 0.165)), 0.0, 1e-12);
}

TEST(SupportPolygon, OverlapNeedsTheGap) {
  EXPECT_FALSE(solesOverlap(Pose2D(0, 0.095, 0), Pose2D(0, -0.095, 0), 0.24, 0.14, 0.005));
  EXPECT_TRUE(solesOverlap(Pose2D(0, 0.06, 0), Pose2D(0, -0.06, 0), 0.24, 0.14, 0.0));
  // 1.6 cm apart: fine with 5 mm clearance each, not with 1 cm.
  EXPECT_FALSE(solesOverlap(Pose2D(0, 0.078, 0), Pose2D(0, -0.078, 0), 0.24, 0.14, 0.005));
  EXPECT_TRUE(solesOverlap(Pose2D(0, 0.078, 0), Pose2D(0, -0.078, 0), 0.24, 0.14, 0.01));
  // Rotated soles whose boxes overlap but which do not touch (separating axis of the rotated one).
  EXPECT_FALSE(solesOverlap(Pose2D(0, 0, M_PI / 4), Pose2D(0.2, 0.2, M_PI / 4), 0.24, 0.14, 0.0));
}

TEST(SupportPolygon, SwingCutsThroughTheStanceOnlyWhenItsPathCrossesTheStanceSole) {
  const Pose2D stance(0.0, -0.095, 0.0);
  // A straight step beside the stance foot passes it; one whose path runs over the stance sole does not.
  EXPECT_FALSE(swingCutsThroughStance(stance, Pose2D(-0.24, 0.095, 0.0), Pose2D(0.24, 0.095, 0.0), 0.24, 0.14));
  EXPECT_TRUE(swingCutsThroughStance(stance, Pose2D(-0.30, 0.0, 0.0), Pose2D(0.30, 0.0, 0.0), 0.24, 0.14));
  // From wide behind to wide ahead, turned both ways: the middle of the path swings its heel over the stance toe.
  EXPECT_TRUE(swingCutsThroughStance(stance, Pose2D(-0.20, 0.06, -0.6), Pose2D(0.20, 0.06, 0.6), 0.24, 0.14));
  EXPECT_FALSE(swingCutsThroughStance(stance, Pose2D(-0.20, 0.20, -0.6), Pose2D(0.20, 0.20, 0.6), 0.24, 0.14));
}

TEST(ZmpReference, MovesSmoothlyBetweenSupportsAndHoldsOutside) {
  ZmpReference z;
  z.add(10, 30, Eigen::Vector2d(0, 0), Eigen::Vector2d(0, -0.1));
  z.add(30, 60, Eigen::Vector2d(0, -0.1), Eigen::Vector2d(0, -0.1));
  EXPECT_EQ(z.at(0), Eigen::Vector2d(0, 0));
  EXPECT_NEAR(z.at(20).y(), -0.05, 1e-12);  // quintic: halfway at half time
  EXPECT_EQ(z.at(100), Eigen::Vector2d(0, -0.1));
  std::vector<double> x(100), y(100);
  z.fill(0, 100, x.data(), y.data());
  for (int k = 0; k < 100; ++k) EXPECT_EQ(y[k], z.at(k).y());
  // Starts and ends the shift with zero velocity.
  EXPECT_LT(std::abs(z.at(11).y() - z.at(10).y()), 1e-3);
  EXPECT_LT(std::abs(z.at(30).y() - z.at(29).y()), 1e-3);
}
