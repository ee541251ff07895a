// Replacement semantics of the controller's buffer: the past is kept bit for bit, the future replaced.
#include <gtest/gtest.h>

#include "replan_control/trajectory_buffer.h"

using namespace replan::control;

namespace {

constexpr double kDt = 0.005;

// A sample whose joints encode (trajectory, cycle), so that any mix-up shows.
ControlSample sampleOf(double traj, int64_t k, uint8_t support = 0) {
  ControlSample s;
  for (int j = 0; j < kLegJoints; ++j) s.q[j] = traj + 1e-3 * static_cast<double>(k) + 0.01 * j;
  s.base_position = Eigen::Vector3d(1e-3 * k, traj, 0.7);
  s.support = support;
  return s;
}

std::vector<ControlSample> run(double traj, int64_t k0, int64_t n) {
  std::vector<ControlSample> v;
  for (int64_t k = k0; k < k0 + n; ++k) v.push_back(sampleOf(traj, k));
  return v;
}

TrajectoryBuffer initial(size_t capacity = 1000) {
  TrajectoryBuffer b(capacity);
  b.reset(0, sampleOf(0.0, 0));
  return b;
}

}  // namespace

TEST(TrajectoryBuffer, SpliceKeepsThePastAndReplacesTheFuture) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000), b2(1000);
  const auto first = run(1.0, 0, 100);
  ASSERT_EQ(b1.splice(b0, 0, 0, first.data(), first.size(), 1, kDt), SpliceStatus::kOk);
  ASSERT_EQ(b1.endIndex(), 100);
  const auto second = run(2.0, 50, 30);
  ASSERT_EQ(b2.splice(b1, 10, 50, second.data(), second.size(), 2, kDt), SpliceStatus::kOk);
  EXPECT_EQ(b2.beginIndex(), 10);
  EXPECT_EQ(b2.endIndex(), 80);  // the old tail after 80 is gone: replacement, not merge
  for (int64_t k = 10; k < 50; ++k) {
    // Bit-identical, velocities included: nothing before k0 is rewritten.
    EXPECT_EQ(b2.at(k).q, b1.at(k).q) << k;
    EXPECT_EQ(b2.at(k).v, b1.at(k).v) << k;
    EXPECT_EQ(b2.at(k).trajectory_id, 1u);
  }
  for (int64_t k = 50; k < 80; ++k) {
    EXPECT_EQ(b2.at(k).q, sampleOf(2.0, k).q) << k;
    EXPECT_EQ(b2.at(k).trajectory_id, 2u);
  }
  EXPECT_EQ(b2.spliceIndex(), 50);
  EXPECT_EQ(b2.trajectoryId(), 2u);
}

TEST(TrajectoryBuffer, VelocitiesAreCentralDifferencesUsingTheKeptSampleBeforeK0) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000), b2(1000);
  const auto first = run(0.0, 0, 40);  // slope 1e-3 rad per cycle = 0.2 rad/s
  ASSERT_EQ(b1.splice(b0, 0, 0, first.data(), first.size(), 1, kDt), SpliceStatus::kOk);
  std::vector<ControlSample> second;
  for (int64_t k = 20; k < 40; ++k) {
    ControlSample s = sampleOf(0.0, 20);
    for (int j = 0; j < kLegJoints; ++j) s.q[j] += 2e-3 * static_cast<double>(k - 20);  // 0.4 rad/s
    second.push_back(s);
  }
  ASSERT_EQ(b2.splice(b1, 0, 20, second.data(), second.size(), 2, kDt), SpliceStatus::kOk);
  EXPECT_NEAR(b2.at(10).v[0], 0.2, 1e-9);
  EXPECT_NEAR(b2.at(20).v[0], (1e-3 + 2e-3) / (2 * kDt), 1e-9);  // old k0-1 and new k0+1
  EXPECT_NEAR(b2.at(30).v[3], 0.4, 1e-9);
  EXPECT_NEAR(b2.at(39).v[3], 0.4, 1e-9);  // backward difference at the end
}

