#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "replan_core/action_set/action_set.h"

using namespace replan;

namespace {
RobotConfig hrp2Like() {
  RobotConfig c;
  c.sole_length = 0.24;
  c.sole_width = 0.14;
  c.feet_separation = 0.19;
  return c;
}
}  // namespace

TEST(ActionSet, SolesClearance) {
  EXPECT_TRUE(solesClear({0.0, 0.19, 0.0}, 0.24, 0.14, 0.02));   // 5 cm gap
  EXPECT_FALSE(solesClear({0.0, 0.15, 0.0}, 0.24, 0.14, 0.02));  // 1 cm gap < clearance
  EXPECT_FALSE(solesClear({0.0, 0.13, 0.0}, 0.24, 0.14, 0.0));   // overlap
  EXPECT_TRUE(solesClear({0.30, 0.0, 0.0}, 0.24, 0.14, 0.02));   // ahead, 6 cm gap
  // Rotating the swing foot by 0.3 rad at 0.17 m brings its inner heel corner to the support sole.
  EXPECT_TRUE(solesClear({0.0, 0.17, 0.0}, 0.24, 0.14, 0.02));
  EXPECT_FALSE(solesClear({0.0, 0.17, 0.3}, 0.24, 0.14, 0.02));
}

TEST(ActionSet, DenseGridWithinBoundsAndNoOverlap) {
  const RobotConfig c = hrp2Like();
  const ActionSetParameters p = ActionSetParameters::forRobot(c);
  std::string error;
  ASSERT_TRUE(p.validate(&error)) << error;
  const ActionSet set = ActionSet::enumerate(c, p);
  EXPECT_GE(set.size(), 2000u);
  size_t regular_poses = 0, regular = 0;
  for (ActionKind k : set.poseKinds()) regular_poses += k == ActionKind::kRegular;
  for (const auto& a : set.actions()) {
    EXPECT_TRUE(solesClear(a.landing, c.sole_length, c.sole_width, p.sole_clearance));
    if (a.kind != ActionKind::kRegular) continue;
    ++regular;
    EXPECT_GE(a.landing.x, p.x_min - 1e-9);
    EXPECT_LE(a.landing.x, p.x_max + 1e-9);
    EXPECT_GT(a.landing.y, 0.0);
    EXPECT_LE(a.apex_height, 0.25 + 1e-9);
  }
  EXPECT_EQ(regular, regular_poses * p.apex_levels.size());
  double highest = 0.0;
  for (const auto& a : set.actions()) highest = std::max(highest, a.apex_height);
  EXPECT_NEAR(highest, 0.25, 1e-12);
}

// A lead passes a bar by the gap it leaves between the soles, and the bar does not shrink with the robot: the leads
// keep hrp2c's gaps (9 and 15 cm) for another sole length and stance (JVRC-1's 0.25 m soles, feet 0.16 m apart),
// where scaling the lead with the stance had left 7.8 cm; hrp2c's own leads are unchanged to the bit.
TEST(ActionSet, CrossingLeadsKeepTheGapBetweenTheSoles) {
  const ActionSetParameters hrp2c = ActionSetParameters::forRobot(hrp2Like());
  EXPECT_EQ(hrp2c.cross_x_min, 0.33);
  EXPECT_EQ(hrp2c.cross_x_max, 0.39);
  for (const auto& size : {std::pair<double, double>{0.25, 0.16}, {0.14, 0.12}, {0.30, 0.24}}) {
    RobotConfig c = hrp2Like();
    c.sole_length = size.first;
    c.feet_separation = size.second;
    const ActionSetParameters p = ActionSetParameters::forRobot(c);
    EXPECT_NEAR(p.cross_x_min - c.sole_length, 0.09, 1e-12) << "sole " << c.sole_length;
    EXPECT_NEAR(p.cross_x_max - c.sole_length, 0.15, 1e-12) << "sole " << c.sole_length;
    std::string error;
    EXPECT_TRUE(p.validate(&error)) << error;
    const ActionSet set = ActionSet::enumerate(c, p);
    double longest = 0.0;
    for (const auto& a : set.actions())
      if (a.kind == ActionKind::kCrossingLead) longest = std::max(longest, a.landing.x);
    EXPECT_GT(longest - c.sole_length, 0.12) << "sole " << c.sole_length;  // room for the bar's map cells
  }
}

