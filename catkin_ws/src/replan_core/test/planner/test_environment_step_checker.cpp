#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include "replan_core/action_set/action_set.h"
#include "replan_core/gait/support_polygon.h"
#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/testing/allocation_counter.h"

REPLAN_COUNT_ALLOCATIONS_IN_THIS_BINARY()

namespace replan {
namespace {

// Volumes for the test, not from the gait: up(pose) is a box over the standing swing foot, down(a) a box over the
// landing, both up to the apex. Enough to tell the adapter's plumbing (frames, mirroring, placement) apart. The down
// box is swept from `down_begin` (s after lift-off) on, the up box at lift-off.
std::shared_ptr<SweptVolumeSet> boxVolumes(const RobotConfig& config, double down_begin = 0.0) {
  const ActionSet actions = ActionSet::enumerate(config, ActionSetParameters::forRobot(config));
  auto set = std::make_shared<SweptVolumeSet>();
  set->reset(actions, SweptVolumeParameters(), 0, {"foot"});
  auto piece = [](const Pose2D& p, double height, StepPhase phase) {
    VolumePiece v;
    v.set(Eigen::Vector3d(p.x, p.y, 0.5 * height + 0.01),
          Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d(0.13, 0.08, 0.5 * height));
    v.phase = phase;
    v.link = 0;
    return v;
  };
  for (size_t i = 0; i < actions.poses().size(); ++i) {
    set->setUpVolume(static_cast<int>(i), set->addVolume({piece(actions.poses()[i], 0.1, StepPhase::kUp)}));
  }
  for (size_t a = 0; a < actions.size(); ++a) {
    const FootstepAction& act = actions.action(static_cast<int>(a));
    VolumePiece down = piece(act.landing, act.apex_height, StepPhase::kDown);
    down.t_begin = static_cast<float>(down_begin);
    down.t_end = static_cast<float>(down_begin);
    set->setDownVolume(static_cast<int>(a), set->addVolume({down}));
  }
  return set;
}

class EnvironmentStepCheckerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_EQ(loadRobot("hrp2c", &robot_, &error), ConfigStatus::kOk) << error;
    map_ = std::make_shared<OccupancyMap>();
    zones_ = std::make_shared<FloorZones>();
    checker_ =
        std::make_shared<EnvironmentStepChecker>(boxVolumes(robot_.config), map_, zones_, robot_.config,
                                                 Eigen::AlignedBox2d(Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, 3)));
    support_.side = Side::kRight;
    support_.pose = Pose2D(0.0, -0.095, 0.0);
    standing_ = checker_->actions().standingAction(robot_.config.feet_separation);
    forward_ = checker_->actions().nearest(Pose2D(0.24, 0.19, 0.0), 0.05);
  }
  Robot robot_;
  std::shared_ptr<OccupancyMap> map_;
  std::shared_ptr<FloorZones> zones_;
  std::shared_ptr<EnvironmentStepChecker> checker_;
  Footstep support_;
  int standing_ = -1, forward_ = -1;
};

TEST_F(EnvironmentStepCheckerTest, AnObstacleOnTheLandingBlocksTheStepUntilItMoves) {
  const Footstep l = checker_->landing(support_, forward_);
  EXPECT_EQ(l.side, Side::kLeft);
  EXPECT_NEAR(l.pose.x, 0.24, 1e-9);
  EXPECT_NEAR(l.pose.y, 0.095, 1e-9);
  EXPECT_TRUE(checker_->checkStep(support_, standing_, forward_).valid());
  ASSERT_EQ(
      map_->setObstacle("box", ObstacleShape::box(0.1, 0.1, 0.1), ObstaclePose::fromXyzRpy(0.24, 0.1, 0.05, 0, 0, 0)),
      MapStatus::kOk);
  EXPECT_EQ(checker_->checkStep(support_, standing_, forward_).status, StepStatus::kCollision);
  PieceHit hit;
  ASSERT_TRUE(checker_->collidingPiece(support_, standing_, forward_, &hit));
  EXPECT_EQ(hit.phase, StepPhase::kDown);
  EXPECT_EQ(checker_->checkStepAfterLiftOff(support_, standing_, forward_).status, StepStatus::kCollision);
  // The mirrored step (left support, right swing) lands on the other side, clear of the box.
  Footstep left = support_;
  left.side = Side::kLeft;
  left.pose = Pose2D(0.0, 0.5, 0.0);
  EXPECT_EQ(checker_->landing(left, forward_).pose.y, 0.5 - 0.19);
  ASSERT_EQ(map_->moveObstacle("box", ObstaclePose::fromXyzRpy(1.5, 1.5, 0.05, 0, 0, 0)), MapStatus::kOk);
  EXPECT_TRUE(checker_->checkStep(support_, standing_, forward_).valid());
}

