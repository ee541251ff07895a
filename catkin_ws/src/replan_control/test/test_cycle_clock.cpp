// The loop thread on an injected clock (what a lockstep simulator's boundaries are to the node): one cycle per period
// of that clock, on its grid, none while it stands still, lateness measured on it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "replan_control/control_loop.h"
#include "replan_control/standing_posture.h"

using namespace replan;
using namespace replan::control;

namespace {

constexpr int64_t kPeriodNs = 5000000;

/// A clock that only the test advances; sleepUntil yields briefly so that the loop can notice quit.
class ManualClock : public CycleClock {
 public:
  explicit ManualClock(int64_t start) : now_(start) {}
  int64_t nowNs() override { return now_.load(); }
  int64_t firstDeadline(int64_t period_ns) override { return (now_.load() / period_ns) * period_ns; }
  void sleepUntil(int64_t) override { std::this_thread::sleep_for(std::chrono::microseconds(100)); }
  const char* name() const override { return "manual"; }
  void set(int64_t t) { now_.store(t); }

 private:
  std::atomic<int64_t> now_;
};

class CountingRobot : public RobotInterface {
 public:
  void write(const JointCommandData&) override { count_.fetch_add(1); }
  int count() const { return count_.load(); }

 private:
  std::atomic<int> count_{0};
};

/// Waits (bounded, never asserted on) until `done` holds.
template <typename F>
bool eventually(F done) {
  for (int i = 0; i < 20000 && !done(); ++i) std::this_thread::sleep_for(std::chrono::microseconds(100));
  return done();
}

struct Fixture {
  std::string error;
  std::shared_ptr<const Robot> robot = loadRobotShared("hrp2c", &error);
  CountingRobot counter;
  ManualClock clock{1000 * kPeriodNs + 1234};  // not on the grid: the first deadline is the grid point before
  std::unique_ptr<ControlLoop> loop;

  Fixture() {
    EXPECT_TRUE(robot) << error;
    ControlLoopConfig config;
    config.buffer_duration = 5.0;
    config.realtime_priority = 0;
    config.lock_memory = false;
    ControlSample standing;
    EXPECT_TRUE(standingSample(*robot, Pose2D(), &standing, &error)) << error;
    loop = std::make_unique<ControlLoop>(*robot, config, &counter, nullptr);
    loop->setInitialPosture(standing);
    loop->setClock(&clock);
  }
};

}  // namespace

TEST(CycleClock, TheLoopRunsOneCyclePerPeriodOfItsClockAndNoneWhileItStandsStill) {
  Fixture f;
  f.loop->start();
  ASSERT_TRUE(eventually([&] { return f.counter.count() == 1; }));  // the grid point at or before the start
  std::this_thread::sleep_for(std::chrono::milliseconds(20));       // the clock does not move: no cycle
  EXPECT_EQ(f.counter.count(), 1);
  for (int k = 1; k <= 10; ++k) {
    f.clock.set((1000 + k) * kPeriodNs);
    ASSERT_TRUE(eventually([&] { return f.counter.count() == k + 1; })) << "cycle " << k;
  }
  f.loop->shutdown();
  const LatenessSnapshot s = f.loop->statistics().snapshot();
  EXPECT_EQ(s.cycles, 11u);
  EXPECT_EQ(s.late_cycles, 0u);  // each cycle ran with the clock exactly at its deadline
  EXPECT_LT(s.max_us, 2.0);      // 1234 ns on the first cycle
}

TEST(CycleClock, AClockThatJumpsAheadIsCaughtUpCycleByCycleAndCountedLate) {
  Fixture f;
  f.loop->start();
  ASSERT_TRUE(eventually([&] { return f.counter.count() == 1; }));
  f.clock.set(1004 * kPeriodNs);  // four periods at once: the simulator advanced without the controller
  ASSERT_TRUE(eventually([&] { return f.counter.count() == 5; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  f.loop->shutdown();
  EXPECT_EQ(f.counter.count(), 5);
  const LatenessSnapshot s = f.loop->statistics().snapshot();
  EXPECT_EQ(s.cycles, 5u);
  EXPECT_EQ(s.late_cycles, 3u);  // deadlines 1001, 1002 and 1003 woke 15, 10 and 5 ms late; 1004 on time
  EXPECT_NEAR(s.max_us, 15000.0, 1.0);
}
