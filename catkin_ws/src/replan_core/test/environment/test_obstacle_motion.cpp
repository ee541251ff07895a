// The obstacle motion estimator: velocities from noisy 100 Hz poses, turns, dropouts, stops, outliers and jumps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "replan_core/environment/obstacle_motion.h"

using namespace replan;

namespace {

constexpr double kPeriod = 0.01;  // s, 100 Hz motion capture

/// Measured poses of a true motion with Gaussian noise (seeded).
class Mocap {
 public:
  Mocap(double position_noise, double orientation_noise, unsigned seed = 7)
      : pn_(position_noise), on_(orientation_noise), rng_(seed) {}
  ObstaclePose measure(const Eigen::Vector3d& p, double yaw) {
    ObstaclePose m;
    m.position = p + pn_ * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    const Eigen::Vector3d noise = on_ * Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
    m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(noise.norm(), noise.normalized())) *
                    Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    m.orientation.normalize();
    return m;
  }

 private:
  double pn_, on_;
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

ObstacleMotion estimate(const ObstacleMotionEstimator& e, const std::string& id, double now) {
  ObstacleMotion m;
  EXPECT_TRUE(e.at(id, now, &m));
  return m;
}

}  // namespace

TEST(ObstacleMotion, ConstantVelocityIsEstimatedAndPredicted) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.002, 0.005);
  const Eigen::Vector3d p0(1.0, 2.0, 0.3), v(1.0, -0.5, 0.0);
  double t = 0.0;
  for (int i = 0; i <= 100; ++i, t = i * kPeriod) {
    const MotionUpdate u = est.update("crate", t, mocap.measure(p0 + t * v, 0.2));
    EXPECT_EQ(u, i == 0 ? MotionUpdate::kStarted : MotionUpdate::kUpdated) << i;
  }
  const ObstacleMotion m = estimate(est, "crate", 1.0);
  EXPECT_FALSE(m.still);
  EXPECT_NEAR(m.velocity.x(), 1.0, 0.05);
  EXPECT_NEAR(m.velocity.y(), -0.5, 0.05);
  EXPECT_NEAR(m.velocity.z(), 0.0, 0.05);
  EXPECT_LT(m.angular_velocity.norm(), 1e-12);  // within its noise: reported as none
  // One second ahead: where the crate will be, within the predicted uncertainty.
  const Eigen::Vector3d truth = p0 + 2.0 * v;
  const double err = (m.predict(1.0).position - truth).norm();
  EXPECT_LT(err, 0.08);
  EXPECT_LT(err, 3.0 * m.positionSigma(1.0) + m.positionAllowance(1.0));
  // The uncertainty grows with the prediction time.
  EXPECT_LT(m.positionSigma(0.0), m.positionSigma(0.5));
  EXPECT_LT(m.positionSigma(0.5), m.positionSigma(1.5));
  EXPECT_LT(m.positionSigma(0.0), 0.005);
}

TEST(ObstacleMotion, TurningObstacleGivesItsAngularVelocity) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.002, 0.005);
  const double w = 0.8, r = 1.0;  // rad/s on a circle of 1 m: 0.8 m/s
  for (int i = 0; i <= 150; ++i) {
    const double t = i * kPeriod, a = w * t;
    est.update("cart", t, mocap.measure(Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.5), a + M_PI / 2));
  }
  const double t = 1.5, a = w * t;
  const ObstacleMotion m = estimate(est, "cart", t);
  EXPECT_NEAR(m.angular_velocity.z(), w, 0.05);
  EXPECT_NEAR(m.angular_velocity.head<2>().norm(), 0.0, 0.05);
  const Eigen::Vector3d tangent(-std::sin(a), std::cos(a), 0.0);
  EXPECT_NEAR(m.velocity.dot(tangent), w * r, 0.08);
  // The predicted heading a quarter second on follows the turn.
  const Eigen::Quaterniond q = m.predict(0.25).orientation;
  const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  EXPECT_NEAR(std::remainder(yaw - (a + 0.25 * w + M_PI / 2), 2.0 * M_PI), 0.0, 0.03);
}