// An obstacle over the standing swing foot's lift-off (the up half-volume) blocks every step from the stance, and
// checkLiftOff() says so without naming a next action.
TEST_F(EnvironmentStepCheckerTest, AnObstacleOnTheLiftOffBlocksEveryStep) {
  EXPECT_TRUE(checker_->checkLiftOff(support_, standing_).valid());
  ASSERT_EQ(
      map_->setObstacle("box", ObstacleShape::box(0.1, 0.1, 0.1), ObstaclePose::fromXyzRpy(0.0, 0.1, 0.05, 0, 0, 0)),
      MapStatus::kOk);
  EXPECT_EQ(checker_->checkLiftOff(support_, standing_).status, StepStatus::kCollision);
  PieceHit hit;
  ASSERT_TRUE(checker_->collidingPiece(support_, standing_, forward_, &hit));
  EXPECT_EQ(hit.phase, StepPhase::kUp);
  int own = 0;
  for (int a = 0; a < checker_->actionCount(); ++a) {
    // A crossing prep or lead owns its lift-off: its own volume decides, whatever the stance's lift-off half says.
    if (checker_->crossingRules()->ownsLiftOff(a)) {
      for (int prev = 0; prev < checker_->actionCount(); ++prev) {
        if (!checker_->crossingRules()->follows(prev, a)) continue;
        ++own;
        const bool own_free =
            checker_->volumeChecker().checkLanding(support_.pose, support_.side, a) == StepCheck::kFree;
        EXPECT_EQ(checker_->checkStep(support_, prev, a).valid(), own_free) << "action " << a << " after " << prev;
        break;
      }
    } else if (a % 97 == 0 && checker_->crossingRules()->follows(standing_, a)) {
      EXPECT_EQ(checker_->checkStep(support_, standing_, a).status, StepStatus::kCollision) << "action " << a;
    }
  }
  EXPECT_GT(own, 0);
  // The check that trusts an earlier lift-off check sees only the landing, which is clear.
  EXPECT_TRUE(checker_->checkStepAfterLiftOff(support_, standing_, forward_).valid());
  // From a left support the right foot stands on the support's right: the lift-off is mirrored, clear of the box.
  Footstep left = support_;
  left.side = Side::kLeft;
  left.pose = Pose2D(0.0, -0.2, 0.0);
  EXPECT_TRUE(checker_->checkLiftOff(left, standing_).valid());
  ASSERT_EQ(map_->moveObstacle("box", ObstaclePose::fromXyzRpy(1.5, 1.5, 0.05, 0, 0, 0)), MapStatus::kOk);
  EXPECT_TRUE(checker_->checkLiftOff(support_, standing_).valid());
  EXPECT_EQ(checker_->checkLiftOff(support_, -1).status, StepStatus::kUnreachable);
}

