// Space-time checks against moving obstacles: a box free now but not when the robot passes, and the reverse; the
// uncertainty's growth; a spinning bar; and conservativeness against the true motion, on random cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "replan_core/environment/moving_obstacles.h"

using namespace replan;

namespace {

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

/// An obstacle estimated exactly (no uncertainty) unless told otherwise.
MovingObstacle obstacle(const Eigen::Vector3d& half, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                        double yaw_rate = 0.0) {
  MovingObstacle o;
  o.id = "o";
  o.half_extents = half;
  o.motion.position = position;
  o.motion.velocity = velocity;
  o.motion.angular_velocity = Eigen::Vector3d(0, 0, yaw_rate);
  o.motion.still = velocity.norm() == 0.0 && yaw_rate == 0.0;
  return o;
}

const Eigen::Vector3d kFoot(0.12, 0.07, 0.05);  // a sole-sized box, half extents

}  // namespace

TEST(MovingObstacles, BoxesOverlapByTheSeparatingAxes) {
  const Eigen::Vector3d h(0.5, 0.5, 0.5);
  EXPECT_TRUE(boxesOverlap(at(0, 0, 0), h, at(0.9, 0, 0), h));
  EXPECT_FALSE(boxesOverlap(at(0, 0, 0), h, at(1.1, 0, 0), h));
  // Turned 45 degrees about z and about x: the world-aligned bounds overlap, an edge axis separates them.
  Eigen::Isometry3d b = at(1.05, 1.05, 0.0, M_PI / 4);
  b.linear() = b.linear() * Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_FALSE(boxesOverlap(at(0, 0, 0), h, b, h));
  EXPECT_TRUE(boxesOverlap(at(0, 0, 0), h, at(0.8, 0.8, 0.0, M_PI / 4), h));
}

TEST(MovingObstacles, FreeNowButNotWhenTheFootPasses) {
  MovingObstacles moving;
  moving.set({obstacle({0.2, 0.2, 0.3}, {0, 0, 0.3}, {1.0, 0, 0})});  // a crate crossing at 1 m/s along x
  const Eigen::Isometry3d foot = at(1.5, 0, 0.05);
  EXPECT_FALSE(moving.boxMayTouch(foot, kFoot, 0.0, 0.5));  // the crate is still far
  EXPECT_TRUE(moving.boxMayTouch(foot, kFoot, 1.3, 1.7));   // it passes over the landing
  EXPECT_FALSE(moving.boxMayTouch(foot, kFoot, 2.0, 2.5));  // gone past
}

TEST(MovingObstacles, InTheWayNowButGoneWhenTheFootPasses) {
  MovingObstacles moving;
  moving.set({obstacle({0.2, 0.2, 0.3}, {1.5, 0, 0.3}, {1.0, 0, 0})});  // on the landing now, leaving at 1 m/s
  const Eigen::Isometry3d foot = at(1.5, 0, 0.05);
  EXPECT_TRUE(moving.boxMayTouch(foot, kFoot, 0.0, 0.2));
  EXPECT_FALSE(moving.boxMayTouch(foot, kFoot, 1.0, 1.5));
}

TEST(MovingObstacles, TheUncertaintyGrowsWithThePredictionTime) {
  MovingObstacle o = obstacle({0.2, 0.2, 0.3}, {0, 0, 0.3}, Eigen::Vector3d::Zero());
  o.motion.position_sigma = 0.001;
  o.motion.prediction_acceleration = 0.2;  // 0.5 * 0.2 * t^2 added to the standard deviation
  MovingObstacles moving(3.0);
  moving.set({o});
  const Eigen::Isometry3d foot = at(0.2 + 0.12 + 0.1, 0, 0.05);  // 10 cm from the obstacle's face
  EXPECT_FALSE(moving.boxMayTouch(foot, kFoot, 0.0, 0.5));       // 3 sigma = 7.8 cm at 0.5 s
  EXPECT_TRUE(moving.boxMayTouch(foot, kFoot, 0.5, 1.0));        // 30 cm at 1 s
}