TEST(ObstacleMotion, NoiseOnAStaticObstacleIsNoMotion) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.003, 0.01, 11);
  int moving = 0;
  for (int i = 0; i <= 300; ++i) {
    est.update("box", i * kPeriod, mocap.measure(Eigen::Vector3d(3.0, 0.0, 0.25), 0.0));
    if (i > 20 && !estimate(est, "box", i * kPeriod).still) ++moving;
  }
  EXPECT_EQ(moving, 0);
  const ObstacleMotion m = estimate(est, "box", 3.0);
  EXPECT_EQ(m.velocity.norm(), 0.0);
  EXPECT_NEAR(m.position.x(), 3.0, 0.003);
  EXPECT_EQ(est.outliers(), 0u);
}

TEST(ObstacleMotion, DropoutsAreBridgedAndTheEstimateGoesStale) {
  ObstacleMotionParameters params;
  ObstacleMotionEstimator est(params);
  Mocap mocap(0.002, 0.005, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d v(0.0, 1.2, 0.0);
  double last = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * kPeriod;
    if (i > 0 && u(rng) < 0.5) continue;  // half the frames dropped
    est.update("crate", t, mocap.measure(t * v, 0.0));
    last = t;
  }
  ObstacleMotion m = estimate(est, "crate", last);
  EXPECT_NEAR(m.velocity.y(), 1.2, 0.06);
  // A 0.3 s gap: the prediction bridges it, the next measurement is fused, not refused.
  const double after = last + 0.3;
  EXPECT_LT((m.predict(0.3).position - after * v).norm(), 0.03);
  EXPECT_GT(m.positionSigma(0.3), m.positionSigma(0.0));
  EXPECT_GT(m.positionSigma(0.3) + m.positionAllowance(0.3), 2.0 * m.positionSigma(0.0));
  EXPECT_EQ(est.update("crate", after, mocap.measure(after * v, 0.0)), MotionUpdate::kUpdated);
  // Not seen for longer than stale_after: the motion is no longer believed.
  m = estimate(est, "crate", after + params.stale_after + 0.01);
  EXPECT_TRUE(m.stale);
  EXPECT_TRUE(m.still);
  EXPECT_EQ(m.velocity.norm(), 0.0);
  EXPECT_FALSE(estimate(est, "crate", after + 0.1).stale);
}

TEST(ObstacleMotion, AnObstacleThatStopsIsSoonStill) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.002, 0.005, 9);
  const double v = 1.3, t_stop = 1.5;  // slides 1.95 m in 1.5 s, then stands
  auto x = [&](double t) { return v * std::min(t, t_stop); };
  double still_since = -1.0;
  for (int i = 0; i <= 250; ++i) {
    const double t = i * kPeriod;
    est.update("crate", t, mocap.measure(Eigen::Vector3d(x(t), 0.0, 0.35), 0.0));
    const ObstacleMotion m = estimate(est, "crate", t);
    if (t < t_stop - 0.05 && t > 0.3) {
      EXPECT_FALSE(m.still) << t;
    }
    if (t >= t_stop && still_since < 0.0 && m.still) still_since = t;
  }
  ASSERT_GE(still_since, t_stop);
  EXPECT_LT(still_since - t_stop, 0.3);
  const ObstacleMotion m = estimate(est, "crate", 2.5);
  EXPECT_TRUE(m.still);
  EXPECT_NEAR(m.position.x(), v * t_stop, 0.01);
  // Stopped: the prediction stays where it stands.
  EXPECT_NEAR(m.predict(1.0).position.x(), v * t_stop, 0.01);
}

