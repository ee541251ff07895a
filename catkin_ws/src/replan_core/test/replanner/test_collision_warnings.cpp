#include <gtest/gtest.h>

#include "replan_core/replanner/collision_warnings.h"

namespace replan {
namespace {

Footstep landingAt(double x, Side side = Side::kLeft) {
  Footstep f;
  f.side = side;
  f.pose = Pose2D(x, 0.1, 0.0);
  return f;
}

// The warning runs from the first update that found the collision to its latest predicted time, and a collision is
// answered once, however many updates react to it again.
TEST(CollisionWarnings, RunsFromTheFirstUpdateThatFoundTheCollisionToItsLatestTime) {
  CollisionWarnings w;
  const Footstep step = landingAt(1.0);
  w.found(step, 100, 400);
  w.found(step, 120, 380);  // the next frame: the same step, its collision predicted a little earlier
  const auto first = w.answered(step);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, 380 - 100);
  w.found(step, 140, 380);
  EXPECT_FALSE(w.answered(step).has_value()) << "the same collision answered twice";
}

// A collision is its step's landing: another side or another place is another collision, and one never found has no
// warning to give.
TEST(CollisionWarnings, AnotherLandingIsAnotherCollision) {
  CollisionWarnings w;
  w.found(landingAt(1.0, Side::kLeft), 100, 400);
  EXPECT_FALSE(w.answered(landingAt(1.0, Side::kRight)).has_value());
  EXPECT_FALSE(w.answered(landingAt(1.01, Side::kLeft)).has_value());
  w.found(landingAt(1.0, Side::kRight), 200, 450);
  const auto right = w.answered(landingAt(1.0, Side::kRight));
  ASSERT_TRUE(right.has_value());
  EXPECT_EQ(*right, 250);
  const auto left = w.answered(landingAt(1.0, Side::kLeft));
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(*left, 300);
}

// Once its time has passed, a collision is forgotten: the same landing found later (a new plan through the same
// place) starts a new warning.
TEST(CollisionWarnings, APassedCollisionIsForgotten) {
  CollisionWarnings w;
  const Footstep step = landingAt(2.0);
  w.found(step, 100, 400);
  w.forgetBefore(400);
  EXPECT_EQ(w.size(), 1u);  // not before its time
  w.forgetBefore(401);
  EXPECT_EQ(w.size(), 0u);
  w.found(step, 500, 650);
  const auto again = w.answered(step);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, 150);
}

// The record is bounded: past its capacity the oldest collision found goes first, the newest stay.
TEST(CollisionWarnings, TheOldestCollisionGoesFirstPastTheCapacity) {
  CollisionWarnings w;
  const int n = static_cast<int>(CollisionWarnings::kCapacity) + 3;
  for (int i = 0; i < n; ++i) w.found(landingAt(0.1 * i), i, 1000 + i);
  EXPECT_EQ(w.size(), CollisionWarnings::kCapacity);
  EXPECT_FALSE(w.answered(landingAt(0.0)).has_value());
  EXPECT_FALSE(w.answered(landingAt(0.2)).has_value());
  const auto newest = w.answered(landingAt(0.1 * (n - 1)));
  ASSERT_TRUE(newest.has_value());
  EXPECT_EQ(*newest, 1000);
}

}  // namespace
}  // namespace replan