TEST_F(EnvironmentStepCheckerTest, CrossingActionsPairUpOrAreUnreachable) {
  int lead = -1, trail = -1, prep = -1;
  for (int a = 0; a < checker_->actionCount(); ++a) {
    const ActionKind k = checker_->actions().kind(a);
    if (k == ActionKind::kCrossingLead && lead < 0) lead = a;
    if (k == ActionKind::kCrossingTrail && trail < 0) trail = a;
    if (k == ActionKind::kCrossingPrep && prep < 0) prep = a;
  }
  ASSERT_GE(lead, 0);
  ASSERT_GE(trail, 0);
  ASSERT_GE(prep, 0);
  EXPECT_TRUE(checker_->crossingRules()->isCrossing(lead));
  EXPECT_TRUE(checker_->crossingRules()->isCrossing(prep));
  EXPECT_FALSE(checker_->crossingRules()->isCrossing(forward_));
  // On open floor: a long forward step, the prep beside, the lead, the trail, a forward step.
  EXPECT_TRUE(checker_->checkStep(support_, forward_, prep).valid());
  EXPECT_TRUE(checker_->checkStep(support_, prep, lead).valid());
  EXPECT_TRUE(checker_->checkStep(support_, lead, trail).valid());
  EXPECT_TRUE(checker_->checkStep(support_, trail, forward_).valid());
  // A prep from the standing stance, a lead without its prep, a regular step or another lead after a lead, and a
  // trail without one: the pairing refuses them before any volume is checked.
  EXPECT_EQ(checker_->checkStep(support_, standing_, prep).status, StepStatus::kUnreachable);
  EXPECT_EQ(checker_->checkStep(support_, standing_, lead).status, StepStatus::kUnreachable);
  EXPECT_EQ(checker_->checkStep(support_, forward_, lead).status, StepStatus::kUnreachable);
  EXPECT_EQ(checker_->checkStep(support_, lead, forward_).status, StepStatus::kUnreachable);
  EXPECT_EQ(checker_->checkStep(support_, lead, lead).status, StepStatus::kUnreachable);
  EXPECT_EQ(checker_->checkStep(support_, standing_, trail).status, StepStatus::kUnreachable);
  EXPECT_TRUE(checker_->crossingRules()->follows(lead, trail));
  // The lead lands beyond every regular landing.
  double longest_regular = 0.0;
  for (int a = 0; a < checker_->actionCount(); ++a)
    if (!checker_->crossingRules()->isCrossing(a))
      longest_regular = std::max(longest_regular, checker_->actions().action(a).landing.x);
  EXPECT_GT(checker_->actions().action(lead).landing.x, longest_regular + 0.05);
}

TEST_F(EnvironmentStepCheckerTest, PlacementRespectsFloorZonesAndBounds) {
  FloorZone z;
  z.id = "wet";
  z.polygon = {{0.2, 0.0}, {0.4, 0.0}, {0.4, 0.3}, {0.2, 0.3}};
  ASSERT_EQ(zones_->setZone(z), MapStatus::kOk);
  EXPECT_EQ(checker_->checkStep(support_, standing_, forward_).status, StepStatus::kFloorZone);
  Footstep edge = support_;
  edge.pose = Pose2D(2.85, 0.0, 0.0);
  EXPECT_EQ(checker_->checkStep(edge, standing_, forward_).status, StepStatus::kOffFloor);
  Footstep nan = support_;
  nan.pose.x = NAN;
  EXPECT_EQ(checker_->checkStep(nan, standing_, forward_).status, StepStatus::kNonFinite);
  EXPECT_EQ(checker_->checkStep(support_, standing_, -1).status, StepStatus::kUnreachable);
}

TEST_F(EnvironmentStepCheckerTest, StanceActionRecoversTheActionThatLandedAFoot) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    Footstep s = support_;
    s.side = side;
    s.pose = Pose2D(0.3, -0.2, 0.7);
    for (int a = 0; a < checker_->actionCount(); a += 97) {
      if (checker_->crossingRules()->isCrossing(a))
        continue;  // a stance is described by the regular action nearest to it
      const Footstep l = checker_->landing(s, a);
      const int back = checker_->stanceAction(l, s);
      const Pose2D want = checker_->actions().action(a).landing;
      const Pose2D got = checker_->actions().action(back).landing;
      EXPECT_NEAR(got.x, want.x, 1e-9);
      EXPECT_NEAR(got.y, want.y, 1e-9);
      EXPECT_NEAR(got.yaw, want.yaw, 1e-9);
    }
  }
}