TEST(ActionSet, CrossingFamilyIsSparseLongAndHigh) {
  const RobotConfig c = hrp2Like();
  const ActionSetParameters p = ActionSetParameters::forRobot(c);
  const ActionSet set = ActionSet::enumerate(c, p);
  size_t leads = 0, trails = 0, preps = 0;
  for (const auto& a : set.actions()) {
    if (a.kind == ActionKind::kRegular) continue;
    EXPECT_NEAR(a.landing.y, c.feet_separation, 0.03 + 1e-9);
    EXPECT_LE(std::abs(a.landing.yaw), p.cross_yaw_max + 1e-9);
    if (a.kind == ActionKind::kCrossingPrep) {
      ++preps;
      EXPECT_EQ(a.apex_height, p.apex_levels.front());  // a low step beside the support foot
      EXPECT_GE(a.landing.x, 0.0);                      // never behind it: the lead's foot would start nearer the bar
      EXPECT_LE(a.landing.x, p.prep_x_max + 1e-9);
      EXPECT_EQ(a.landing.yaw, 0.0);
      continue;
    }
    EXPECT_GE(a.apex_height, p.cross_apex_min);
    if (a.kind == ActionKind::kCrossingLead) {
      ++leads;
      EXPECT_GT(a.landing.x, p.x_max + 0.05);
      EXPECT_LE(a.landing.x, 0.39 / 0.24 * c.sole_length + 1e-9);  // the gait's obstacle-step reach (0.24 m soles)
    } else {
      ++trails;
      EXPECT_GE(a.landing.x, p.trail_x_min - 1e-9);  // beside the lead foot, or a few cm ahead
      EXPECT_LE(a.landing.x, p.trail_x_max + 1e-9);
      EXPECT_LE(std::abs(a.landing.x), 0.06 + 1e-9);
    }
  }
  EXPECT_GT(leads, 0u);
  EXPECT_GT(trails, 0u);
  EXPECT_GT(preps, 1u);
  EXPECT_LT(leads + trails + preps, set.size() / 10);  // a sparse addition to the grid
  // The pairing rule: a forward step, prep, lead, trail, then forward regular steps.
  const int stand = set.standingAction(c.feet_separation);
  const int far = set.nearest({0.24, c.feet_separation, 0.0}, 0.05);
  const int short_step = set.nearest({0.06, c.feet_separation, 0.0}, 0.05);
  const int back = set.nearest({-0.12, c.feet_separation, 0.0}, 0.05);
  const int turned = set.nearest({0.24, c.feet_separation, 0.3}, 0.05);
  int lead = -1, trail = -1, prep = -1;
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    if (set.kind(a) == ActionKind::kCrossingLead && lead < 0) lead = a;
    if (set.kind(a) == ActionKind::kCrossingTrail && trail < 0) trail = a;
    if (set.kind(a) == ActionKind::kCrossingPrep && prep < 0) prep = a;
  }
  EXPECT_FALSE(set.isCrossing(stand));
  EXPECT_TRUE(set.ownsLiftOff(prep));
  EXPECT_TRUE(set.ownsLiftOff(lead));
  EXPECT_FALSE(set.ownsLiftOff(trail));
  EXPECT_FALSE(set.ownsLiftOff(far));
  EXPECT_TRUE(set.canFollow(far, prep));
  EXPECT_FALSE(set.canFollow(short_step, prep));  // its swing foot would come from beside, towards the bar
  EXPECT_FALSE(set.canFollow(turned, prep));
  EXPECT_FALSE(set.canFollow(stand, prep));
  EXPECT_FALSE(set.canFollow(stand, lead));
  EXPECT_FALSE(set.canFollow(far, lead));
  EXPECT_TRUE(set.canFollow(prep, lead));
  EXPECT_FALSE(set.canFollow(prep, stand));
  EXPECT_FALSE(set.canFollow(prep, trail));
  EXPECT_TRUE(set.canFollow(lead, trail));
  EXPECT_FALSE(set.canFollow(lead, stand));
  EXPECT_FALSE(set.canFollow(stand, trail));
  EXPECT_FALSE(set.canFollow(trail, lead));
  EXPECT_FALSE(set.canFollow(trail, prep));
  EXPECT_TRUE(set.canFollow(trail, far));
  EXPECT_TRUE(set.canFollow(trail, stand));  // in place: x = 0
  EXPECT_FALSE(set.canFollow(trail, back));  // a step back would lift the heel towards the bar
  // Without the family, the grid alone.
  ActionSetParameters off = p;
  off.crossing = false;
  const ActionSet grid = ActionSet::enumerate(c, off);
  for (const auto& a : grid.actions()) EXPECT_EQ(a.kind, ActionKind::kRegular);
  // Bounds scale with the robot; the leads keep the gap between the soles (CrossingLeadsKeepTheGapBetweenTheSoles).
  RobotConfig small = c;
  small.feet_separation = 0.095;
  const ActionSetParameters half = ActionSetParameters::forRobot(small);
  EXPECT_NEAR(half.cross_x_step, 0.5 * p.cross_x_step, 1e-12);
  EXPECT_EQ(half.cross_x_max, p.cross_x_max);
  EXPECT_NEAR(half.approach_x_min, 0.5 * p.approach_x_min, 1e-12);
  EXPECT_NEAR(half.prep_x_max, 0.5 * p.prep_x_max, 1e-12);
}