TEST(ObstacleMotion, AGlitchIsRefusedAndARealJumpRestarts) {
  ObstacleMotionParameters params;
  params.jump_after = 3;
  ObstacleMotionEstimator est(params);
  Mocap mocap(0.002, 0.005, 13);
  int i = 0;
  for (; i <= 50; ++i) est.update("box", i * kPeriod, mocap.measure(Eigen::Vector3d(1.0, 1.0, 0.2), 0.0));
  // One frame 0.5 m off (a marker swap): refused, the estimate keeps its place.
  EXPECT_EQ(est.update("box", i * kPeriod, mocap.measure(Eigen::Vector3d(1.5, 1.0, 0.2), 0.0)), MotionUpdate::kOutlier);
  EXPECT_NEAR(estimate(est, "box", i * kPeriod).position.x(), 1.0, 0.005);
  ++i;
  EXPECT_EQ(est.update("box", i * kPeriod, mocap.measure(Eigen::Vector3d(1.0, 1.0, 0.2), 0.0)), MotionUpdate::kUpdated);
  // Carried away for real: the same new place three frames in a row restarts the estimate there.
  MotionUpdate u = MotionUpdate::kUpdated;
  for (int k = 0; k < 3; ++k)
    u = est.update("box", (++i) * kPeriod, mocap.measure(Eigen::Vector3d(3.0, 1.0, 0.2), 0.0));
  EXPECT_EQ(u, MotionUpdate::kJumped);
  EXPECT_NEAR(estimate(est, "box", i * kPeriod).position.x(), 3.0, 0.005);
  EXPECT_EQ(est.outliers(), 3u);
  EXPECT_EQ(est.jumps(), 1u);
}

TEST(ObstacleMotion, BadInputIsRefusedAndCounted) {
  ObstacleMotionEstimator est;
  ObstaclePose p;
  EXPECT_EQ(est.update("a", 1.0, p), MotionUpdate::kStarted);
  EXPECT_EQ(est.update("a", 1.0, p), MotionUpdate::kNotMonotonic);
  EXPECT_EQ(est.update("a", 0.5, p), MotionUpdate::kNotMonotonic);
  ObstaclePose nan = p;
  nan.position.x() = std::nan("");
  EXPECT_EQ(est.update("a", 1.2, nan), MotionUpdate::kInvalidPose);
  ObstaclePose unnormalized = p;
  unnormalized.orientation.coeffs() *= 1.5;
  EXPECT_EQ(est.update("a", 1.2, unnormalized), MotionUpdate::kInvalidPose);
  EXPECT_EQ(est.update("a", std::nan(""), p), MotionUpdate::kInvalidPose);
  EXPECT_EQ(est.refused(), 5u);
  EXPECT_EQ(est.update("a", 1.2, p), MotionUpdate::kUpdated);
  est.remove("a");
  ObstacleMotion m;
  EXPECT_FALSE(est.at("a", 1.2, &m));
}

TEST(ObstacleMotion, ParametersAreValidatedByTheirTable) {
  ObstacleMotionParameters p;
  std::string error;
  EXPECT_TRUE(p.validate(&error)) << error;
  p.position_noise = 0.0;
  EXPECT_FALSE(p.validate(&error));
  EXPECT_NE(error.find("position_noise"), std::string::npos) << error;
}

TEST(ObstacleMotion, FramesAreFusedAndAStaleObstacleStartsAnew) {
  ObstacleMotionEstimator est;
  ObstacleFrame frame(2);
  frame[0].id = "a";
  frame[1].id = "b";
  frame[1].pose.position = Eigen::Vector3d(2.0, 0.0, 0.0);
  MotionFrameResult r = est.update(frame, 0.0);
  EXPECT_EQ(r.started, 2);
  for (int i = 1; i <= 20; ++i) {
    frame[0].pose.position.x() = 0.5 * i * kPeriod;
    r = est.update(frame, i * kPeriod);
    EXPECT_EQ(r.updated, 2);
  }
  EXPECT_NEAR(estimate(est, "a", 0.2).velocity.x(), 0.5, 1e-6);
  EXPECT_TRUE(estimate(est, "b", 0.2).still);
  // "b" drops out of the frames; "a" goes on. Back after longer than stale_after, 3 m away: a new start, not an
  // outlier.
  frame.pop_back();
  for (int i = 21; i <= 100; ++i) {
    frame[0].pose.position.x() = 0.5 * i * kPeriod;
    est.update(frame, i * kPeriod);
  }
  EXPECT_TRUE(estimate(est, "b", 1.0).stale);
  EXPECT_EQ(est.update("b", 1.01, ObstaclePose(Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Quaterniond::Identity())),
            MotionUpdate::kStarted);
  EXPECT_NEAR(estimate(est, "b", 1.01).position.x(), 5.0, 1e-9);
  EXPECT_EQ(est.outliers(), 0u);
}

