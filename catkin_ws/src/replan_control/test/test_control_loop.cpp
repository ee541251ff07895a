// Algorithm 1 driven cycle by cycle (step()), and once with the real-time thread while trajectories are spliced.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "replan_control/control_loop.h"
#include "replan_control/standing_posture.h"

using namespace replan;
using namespace replan::control;

namespace {

constexpr double kDt = 0.005;

/// Records every command in a preallocated array, indexed by call.
class RecordingRobot : public RobotInterface {
 public:
  explicit RecordingRobot(size_t capacity) : commands_(capacity) {}
  void write(const JointCommandData& c) override {
    const size_t i = count_.load(std::memory_order_relaxed);
    if (i < commands_.size()) commands_[i] = c;
    count_.store(i + 1, std::memory_order_release);
  }
  size_t count() const { return count_.load(std::memory_order_acquire); }
  const JointCommandData& at(size_t i) const { return commands_[i]; }
  const JointCommandData& last() const { return commands_[count() - 1]; }

 private:
  std::vector<JointCommandData> commands_;
  std::atomic<size_t> count_{0};
};

std::shared_ptr<const Robot> hrp2c() {
  std::string error;
  auto robot = loadRobotShared("hrp2c", &error);
  EXPECT_TRUE(robot) << error;
  return robot;
}

struct Fixture {
  std::shared_ptr<const Robot> robot = hrp2c();
  RecordingRobot recorder{100000};
  ControlLoopConfig config;
  std::unique_ptr<ControlLoop> loop;
  ControlSample standing;

  Fixture() {
    config.buffer_duration = 30.0;
    config.realtime_priority = 0;
    config.lock_memory = false;
    std::string error;
    EXPECT_TRUE(standingSample(*robot, Pose2D(), &standing, &error)) << error;
    loop = std::make_unique<ControlLoop>(*robot, config, &recorder, nullptr);
    loop->setInitialPosture(standing);
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) loop->step();
  }
  /// Leg joint j of the command of cycle k (the commands of a started loop are indexed by k).
  double leg(const JointCommandData& c, int j) const { return c.position[loop->layout().leg_index[j]]; }
};