TEST(MovingObstacles, ASpinningBarSweepsItsCircle) {
  MovingObstacles moving;
  moving.set({obstacle({1.0, 0.05, 0.05}, {0, 0, 0.3}, Eigen::Vector3d::Zero(), 1.0)});  // 2 m bar, 1 rad/s
  const Eigen::Isometry3d box = at(0.0, 0.9, 0.3);  // across the bar's circle, a quarter turn ahead
  EXPECT_FALSE(moving.boxMayTouch(box, kFoot, 0.0, 0.2));
  EXPECT_TRUE(moving.boxMayTouch(box, kFoot, 1.4, 1.7));
}

// The obstacle moving exactly as estimated: wherever its true box meets the query box at an instant of the window,
// the check says so. Random boxes, motions and windows (seeded).
TEST(MovingObstacles, NeverMissesTheTrueMotion) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MovingObstacles moving(3.0);
  int true_hits = 0, missed = 0, reported = 0;
  for (int c = 0; c < 3000; ++c) {
    const Eigen::Vector3d half(0.1 + 0.3 * std::abs(u(rng)), 0.1 + 0.3 * std::abs(u(rng)), 0.3);
    MovingObstacle o = obstacle(half, {u(rng), u(rng), 0.3}, {1.5 * u(rng), 1.5 * u(rng), 0.0}, 1.5 * u(rng));
    o.motion.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ()));
    moving.set({o});
    const Eigen::Isometry3d box = at(u(rng), u(rng), 0.1 + 0.2 * std::abs(u(rng)), M_PI * u(rng));
    const double t0 = 1.0 + u(rng), t1 = t0 + 0.4 * std::abs(u(rng));
    bool truth = false;
    for (int k = 0; k <= 50 && !truth; ++k) {
      const double t = t0 + (t1 - t0) * k / 50.0;
      const ObstaclePose p = o.motion.predict(t);
      Eigen::Isometry3d op = Eigen::Isometry3d::Identity();
      op.linear() = p.orientation.toRotationMatrix();
      op.translation() = p.position;
      truth = boxesOverlap(box, kFoot, op, half);
    }
    const bool said = moving.boxMayTouch(box, kFoot, t0, t1);
    true_hits += truth;
    reported += said;
    missed += truth && !said;
  }
  EXPECT_GT(true_hits, 150);
  EXPECT_EQ(missed, 0);
  // Conservative, not blind: the swept boxes stay close to the motion they hold.
  EXPECT_LT(reported, 2 * true_hits) << reported << " reported for " << true_hits << " true";
}

// An oscillating obstacle is where its envelope says at every instant: a hand-sized box at the far end of the swing
// is touched even while the bar is at the other end (its velocity, zero, says nothing), one beyond the range is not.
TEST(MovingObstacles, AnOscillatingObstacleIsAnywhereInItsRange) {
  MovingObstacle o = obstacle({0.04, 0.04, 0.7}, {2.0, 0.5, 1.6}, Eigen::Vector3d::Zero());
  o.motion.still = false;
  o.motion.oscillating = true;
  o.motion.envelope_center = Eigen::Vector3d(2.0, 0.0, 1.7);
  o.motion.envelope_half = Eigen::Vector3d(0.0, 0.5, 0.1);
  MovingObstacles moving;
  moving.set({o});
  const Eigen::Vector3d hand(0.05, 0.05, 0.05);
  EXPECT_TRUE(moving.boxMayTouch(at(2.0, -0.5, 1.6), hand, 0.0, 0.1));   // the swing's far end, now
  EXPECT_TRUE(moving.boxMayTouch(at(2.0, -0.5, 1.6), hand, 1.9, 2.0));   // and later
  EXPECT_FALSE(moving.boxMayTouch(at(2.0, -0.7, 1.6), hand, 0.0, 2.0));  // beyond its range
  o.motion.oscillating = false;  // the same obstacle predicted along its (zero) velocity: only where it is
  o.motion.envelope_half.setZero();
  moving.set({o});
  EXPECT_FALSE(moving.boxMayTouch(at(2.0, -0.5, 1.6), hand, 0.0, 0.1));
}