TEST(ObstacleMotion, AVelocityFromAFewFramesIsNotPredictedWith) {
  ObstacleMotionParameters params;
  ObstacleMotionEstimator est(params);
  int first_moving = -1;
  for (int i = 0; i < 30 && first_moving < 0; ++i) {
    est.update("crate", i * kPeriod,
               ObstaclePose(Eigen::Vector3d(1.0 * i * kPeriod, 0, 0.3), Eigen::Quaterniond::Identity()));
    if (!estimate(est, "crate", i * kPeriod).still) first_moving = i;
  }
  EXPECT_EQ(first_moving + 1, params.min_moving_samples);  // the frame that fills the window enough
}

// A bar swinging from a pivot (a pendulum, 0.7 m to its centre, 0.9 rad each way, 2 s there and back): the velocity
// it has now is not the one it keeps. Once it has reversed it is oscillating, never still (not at its swing's ends
// either, where it stands for an instant), and the envelope of its recent poses holds where it really is over the
// next 2 s at every instant.
TEST(ObstacleMotion, ASwingingBarIsCheckedAnywhereInItsRecentRange) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.002, 0.005, 11);
  const Eigen::Vector3d pivot(2.0, 0.0, 2.3);
  const double r = 0.7, amplitude = 0.9, omega = M_PI;  // rad/s: a 2 s period
  auto angle = [&](double t) { return amplitude * std::sin(omega * t); };
  auto centre = [&](double t) {
    return Eigen::Vector3d(pivot + r * Eigen::Vector3d(0.0, std::sin(angle(t)), -std::cos(angle(t))));
  };
  auto roll = [&](double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle(t), Eigen::Vector3d::UnitX())); };
  int oscillating_checked = 0;
  for (int i = 0; i <= 800; ++i) {
    const double t = i * kPeriod;
    ObstaclePose pose = mocap.measure(centre(t), 0.0);
    pose.orientation = (pose.orientation * roll(t)).normalized();
    est.update("bar", t, pose);
    const ObstacleMotion m = estimate(est, "bar", t);
    if (t < 0.5) {
      EXPECT_FALSE(m.oscillating) << t;  // no reversal yet
      continue;
    }
    if (t < 1.2) continue;  // its first reversal is at 0.5 s; the envelope spans a whole swing from 1.5 s
    ASSERT_TRUE(m.oscillating) << t;
    EXPECT_FALSE(m.still) << t;
    EXPECT_EQ(m.velocity.norm(), 0.0);
    if (t < 1.5) continue;
    ++oscillating_checked;
    // Every true centre of the next 2 s lies in the envelope (with the estimate's own uncertainty), and so does the
    // turn from the present orientation.
    for (double dt = 0.0; dt <= 2.0; dt += 0.05) {
      const Eigen::Vector3d d = (centre(t + dt) - m.predict(dt).position).cwiseAbs();
      const Eigen::Vector3d bound = m.envelope_half.array() + 3.0 * m.positionSigma(dt) + m.positionAllowance(dt);
      EXPECT_TRUE((d.array() <= bound.array()).all())
          << "t " << t << " + " << dt << ": " << d.transpose() << " outside " << bound.transpose();
      EXPECT_LE(std::abs(angle(t + dt) - angle(t)), m.envelope_rotation + 3.0 * m.rotationSigma(dt) + 0.02)
          << t << " + " << dt;
    }
  }
  EXPECT_GT(oscillating_checked, 600);
  // The range of a whole swing: about ±0.55 m across, 0.26 m up and down.
  const ObstacleMotion m = estimate(est, "bar", 8.0);
  EXPECT_NEAR(m.envelope_half.y(), r * std::sin(amplitude), 0.03);
  EXPECT_NEAR(m.envelope_half.z(), 0.5 * r * (1.0 - std::cos(amplitude)), 0.03);
  EXPECT_NEAR(m.envelope_center.y(), 0.0, 0.03);
  EXPECT_NEAR(m.envelope_rotation, amplitude, 0.05);  // at 8 s it hangs mid-swing: either end is 0.9 rad away
}