TEST(TrajectoryBuffer, GapAfterTheEndHoldsTheLastPostureAtRest) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000), b2(1000);
  const auto first = run(1.0, 0, 100);
  ASSERT_EQ(b1.splice(b0, 0, 0, first.data(), first.size(), 1, kDt), SpliceStatus::kOk);
  const auto second = run(2.0, 120, 10);
  ASSERT_EQ(b2.splice(b1, 90, 120, second.data(), second.size(), 2, kDt), SpliceStatus::kOk);
  for (int64_t k = 100; k < 120; ++k) {
    EXPECT_EQ(b2.at(k).q, b1.at(99).q) << k;
    for (double v : b2.at(k).v) EXPECT_EQ(v, 0.0);
  }
  EXPECT_EQ(b2.at(120).q, sampleOf(2.0, 120).q);
}

TEST(TrajectoryBuffer, RejectsSplicesIntoThePastAndBeyondCapacity) {
  TrajectoryBuffer b0 = initial(50);
  TrajectoryBuffer b1(50);
  const auto first = run(1.0, 5, 10);
  EXPECT_EQ(b1.splice(b0, 10, 5, first.data(), first.size(), 1, kDt), SpliceStatus::kInPast);
  const auto big = run(1.0, 10, 60);
  EXPECT_EQ(b1.splice(b0, 0, 10, big.data(), big.size(), 1, kDt), SpliceStatus::kCapacity);
  EXPECT_EQ(b1.splice(b0, 0, 10, first.data(), 0, 1, kDt), SpliceStatus::kBadArgument);
  EXPECT_EQ(b1.splice(b1, 0, 10, first.data(), first.size(), 1, kDt), SpliceStatus::kBadArgument);
}

TEST(TrajectoryBuffer, EmptyTrajectoryFinishesTheStepInProgressThenHolds) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000), b2(1000);
  std::vector<ControlSample> walk;
  for (int64_t k = 0; k < 200; ++k) {
    const uint8_t support = k < 20 ? 0 : k < 60 ? 1 : k < 70 ? 0 : k < 110 ? 2 : 0;
    walk.push_back(sampleOf(1.0, k, support));
  }
  ASSERT_EQ(b1.splice(b0, 0, 0, walk.data(), walk.size(), 1, kDt), SpliceStatus::kOk);
  ASSERT_EQ(b2.truncateAtTouchDown(b1, 25, 30, 2), SpliceStatus::kOk);
  EXPECT_EQ(b2.beginIndex(), 25);
  EXPECT_EQ(b2.endIndex(), 61);  // first double-support sample of the touch-down is the held one
  EXPECT_EQ(b2.last().q, b1.at(60).q);
  for (double v : b2.last().v) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(b2.at(40).q, b1.at(40).q);
  // Already in double support at k0: stop right there.
  ASSERT_EQ(b2.truncateAtTouchDown(b1, 60, 65, 3), SpliceStatus::kOk);
  EXPECT_EQ(b2.endIndex(), 66);
}

TEST(TrajectoryBuffer, BaseEndCutsTheBaseWhereTheLoopStoppedPlayingIt) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000), b2(1000);
  const auto first = run(1.0, 0, 100);
  ASSERT_EQ(b1.splice(b0, 0, 0, first.data(), first.size(), 1, kDt), SpliceStatus::kOk);
  const auto second = run(2.0, 80, 10);
  ASSERT_EQ(b2.splice(b1, 60, 80, second.data(), second.size(), 2, kDt, /*base_end=*/71), SpliceStatus::kOk);
  EXPECT_EQ(b2.at(70).q, b1.at(70).q);
  EXPECT_EQ(b2.at(75).q, b1.at(70).q);  // held, not the old samples after the cut
  EXPECT_EQ(b2.at(79).q, b1.at(70).q);
}

TEST(TrajectoryBuffer, TruncateZeroesTheHeldVelocity) {
  TrajectoryBuffer b0 = initial();
  TrajectoryBuffer b1(1000);
  const auto first = run(1.0, 0, 100);
  ASSERT_EQ(b1.splice(b0, 0, 0, first.data(), first.size(), 1, kDt), SpliceStatus::kOk);
  EXPECT_NE(b1.at(49).v[0], 0.0);
  b1.truncate(50);
  EXPECT_EQ(b1.endIndex(), 50);
  EXPECT_EQ(b1.last().v[0], 0.0);
}