// Two actions that are each walkable can still make the swing foot cut through the stance sole: a wide turned
// support landing followed by a wide landing turned the other way. The checker refuses the pair, as the gait does.
TEST_F(EnvironmentStepCheckerTest, APairWhoseSwingCutsThroughTheStanceSoleIsUnreachable) {
  const ActionSet& set = checker_->actions();
  const double l = robot_.config.sole_length, w = robot_.config.sole_width;
  int cutting = 0, checked = 0;
  std::string error;
  auto shared = std::make_shared<const Robot>(robot_);
  GaitParameters gp;
  ASSERT_TRUE(GaitParameters::forRobot(robot_, &gp, &error)) << error;
  const WalkingPatternGenerator gait(shared, gp);
  for (int prev = 0; prev < static_cast<int>(set.size()); prev += 7) {
    // The left foot that `prev` landed the right support from, and every landing of the left foot from there.
    const Pose2D from = support_.pose.compose(set.relativeLanding(Side::kLeft, prev).relative(Pose2D()));
    for (int a = 0; a < static_cast<int>(set.size()); a += 11) {
      if (!checker_->crossingRules()->follows(prev,
                                              a)) {  // the crossing family's pairing, not the geometry, refuses these
        EXPECT_EQ(checker_->checkStep(support_, prev, a).status, StepStatus::kUnreachable);
        continue;
      }
      const Footstep to = checker_->landing(support_, a);
      const bool cuts = swingCutsThroughStance(support_.pose, from, to.pose, l, w);
      ++checked;
      EXPECT_EQ(checker_->checkStep(support_, prev, a).status == StepStatus::kUnreachable, cuts) << prev << " " << a;
      if (!cuts || cutting++ > 3 || solesOverlap(from, support_.pose, l, w, 0.0)) continue;
      // The gait refuses the same step from that stance.
      WalkState start;
      start.feet[0] = from;
      start.feet[1] = support_.pose;
      const Eigen::Vector2d c = 0.5 * (from.position() + support_.pose.position());
      start.com = Eigen::Vector3d(c.x(), c.y(), gait.comHeight());
      LowerBodyTrajectory t;
      EXPECT_EQ(gait.generate(start, {to}, 0, &t, &error), GaitStatus::kUnreachableStep);
      EXPECT_NE(error.find("pass through the stance foot"), std::string::npos) << error;
    }
  }
  EXPECT_GT(cutting, 0) << "no cutting pair among " << checked;
  EXPECT_LT(cutting, checked / 4);
  EXPECT_TRUE(checker_->checkStep(support_, standing_, forward_).valid());
}

TEST_F(EnvironmentStepCheckerTest, StanceInsideAnObstacleIsRejected) {
  Footstep left, right;
  stanceAround(Pose2D(1.0, 0.0, 0.0), robot_.config.feet_separation, &left, &right);
  EXPECT_TRUE(checker_->checkStance(left, right).valid());
  ASSERT_EQ(
      map_->setObstacle("table", ObstacleShape::box(0.4, 0.4, 0.05), ObstaclePose::fromXyzRpy(1.0, 0.1, 0.5, 0, 0, 0)),
      MapStatus::kOk);
  EXPECT_EQ(checker_->checkStance(left, right).status, StepStatus::kCollision);
}