/// A smooth knee-like motion of every leg joint from the standing posture, ending at rest, tagged `amplitude`.
std::vector<ControlSample> bump(const ControlSample& from, int n, double amplitude, int swing_begin = -1,
                                int swing_end = -1) {
  std::vector<ControlSample> out;
  for (int i = 0; i < n; ++i) {
    ControlSample s = from;
    const double phase = 0.5 * (1.0 - std::cos(2.0 * M_PI * i / (n - 1)));
    for (int j = 0; j < kLegJoints; ++j) s.q[j] += amplitude * phase;
    s.support = (i >= swing_begin && i < swing_end) ? 1 : 0;
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(ControlLoop, HoldsTheStandingPostureWithTheConfigUpperBodyBeforeTheStart) {
  Fixture f;
  f.steps(3);
  ASSERT_EQ(f.recorder.count(), 3u);
  const JointCommandData& c = f.recorder.last();
  EXPECT_EQ(c.cycle, -1);
  EXPECT_EQ(f.loop->status().mode, ControlMode::kIdle);
  EXPECT_EQ(c.num_joints, f.robot->model.numActuated());
  for (int j = 0; j < kLegJoints; ++j) EXPECT_DOUBLE_EQ(f.leg(c, j), f.standing.q[j]);
  for (const auto& kv : f.robot->config.upper_body_posture) {
    const int q = f.robot->model.joints()[f.robot->model.jointIndex(kv.first)].q_index;
    EXPECT_DOUBLE_EQ(c.position[q], kv.second) << kv.first;
  }
  std::string reason;
  EXPECT_EQ(f.loop->submit(10, bump(f.standing, 50, 0.1), 1, &reason), SubmitStatus::kNotStarted);
}

TEST(ControlLoop, StartSignalStartsTheClockAtZeroAndAnEmptyBufferHolds) {
  Fixture f;
  f.steps(2);
  f.loop->requestStart();
  f.steps(5);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(f.recorder.at(2 + i).cycle, i);
  // Only k = 0 had a sample (the initial posture); the others are underruns that hold it.
  EXPECT_EQ(f.loop->statistics().underruns(), 4u);
  EXPECT_EQ(f.loop->status().mode, ControlMode::kHolding);
  for (int j = 0; j < kLegJoints; ++j) {
    EXPECT_DOUBLE_EQ(f.leg(f.recorder.last(), j), f.standing.q[j]);
    EXPECT_EQ(f.recorder.last().velocity[f.loop->layout().leg_index[j]], 0.0);
  }
}

TEST(ControlLoop, ReplacementFromK0KeepsWhatWasPlannedBeforeK0) {
  Fixture f;
  f.loop->requestStart();
  f.steps(1);  // k = 0 done
  std::string reason;
  const auto first = bump(f.standing, 200, 0.1);
  ASSERT_EQ(f.loop->submit(5, first, 1, &reason), SubmitStatus::kAccepted) << reason;
  f.steps(60);  // k = 1..60
  // Replace from k0 = 100 with a different motion that starts where the first one is at k0.
  std::vector<ControlSample> second = bump(first[95], 150, -0.05);
  ASSERT_EQ(f.loop->submit(100, second, 2, &reason), SubmitStatus::kAccepted) << reason;
  f.steps(250);
  auto command_at = [&](int64_t k) -> const JointCommandData& { return f.recorder.at(static_cast<size_t>(k)); };
  for (int64_t k = 5; k < 100; ++k) EXPECT_DOUBLE_EQ(f.leg(command_at(k), 2), first[k - 5].q[2]) << k;
  for (int64_t k = 100; k < 250; ++k) EXPECT_DOUBLE_EQ(f.leg(command_at(k), 2), second[k - 100].q[2]) << k;
  // After the end: hold the last posture, which is the rest posture of trajectory 2.
  EXPECT_DOUBLE_EQ(f.leg(command_at(300), 2), second.back().q[2]);
  EXPECT_EQ(f.loop->status().active_trajectory_id, 2u);
  EXPECT_EQ(f.loop->status().trajectories_applied, 2u);
}

TEST(ControlLoop, RefusesATrajectoryWhoseLegsJumpFromWhatTheBufferPlaysAtK0) {
  Fixture f;
  f.loop->requestStart();
  f.steps(1);
  std::string reason;
  const auto first = bump(f.standing, 200, 0.1);  // cycles 5..204, then held at rest
  ASSERT_EQ(f.loop->submit(5, first, 1, &reason), SubmitStatus::kAccepted) << reason;
  f.steps(20);
  const double tolerance = f.config.continuity_tolerance;
  // A trajectory that starts from the standing posture while the buffer plays first[95] at k0 = 100: every leg
  // joint jumps by about 0.1 rad, over the guard only when the offset below is added.
  auto shifted = [&](const ControlSample& from, double offset) {
    std::vector<ControlSample> t = bump(from, 50, 0.0);
    for (ControlSample& s : t) s.q[3] += offset;
    return t;
  };
  EXPECT_EQ(f.loop->submit(100, shifted(first[95], 1.5 * tolerance), 2, &reason), SubmitStatus::kDiscontinuous);
  EXPECT_NE(reason.find(f.loop->layout().joint_names[f.loop->layout().leg_index[3]]), std::string::npos) << reason;
  const auto third = shifted(first[95], 0.5 * tolerance);
  EXPECT_EQ(f.loop->submit(100, third, 3, &reason), SubmitStatus::kAccepted) << reason;
  // Past the buffer's end the loop holds trajectory 3's last sample, and k0 continues that one.
  const int64_t after_end = 100 + 50 + 40;
  EXPECT_EQ(f.loop->submit(after_end, shifted(third.back(), 1.5 * tolerance), 4, &reason),
            SubmitStatus::kDiscontinuous);
  f.steps(200);
  // The refused ones changed nothing: trajectory 3 played from k0 = 100, then its end held.
  EXPECT_EQ(f.loop->status().trajectories_applied, 2u);
  EXPECT_EQ(f.loop->status().active_trajectory_id, 3u);
  EXPECT_NEAR(f.leg(f.recorder.last(), 3), first[95].q[3] + 0.5 * tolerance, 1e-12);
}

TEST(ControlLoop, RefusesTrajectoriesStartingTooCloseToTheCurrentCycle) {
  Fixture f;
  f.loop->requestStart();
  f.steps(50);
  std::string reason;
  EXPECT_EQ(f.loop->submit(50, bump(f.standing, 20, 0.1), 1, &reason), SubmitStatus::kTooLate);
  EXPECT_EQ(f.loop->submit(20, bump(f.standing, 20, 0.1), 1, &reason), SubmitStatus::kTooLate);
  EXPECT_EQ(f.loop->submit(55, bump(f.standing, 20, 0.1), 1, &reason), SubmitStatus::kAccepted) << reason;
}

TEST(ControlLoop, StopFinishesTheStepInProgressThenHoldsAndRefusesUntilTheNextStart) {
  Fixture f;
  f.loop->requestStart();
  f.steps(1);
  std::string reason;
  // Single support from sample 40 to 120 of the trajectory (cycles 45..124).
  const auto walk = bump(f.standing, 300, 0.1, 40, 120);
  ASSERT_EQ(f.loop->submit(5, walk, 1, &reason), SubmitStatus::kAccepted);
  f.steps(59);  // k = 1..59, in single support
  f.loop->requestStop();
  f.steps(1);
  EXPECT_EQ(f.loop->status().mode, ControlMode::kStopping);
  f.steps(200);
  EXPECT_EQ(f.loop->status().mode, ControlMode::kHolding);
  // The touch-down sample (cycle 125, first double support) is held from then on.
  const double touch_down = walk[120].q[4];
  EXPECT_DOUBLE_EQ(f.leg(f.recorder.at(124), 4), walk[119].q[4]);
  EXPECT_DOUBLE_EQ(f.leg(f.recorder.at(125), 4), touch_down);
  EXPECT_DOUBLE_EQ(f.leg(f.recorder.last(), 4), touch_down);
  EXPECT_EQ(f.recorder.last().support, 0);
  const int64_t now = f.loop->status().cycle;
  EXPECT_EQ(f.loop->status().buffer_end, 126);
  EXPECT_EQ(f.loop->submit(now + 5, bump(walk[120], 50, 0.1), 2, &reason), SubmitStatus::kStopped);
  // A new start re-enables trajectories; the clock keeps running (no reset of k).
  f.loop->requestStart();
  f.steps(1);
  EXPECT_EQ(f.recorder.last().cycle, now + 1);
  ASSERT_EQ(f.loop->submit(now + 5, bump(walk[120], 50, 0.1), 2, &reason), SubmitStatus::kAccepted) << reason;
  f.steps(10);
  // Between the stop and the new trajectory the held posture is played, not the rest of the old walk.
  EXPECT_DOUBLE_EQ(f.leg(f.recorder.at(static_cast<size_t>(now + 4)), 4), touch_down);
  EXPECT_EQ(f.loop->status().active_trajectory_id, 2u);
}

TEST(ControlLoop, EmptyTrajectoryStopsAtTheNextTouchDown) {
  Fixture f;
  f.loop->requestStart();
  f.steps(1);
  std::string reason;
  const auto walk = bump(f.standing, 300, 0.1, 40, 120);
  ASSERT_EQ(f.loop->submit(5, walk, 1, &reason), SubmitStatus::kAccepted);
  f.steps(20);
  ASSERT_EQ(f.loop->submitEmpty(60, 2, &reason), SubmitStatus::kAccepted) << reason;
  f.steps(200);
  EXPECT_EQ(f.loop->status().buffer_end, 126);
  EXPECT_DOUBLE_EQ(f.leg(f.recorder.last(), 4), walk[120].q[4]);
  EXPECT_GT(f.loop->statistics().underruns(), 90u);
  // The held sample reported to the server is the touch-down posture.
  int64_t cycle = 0;
  EXPECT_DOUBLE_EQ(f.loop->heldSample(&cycle).q[4], walk[120].q[4]);
  EXPECT_EQ(cycle, 125);
}

TEST(ControlLoop, SplicingWhileTheThreadRunsLosesNoCycle) {
  Fixture f;
  f.loop->start();
  f.loop->requestStart();
  std::string reason;
  // Wait until the clock runs.
  while (f.loop->status().mode == ControlMode::kIdle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ControlSample from = f.standing;
  for (uint32_t id = 1; id <= 40; ++id) {
    const int64_t k0 = f.loop->status().cycle + 4;
    // Each trajectory starts where the timeline is at k0, so consecutive splices are continuous.
    auto traj = bump(from, 120, 0.02 * ((id % 3) + 1));
    SubmitStatus s = f.loop->submit(k0, traj, id, &reason);
    ASSERT_EQ(s, SubmitStatus::kAccepted) << id << ": " << reason;
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
    f.loop->collect();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  f.loop->shutdown();
  const size_t n = f.recorder.count();
  // The cycle index of consecutive commands never jumps: no cycle lost, none repeated.
  size_t first_started = 0;
  while (first_started < n && f.recorder.at(first_started).cycle < 0) ++first_started;
  ASSERT_LT(first_started + 100, n);
  for (size_t i = first_started; i < n; ++i)
    ASSERT_EQ(f.recorder.at(i).cycle, static_cast<int64_t>(i - first_started)) << i;
  EXPECT_EQ(f.loop->status().trajectories_applied + f.loop->status().trajectories_refused, 40u);
  EXPECT_EQ(f.loop->status().trajectories_refused, 0u);
  EXPECT_EQ(f.loop->statistics().cycles(), n);
}

namespace {

/// Feeds a measured state once; records whether the loop passed it to the stabilizer.
class MeasuringRobot : public RecordingRobot {
 public:
  MeasuringRobot() : RecordingRobot(100) {}
  bool readMeasured(MeasuredStateData* m) override {
    if (delivered_) return false;
    delivered_ = true;
    m->zmp = Eigen::Vector3d(0.03, 0.0, 0.0);
    return true;
  }

 private:
  bool delivered_ = false;
};

/// Shifts the left ankle pitch by a gain times the measured ZMP error in x.
class AnkleStabilizer : public Stabilizer {
 public:
  const char* name() const override { return "test ankle"; }
  bool configure(const CommandLayout& layout, std::string*) override {
    ankle_ = layout.leg_index[4];
    return true;
  }
  void correct(const ControlSample& reference, const MeasuredStateData* measured, JointCommandData* c) override {
    calls_++;
    if (measured) c->position[ankle_] += 2.0 * (measured->zmp.x() - reference.zmp.x());
  }
  int calls_ = 0;
  int ankle_ = -1;
};

}  // namespace

TEST(ControlLoop, TheStabilizerCorrectsTheCommandWithTheLatestMeasuredState) {
  auto robot = hrp2c();
  MeasuringRobot io;
  AnkleStabilizer stabilizer;
  ControlLoopConfig config;
  config.buffer_duration = 10.0;
  ControlLoop loop(*robot, config, &io, &stabilizer);
  ControlSample standing;
  std::string error;
  ASSERT_TRUE(standingSample(*robot, Pose2D(), &standing, &error)) << error;
  loop.setInitialPosture(standing);
  loop.step();
  loop.step();
  EXPECT_EQ(stabilizer.calls_, 2);
  const double expected = standing.q[4] + 2.0 * (0.03 - standing.zmp.x());
  EXPECT_NEAR(io.at(0).position[stabilizer.ankle_], expected, 1e-12);
  // The newest measurement stays available to later cycles (a stabilizer filters it as it likes).
  EXPECT_NEAR(io.at(1).position[stabilizer.ankle_], expected, 1e-12);
}