// A swing that dies away: once its last reversal is envelope_memory old it is still again, checked where it hangs.
TEST(ObstacleMotion, ASwingThatStoppedIsStillAfterTheMemory) {
  ObstacleMotionParameters p;
  ObstacleMotionEstimator est(p);
  Mocap mocap(0.002, 0.005, 12);
  auto y = [](double t) { return t < 3.0 ? 0.5 * std::sin(M_PI * t) : 0.0; };  // three half swings, then rest
  double still_since = -1.0;
  for (int i = 0; i <= 900; ++i) {
    const double t = i * kPeriod;
    est.update("bar", t, mocap.measure(Eigen::Vector3d(1.0, y(t), 1.5), 0.0));
    const ObstacleMotion m = estimate(est, "bar", t);
    if (t > 1.2 && t < 3.0 + p.envelope_memory - 1.0) {
      EXPECT_TRUE(m.oscillating) << t;
    }
    if (m.still && still_since < 0.0 && t > 3.0) still_since = t;
  }
  ASSERT_GT(still_since, 0.0);
  // The last reversal was at 2.5 s (the third swing's end).
  EXPECT_GT(still_since, 2.5 + p.envelope_memory - 0.1);
  EXPECT_LT(still_since, 2.5 + p.envelope_memory + 0.5);
  EXPECT_FALSE(estimate(est, "bar", 9.0).oscillating);
}

// A crate that slides and stops never reverses: it is never oscillating, and envelope_memory 0 turns the envelope off.
TEST(ObstacleMotion, ASlideThatStopsIsNoSwingAndTheEnvelopeCanBeOff) {
  for (const double memory : {4.0, 0.0}) {
    ObstacleMotionParameters p;
    p.envelope_memory = memory;
    ObstacleMotionEstimator est(p);
    Mocap mocap(0.002, 0.005, 13);
    int oscillating = 0;
    for (int i = 0; i <= 400; ++i) {
      const double t = i * kPeriod;
      const double x = memory > 0.0 ? 1.3 * std::min(t, 1.5) : 0.5 * std::sin(M_PI * t);
      est.update("crate", t, mocap.measure(Eigen::Vector3d(x, 0.0, 0.35), 0.0));
      oscillating += estimate(est, "crate", t).oscillating;
    }
    EXPECT_EQ(oscillating, 0) << "memory " << memory;
  }
}

// Frames dropped while the node was busy (0.8 s, longer than stale_after): the filter restarts, but the swing's
// recent range and reversal are kept, so the bar stays oscillating and its range still covers the swing.
TEST(ObstacleMotion, ASwingStaysOscillatingAcrossAGapInItsFrames) {
  ObstacleMotionEstimator est;
  Mocap mocap(0.002, 0.005, 14);
  auto y = [](double t) { return 0.5 * std::sin(M_PI * t); };
  for (int i = 0; i <= 500; ++i) {
    const double t = i * kPeriod;
    if (t > 3.0 && t < 3.8) continue;
    est.update("bar", t, mocap.measure(Eigen::Vector3d(1.0, y(t), 1.5), 0.0));
    if (t > 1.2) {
      const ObstacleMotion m = estimate(est, "bar", t);
      EXPECT_TRUE(m.oscillating) << t;
      EXPECT_GE(m.envelope_half.y(), t < 3.0 ? 0.0 : 0.45) << t;
    }
  }
}