TEST_F(EnvironmentStepCheckerTest, PlannerWalksAroundAWallWithTheEnvironmentChecker) {
  ASSERT_EQ(
      map_->setObstacle("wall", ObstacleShape::box(0.1, 1.6, 1.0), ObstaclePose::fromXyzRpy(0.8, 0.0, 0.5, 0, 0, 0)),
      MapStatus::kOk);
  PlannerParameters p;
  p.time_budget = 10.0;
  p.improvement_time = 0.0;
  FootstepPlanner planner(checker_, p);
  PlanRequest req;
  stanceAround(Pose2D(0, 0, 0), robot_.config.feet_separation, &req.left, &req.right);
  req.goal = Pose2D(1.6, 0.0, 0.0);
  const PlanResult res = planner.plan(req);
  ASSERT_EQ(res.status, PlanStatus::kSolved) << res.message;
  // The sole (a turned rectangle) against the wall's footprint, by separating axes: plans may turn round the wall's
  // end close to it, so a box around the wall would flag soles that do not touch it.
  const std::array<Eigen::Vector2d, 4> wall = {Eigen::Vector2d(0.75, -0.8), Eigen::Vector2d(0.85, -0.8),
                                               Eigen::Vector2d(0.85, 0.8), Eigen::Vector2d(0.75, 0.8)};
  auto touchesWall = [&](const Pose2D& foot) {
    const auto sole = soleCorners(foot, robot_.config.sole_length, robot_.config.sole_width);
    for (const auto* shape : {&sole, &wall}) {
      for (size_t i = 0; i < 4; ++i) {
        const Eigen::Vector2d edge = (*shape)[(i + 1) % 4] - (*shape)[i];
        const Eigen::Vector2d axis(-edge.y(), edge.x());
        double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
        for (int k = 0; k < 2; ++k) {
          for (const Eigen::Vector2d& c : k == 0 ? sole : wall) {
            lo[k] = std::min(lo[k], axis.dot(c));
            hi[k] = std::max(hi[k], axis.dot(c));
          }
        }
        if (hi[0] < lo[1] || hi[1] < lo[0]) return false;
      }
    }
    return true;
  };
  ASSERT_TRUE(touchesWall(Pose2D(0.8, 0.3, 0.2)));
  ASSERT_TRUE(touchesWall(Pose2D(0.65, -0.85, 0.0)));     // over the wall's end
  ASSERT_FALSE(touchesWall(Pose2D(0.68, -0.87, -0.98)));  // turned round it (a plan's step)
  Footstep support = res.steps.front().foot.side == Side::kLeft ? req.right : req.left;
  int previous = checker_->stanceAction(support, res.steps.front().foot.side == Side::kLeft ? req.left : req.right);
  for (const PlannedStep& s : res.steps) {
    EXPECT_TRUE(checker_->checkStep(support, previous, s.action).valid());
    EXPECT_FALSE(touchesWall(s.foot.pose)) << "a sole on the wall at " << s.foot.pose.x << ", " << s.foot.pose.y;
    support = s.foot;
    previous = s.action;
  }
}

// Moving obstacles are met where they will be when the step sweeps its volume (checkStepAt), and anywhere over the
// planning window when the step's time is not known (checkStep). The test volumes' pieces are swept at lift-off.
TEST_F(EnvironmentStepCheckerTest, AMovingObstacleIsMetWhereItWillBeWhenTheStepSweeps) {
  const Footstep landing = checker_->landing(support_, forward_);
  auto crate = [&](double y0, double vy) {
    MovingObstacle o;
    o.id = "crate";
    o.half_extents = Eigen::Vector3d(0.15, 0.15, 0.3);
    o.motion.position = Eigen::Vector3d(landing.pose.x, y0, 0.3);
    o.motion.velocity = Eigen::Vector3d(0.0, vy, 0.0);
    o.motion.still = false;
    auto m = std::make_shared<MovingObstacles>();
    m->set({o});
    return m;
  };
  // Coming at 1 m/s from 1 m to the left of the landing: free now, in the way 1 s on.
  checker_->setMovingObstacles(crate(landing.pose.y + 1.0, -1.0), 0.0, 2.0);
  EXPECT_TRUE(checker_->checkStepAt(support_, standing_, forward_, 0.0).valid());
  EXPECT_EQ(checker_->checkStepAt(support_, standing_, forward_, 1.0).status, StepStatus::kMovingObstacle);
  EXPECT_EQ(checker_->checkStep(support_, standing_, forward_).status, StepStatus::kMovingObstacle);
  // On the landing now, leaving at 1 m/s: in the way now, free once it has gone.
  checker_->setMovingObstacles(crate(landing.pose.y, 1.0), 0.0, 0.5);
  EXPECT_EQ(checker_->checkStepAt(support_, standing_, forward_, 0.0).status, StepStatus::kMovingObstacle);
  EXPECT_TRUE(checker_->checkStepAt(support_, standing_, forward_, 1.5).valid());
  // Gone from the planning window: a new step is free.
  checker_->setMovingObstacles(crate(landing.pose.y + 3.0, 1.0), 0.0, 2.0);
  EXPECT_TRUE(checker_->checkStep(support_, standing_, forward_).valid());
  checker_->setMovingObstacles(nullptr, 0.0, 0.0);
  EXPECT_TRUE(checker_->checkStep(support_, standing_, forward_).valid());
}