TEST(ActionSet, ApplyMirrorsForTheRightSwing) {
  const ActionSet set = ActionSet::fromPoses({{0.2, 0.2, 0.1}}, {0.05, 0.1}, {{0, 0}, {0, 1}});
  const Footstep left = set.apply({1.0, 0.0, M_PI / 2}, Side::kRight, 1);
  EXPECT_EQ(left.side, Side::kLeft);
  EXPECT_NEAR(left.pose.x, 1.0 - 0.2, 1e-12);
  EXPECT_NEAR(left.pose.y, 0.2, 1e-12);
  EXPECT_NEAR(left.pose.yaw, M_PI / 2 + 0.1, 1e-12);
  EXPECT_NEAR(left.apex_height, 0.1, 1e-12);
  const Footstep right = set.apply({0.0, 0.0, 0.0}, Side::kLeft, 0);
  EXPECT_EQ(right.side, Side::kRight);
  EXPECT_NEAR(right.pose.y, -0.2, 1e-12);
  EXPECT_NEAR(right.pose.yaw, -0.1, 1e-12);
  EXPECT_EQ(set.actionsAtPose(0).size(), 2u);
  EXPECT_EQ(set.nearest({0.19, 0.21, 0.1}, 0.2), 1);
}

TEST(ActionSet, ParametersAreValidated) {
  ActionSetParameters p;
  std::string error;
  p.x_step = 0.0;
  EXPECT_FALSE(p.validate(&error));
  p = ActionSetParameters();
  p.y_min = -0.1;
  EXPECT_FALSE(p.validate(&error));
  p = ActionSetParameters();
  p.apex_levels = {0.6};
  EXPECT_FALSE(p.validate(&error));
  p = ActionSetParameters();
  p.cross_x_min = p.x_max;  // a crossing must land beyond the grid
  EXPECT_FALSE(p.validate(&error));
  p = ActionSetParameters();
  p.apex_levels = {0.05, 0.10};  // no level high enough for a crossing
  EXPECT_FALSE(p.validate(&error));
  p.crossing = false;
  EXPECT_TRUE(p.validate(&error)) << error;
}

// A robot config's action_set section overrides the scaled defaults by name; a name the action set does not have, or
// a list where a number belongs, makes the parameters invalid.
TEST(ActionSet, RobotConfigOverridesByName) {
  RobotConfig c;
  std::string error;
  const std::string path = "/tmp/replan_test_action_set_overrides.yaml";
  {
    std::ifstream in(resolveRobotConfigPath("hrp2c"));
    std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(path) << yaml << "action_set:\n  apex_levels: [0.06, 0.12]\n  x_max: 0.21\n  crossing: 0\n";
  }
  ASSERT_EQ(loadRobotConfig(path, &c, &error), ConfigStatus::kOk) << error;
  std::remove(path.c_str());
  ActionSetParameters p = ActionSetParameters::forRobot(c);
  ASSERT_TRUE(p.validate(&error)) << error;
  EXPECT_EQ(p.apex_levels, (std::vector<double>{0.06, 0.12}));
  EXPECT_DOUBLE_EQ(p.x_max, 0.21);
  EXPECT_FALSE(p.crossing);
  EXPECT_DOUBLE_EQ(p.x_min, ActionSetParameters().x_min);  // the rest as before (hrp2c: scale 1)
  c.action_set = {{"x_maximum", {0.2}}};
  EXPECT_FALSE(ActionSetParameters::forRobot(c).validate(&error));
  EXPECT_NE(error.find("action_set.x_maximum: unknown parameter"), std::string::npos) << error;
  c.action_set = {{"x_max", {0.2, 0.3}}};
  EXPECT_FALSE(ActionSetParameters::forRobot(c).validate(&error));
  EXPECT_NE(error.find("action_set.x_max: takes one number"), std::string::npos) << error;
}
