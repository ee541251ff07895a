// The cost-to-go field on small known maps: lengths round walls, bars that do not wall it off, hard and soft
// blocking, and the descent towards an opening.
#include <gtest/gtest.h>

#include <cmath>

#include "replan_core/planner/cost_to_go.h"

namespace replan {
namespace {

// 6 x 4 m at 0.05 m, x in [-1, 5], y in [-2, 2].
FieldRaster openFloor() {
  FieldRaster r;
  r.resize(Eigen::AlignedBox2d(Eigen::Vector2d(-1, -2), Eigen::Vector2d(5, 2)), 0.05);
  return r;
}

void fill(FieldRaster* r, const Eigen::AlignedBox2d& box, float top) {
  for (int iy = 0; iy < r->ny; ++iy)
    for (int ix = 0; ix < r->nx; ++ix)
      if (box.contains(r->centre(ix, iy))) r->top[static_cast<size_t>(r->index(ix, iy))] = top;
}

// A 0.1 m thick wall across the floor at x = 2, with an opening at y in [1, 2] (the floor's edge).
FieldRaster wallWithOpening(float top) {
  FieldRaster r = openFloor();
  fill(&r, Eigen::AlignedBox2d(Eigen::Vector2d(1.95, -2.0), Eigen::Vector2d(2.05, 1.0)), top);
  return r;
}

CostToGoOptions hard(double clearance) {
  CostToGoOptions o;
  o.hard = true;
  o.min_clearance = o.body_clearance = o.zone_clearance = clearance;
  return o;
}

TEST(CostToGo, OnOpenFloorTheValueIsTheStraightLineDistance) {
  CostToGo field;
  field.build(openFloor(), Eigen::Vector2d(4.0, 0.0));
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1.5), Eigen::Vector2d(2.5, -1.7)}) {
    const double d = (p - Eigen::Vector2d(4.0, 0.0)).norm();
    // 16-connected moves: within 3 % of Euclidean, never below it (by more than a cell's interpolation).
    EXPECT_GE(field.value(p), d - 0.05) << p.transpose();
    EXPECT_LE(field.value(p), 1.03 * d + 0.05) << p.transpose();
  }
  EXPECT_NEAR(field.value(Eigen::Vector2d(4.0, 0.0)), 0.0, 0.05);
}

TEST(CostToGo, GoesRoundAWallThroughItsOpening) {
  CostToGo field(hard(0.2));
  field.build(wallWithOpening(1.5f), Eigen::Vector2d(4.0, 0.0));
  // From (0, 0): up to the opening's corner kept 0.2 m clear, (2.0, 1.25), then down to the goal.
  const Eigen::Vector2d corner(2.0, 1.25);
  const double via = corner.norm() + (Eigen::Vector2d(4.0, 0.0) - corner).norm();
  EXPECT_GT(field.value(Eigen::Vector2d(0, 0)), via - 0.1);
  EXPECT_LT(field.value(Eigen::Vector2d(0, 0)), 1.05 * via + 0.1);
  // Down the field from the start: towards the opening, not at the wall straight ahead.
  const Eigen::Vector2d next = field.descentPoint(Eigen::Vector2d(0, 0), 1.0);
  EXPECT_GT(next.y(), 0.3);
  EXPECT_NEAR((next - Eigen::Vector2d(0, 0)).norm(), 1.0, 0.15);
  // Inside the wall's clearance the hard field has no way out.
  EXPECT_TRUE(std::isinf(field.value(Eigen::Vector2d(2.0, -1.0))));
}

TEST(CostToGo, AWallAcrossTheFloorIsImpassableHardButFiniteSoft) {
  FieldRaster r = openFloor();
  fill(&r, Eigen::AlignedBox2d(Eigen::Vector2d(1.95, -2.0), Eigen::Vector2d(2.05, 2.0)), 1.5f);
  CostToGo hard_field(hard(0.2));
  hard_field.build(r, Eigen::Vector2d(4.0, 0.0));
  EXPECT_TRUE(std::isinf(hard_field.value(Eigen::Vector2d(0, 0))));
  CostToGo soft;
  soft.build(r, Eigen::Vector2d(4.0, 0.0));
  const double v = soft.value(Eigen::Vector2d(0, 0));
  ASSERT_TRUE(std::isfinite(v));
  // Through the wall's blocked band (the wall and min_clearance each side) at blocked_cost per m.
  const CostToGoOptions o;
  EXPECT_GT(v, 4.0 + (0.1 + 2 * o.min_clearance - 0.1) * (o.blocked_cost - 1.0));
}

TEST(CostToGo, ABarTheRobotCanStepOverDoesNotWallTheFieldOff) {
  FieldRaster r = openFloor();
  fill(&r, Eigen::AlignedBox2d(Eigen::Vector2d(1.95, -2.0), Eigen::Vector2d(2.05, 2.0)), 0.12f);
  CostToGo field(hard(0.2));
  field.build(r, Eigen::Vector2d(4.0, 0.0));
  const double v = field.value(Eigen::Vector2d(0, 0));
  ASSERT_TRUE(std::isfinite(v));
  // Straight across, the bar's 0.1 m at bar_cost per m instead of 1.
  const CostToGoOptions o;
  EXPECT_NEAR(v, 4.0 + 0.1 * (o.bar_cost - 1.0), 0.1);
  EXPECT_NEAR(field.descentPoint(Eigen::Vector2d(0, 0), 1.0).y(), 0.0, 0.05);
}

TEST(CostToGo, ClearanceFromWallsCostsMoreThanOpenFloor) {
  CostToGo field;
  FieldRaster r = wallWithOpening(1.5f);
  field.build(r, Eigen::Vector2d(4.0, 0.0));
  const CostToGoOptions o;
  EXPECT_DOUBLE_EQ(field.cellCost(Eigen::Vector2d(0.0, 0.0)), 1.0);
  EXPECT_DOUBLE_EQ(field.cellCost(Eigen::Vector2d(2.0, 0.0)), o.blocked_cost);
  const double ramp = field.cellCost(Eigen::Vector2d(2.0 - 0.05 - 0.5 * (o.min_clearance + o.body_clearance), 0.0));
  EXPECT_GT(ramp, 1.5);
  EXPECT_LT(ramp, 2.5);
}

TEST(CostToGo, FloorZonesBlockWithTheirOwnClearance) {
  FieldRaster r = openFloor();
  for (int iy = 0; iy < r.ny; ++iy)
    for (int ix = 0; ix < r.nx; ++ix)
      if (std::abs(r.centre(ix, iy).x() - 2.0) < 0.5) r.zone[static_cast<size_t>(r.index(ix, iy))] = 1;
  CostToGo field(hard(0.2));
  field.build(r, Eigen::Vector2d(4.0, 0.0));
  EXPECT_TRUE(std::isinf(field.value(Eigen::Vector2d(0, 0))));
  EXPECT_TRUE(std::isfinite(field.value(Eigen::Vector2d(3.0, 0))));
}

}  // namespace
}  // namespace replan