// A timed check says when the collision it predicts begins: the begin of the piece that meets the obstacle, after the
// step's lift-off (the warning time of a reaction runs to it); an untimed check knows no time.
TEST_F(EnvironmentStepCheckerTest, ATimedCheckSaysWhenThePredictedCollisionBegins) {
  constexpr double kDownBegin = 0.45;  // s after lift-off
  const auto checker =
      std::make_shared<EnvironmentStepChecker>(boxVolumes(robot_.config, kDownBegin), map_, zones_, robot_.config,
                                               Eigen::AlignedBox2d(Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, 3)));
  const Footstep landing = checker->landing(support_, forward_);
  MovingObstacle o;
  o.id = "crate";
  o.half_extents = Eigen::Vector3d(0.1, 0.1, 0.3);
  o.motion.position = Eigen::Vector3d(landing.pose.x + 0.1, landing.pose.y, 0.3);  // on the landing only
  o.motion.velocity = Eigen::Vector3d(0.0, 0.01, 0.0);
  o.motion.still = false;
  auto moving = std::make_shared<MovingObstacles>();
  moving->set({o});
  checker->setMovingObstacles(moving, 0.0, 2.0);
  const StepValidity timed = checker->checkStepAt(support_, standing_, forward_, 0.2);
  ASSERT_EQ(timed.status, StepStatus::kMovingObstacle);
  EXPECT_NEAR(timed.collision_after_s, kDownBegin, 1e-6);
  const StepValidity untimed = checker->checkStep(support_, standing_, forward_);
  ASSERT_EQ(untimed.status, StepStatus::kMovingObstacle);
  EXPECT_TRUE(std::isnan(untimed.collision_after_s));
  // The standing leg's box, over the swing foot at lift-off: met at once.
  o.motion.position = Eigen::Vector3d(0.0, support_.pose.y + robot_.config.feet_separation, 0.3);
  moving->set({o});
  const StepValidity at_once = checker->checkStepAt(support_, standing_, forward_, 0.2);
  ASSERT_EQ(at_once.status, StepStatus::kMovingObstacle);
  EXPECT_NEAR(at_once.collision_after_s, 0.0, 1e-6);
}

// The search checks every step near a moving obstacle against it: that check allocates nothing, timed or not, on
// top of what the map's check of the same steps allocates (FCL's octree query).
TEST_F(EnvironmentStepCheckerTest, TheMovingObstacleCheckAllocatesNothing) {
  const Footstep landing = checker_->landing(support_, forward_);
  MovingObstacle o;
  o.id = "crate";
  o.half_extents = Eigen::Vector3d(0.15, 0.15, 0.3);
  o.motion.position = Eigen::Vector3d(landing.pose.x, landing.pose.y + 1.0, 0.3);
  o.motion.velocity = Eigen::Vector3d(0.0, -1.0, 0.0);
  o.motion.still = false;
  auto moving = std::make_shared<MovingObstacles>();
  moving->set({o});
  auto counted = [&](int* met) {
    return countAllocations([&] {
      for (int i = 0; i < 50; ++i) {
        *met += checker_->checkStepAt(support_, standing_, forward_, 1.0).status == StepStatus::kMovingObstacle;
        *met += checker_->checkStepAt(support_, standing_, forward_, 0.0).valid();
        *met += checker_->checkStep(support_, standing_, forward_).status == StepStatus::kMovingObstacle;
      }
    });
  };
  int met = 0, met_without = 0;
  const long without = counted(&met_without);
  checker_->setMovingObstacles(moving, 0.0, 2.0);
  const long with = counted(&met);
  EXPECT_EQ(met, 150);  // the moving crate was met where it is in the way, and only there
  EXPECT_EQ(met_without, 50);
  EXPECT_EQ(with, without);
}

}  // namespace
}  // namespace replan
