// The simulation's pace on an injected wall clock that only the test advances: real time, lockstep at a speed or
// unpaced, the wait for the controller's command at a boundary, and falling behind (slow down, do not catch up).
#include <gtest/gtest.h>

#include <vector>

#include "replan_bullet_sim/step_pacer.h"

using namespace replan::sim;

namespace {

constexpr int64_t kMs = 1000000;

/// Wall time that moves only when the pacer sleeps or the link waits.
class FakeClock : public PacingClock {
 public:
  int64_t nowNs() override { return now_; }
  void sleepUntil(int64_t deadline_ns) override {
    ++sleeps_;
    if (deadline_ns > now_) now_ = deadline_ns;
  }
  void advance(int64_t ns) { now_ += ns; }
  int64_t now_ = 1000 * kMs;
  int sleeps_ = 0;
};

/// A controller that answers each boundary's command `answer_after_ns` of wall time after the wait began (never
/// when negative); serving it takes the whole poll time of the clock.
class FakeLink : public ControllerLink {
 public:
  explicit FakeLink(FakeClock* clock) : clock_(clock) {}
  bool connected() override { return connected_; }
  uint64_t commands() override { return commands_; }
  bool hasCommandFor(double t) override {
    if (t != asked_for_) {  // a new boundary: its wait begins now
      asked_for_ = t;
      asked_at_ = clock_->nowNs();
    }
    return has_;
  }
  void serve(int64_t max_wait_ns) override {
    ++serves_;
    clock_->advance(max_wait_ns);
    if (answer_after_ns_ >= 0 && clock_->nowNs() - asked_at_ >= answer_after_ns_) {
      has_ = true;
      ++commands_;
    }
  }
  void resendBoundary() override { resends_.push_back(clock_->nowNs()); }
  bool ok() override { return ok_; }

  /// The next boundary: no command yet.
  void nextBoundary() { has_ = false; }

  FakeClock* clock_;
  bool connected_ = true;
  bool ok_ = true;
  bool has_ = false;
  uint64_t commands_ = 0;
  int64_t answer_after_ns_ = 3 * kMs;
  double asked_for_ = -1.0;
  int64_t asked_at_ = 0;
  int serves_ = 0;
  std::vector<int64_t> resends_;
};

PacingOptions options(bool lockstep, double speed) {
  PacingOptions o;
  o.lockstep = lockstep;
  o.time_step = 0.001;
  o.speed = speed;
  o.command_timeout = 1.0;
  o.startup_timeout = 30.0;
  return o;
}

/// Wall ns that `steps` paced steps take.
int64_t pacedSteps(StepPacer* pacer, FakeClock* clock, int steps) {
  const int64_t from = clock->nowNs();
  for (int i = 0; i < steps; ++i) pacer->paceStep();
  return clock->nowNs() - from;
}

}  // namespace

TEST(StepPacer, RealTimeIsOneTimeStepOfWallTimePerStep) {
  FakeClock clock;
  StepPacer pacer(options(false, 5.0), &clock);  // the speed applies to lockstep only
  pacer.start();
  EXPECT_EQ(pacedSteps(&pacer, &clock, 1000), 1000 * kMs);
  EXPECT_EQ(pacer.resyncs(), 0u);
}

TEST(StepPacer, LockstepRunsAtSpeedTimesRealTime) {
  for (const double speed : {0.5, 1.0, 4.0}) {
    FakeClock clock;
    StepPacer pacer(options(true, speed), &clock);
    pacer.start();
    EXPECT_EQ(pacedSteps(&pacer, &clock, 1000), static_cast<int64_t>(1000 * kMs / speed)) << speed;
  }
}

TEST(StepPacer, LockstepAtSpeedZeroIsUnpaced) {
  FakeClock clock;
  StepPacer pacer(options(true, 0.0), &clock);
  pacer.start();
  EXPECT_EQ(pacedSteps(&pacer, &clock, 1000), 0);
  EXPECT_EQ(clock.sleeps_, 0);
  EXPECT_EQ(pacer.periodNs(), 0);
}

TEST(StepPacer, ASmallDebtIsCaughtUpOnTheGrid) {
  FakeClock clock;
  StepPacer pacer(options(false, 1.0), &clock);
  pacer.start();
  const int64_t start = clock.nowNs();
  clock.advance(20 * kMs);  // one slow step: 19 ms behind its deadline, under the 50 ms limit
  EXPECT_FALSE(pacer.paceStep());
  pacedSteps(&pacer, &clock, 29);  // the next 19 steps run at once, then the grid paces again
  EXPECT_EQ(clock.nowNs(), start + 30 * kMs);
  EXPECT_EQ(pacer.resyncs(), 0u);
  // The lag of the slow step and of the ones that caught up: 19, 18, ... 1 ms, then 0; none dropped for good.
  EXPECT_EQ(pacer.lag().count(), 30u);
  EXPECT_NEAR(pacer.lag().maxMs(), 19.0, 1e-9);
  EXPECT_NEAR(pacer.lag().percentileMs(0.5), 4.1, 1e-9);  // 15th of 30 lags (0 x 11, 1..19): 4 ms, its bin's top
  EXPECT_DOUBLE_EQ(pacer.behindRealTime(), 0.0);
}

TEST(StepPacer, FallingFarBehindSlowsDownInsteadOfRunningFastToCatchUp) {
  FakeClock clock;
  StepPacer pacer(options(true, 1.0), &clock);
  pacer.start();
  pacedSteps(&pacer, &clock, 10);
  clock.advance(200 * kMs);  // a step that took 200 ms (a slow controller, a busy machine)
  EXPECT_TRUE(pacer.paceStep());
  EXPECT_EQ(pacer.resyncs(), 1u);
  const int64_t resynced = clock.nowNs();
  // From the resync on, one step per period again: the 200 ms are not made up by unpaced steps.
  EXPECT_EQ(pacedSteps(&pacer, &clock, 100), 100 * kMs);
  EXPECT_EQ(clock.nowNs(), resynced + 100 * kMs);
  EXPECT_EQ(pacer.resyncs(), 1u);
  // 199 ms late at that step (past the last bin's 100 ms, reported exactly) and behind real time for good.
  EXPECT_NEAR(pacer.lag().maxMs(), 199.0, 1e-9);
  EXPECT_NEAR(pacer.lag().percentileMs(1.0), 199.0, 1e-9);
  EXPECT_NEAR(pacer.lag().percentileMs(0.99), 0.1, 1e-9);  // 110 steps, one late: p99 is on time (the 0 bin)
  EXPECT_NEAR(pacer.behindRealTime(), 0.199, 1e-12);
}

TEST(StepPacer, NoWaitOutsideLockstepOrWithoutAController) {
  FakeClock clock;
  FakeLink link(&clock);
  StepPacer real_time(options(false, 1.0), &clock);
  EXPECT_EQ(real_time.awaitCommand(0.005, &link).outcome, CommandWait::kNone);
  link.connected_ = false;
  StepPacer lockstep(options(true, 1.0), &clock);
  EXPECT_EQ(lockstep.awaitCommand(0.005, &link).outcome, CommandWait::kNone);
  EXPECT_EQ(link.serves_, 0);
  EXPECT_EQ(lockstep.lockstepFrom(), -1.0);
}

TEST(StepPacer, EachBoundaryWaitsForItsCommand) {
  FakeClock clock;
  FakeLink link(&clock);
  StepPacer pacer(options(true, 1.0), &clock);
  pacer.start();
  // The first command: the controller was starting.
  CommandWaitResult w = pacer.awaitCommand(0.0, &link);
  EXPECT_EQ(w.outcome, CommandWait::kFirstReceived);
  EXPECT_DOUBLE_EQ(w.timeout_s, 30.0);
  EXPECT_EQ(pacer.lockstepFrom(), 0.0);
  for (int b = 1; b <= 5; ++b) {
    link.nextBoundary();
    w = pacer.awaitCommand(0.005 * b, &link);
    EXPECT_EQ(w.outcome, CommandWait::kReceived) << b;
    EXPECT_TRUE(link.hasCommandFor(0.005 * b));  // never returns before the command is there
    EXPECT_NEAR(w.waited_s, 0.003, 1e-9);        // the controller's answer time, in the fake clock's wall time
    EXPECT_DOUBLE_EQ(w.timeout_s, 1.0);
  }
  EXPECT_EQ(pacer.timeouts(), 0u);
  EXPECT_EQ(pacer.lockstepFrom(), 0.0);  // from the connection on
  EXPECT_TRUE(link.resends_.empty());    // a controller answering within 0.1 s needs no clock resend
}

TEST(StepPacer, ACommandAlreadyThereCostsNoWait) {
  FakeClock clock;
  FakeLink link(&clock);
  link.commands_ = 7;
  link.has_ = true;
  StepPacer pacer(options(true, 1.0), &clock);
  const CommandWaitResult w = pacer.awaitCommand(0.010, &link);
  EXPECT_EQ(w.outcome, CommandWait::kReceived);
  EXPECT_EQ(w.waited_s, 0.0);
  EXPECT_EQ(link.serves_, 0);
}

TEST(StepPacer, AMissingCommandTimesOutAndIsCounted) {
  FakeClock clock;
  FakeLink link(&clock);
  link.commands_ = 1;  // running: the command timeout applies
  link.answer_after_ns_ = -1;
  StepPacer pacer(options(true, 1.0), &clock);
  const int64_t from = clock.nowNs();
  const CommandWaitResult w = pacer.awaitCommand(0.5, &link);
  EXPECT_EQ(w.outcome, CommandWait::kTimedOut);
  EXPECT_EQ(pacer.timeouts(), 1u);
  EXPECT_GE(clock.nowNs() - from, 1000 * kMs);  // waited the whole timeout
  EXPECT_LT(clock.nowNs() - from, 1000 * kMs + StepPacer::kPollNs + 1);
  EXPECT_TRUE(link.resends_.empty());  // resends are for a starting controller only
}

TEST(StepPacer, AStartingControllerGetsTheStartupTimeoutAndTheClockEveryTenthOfASecond) {
  FakeClock clock;
  FakeLink link(&clock);
  link.answer_after_ns_ = 350 * kMs;  // the controller's first command after 0.35 s
  StepPacer pacer(options(true, 1.0), &clock);
  const int64_t from = clock.nowNs();
  const CommandWaitResult w = pacer.awaitCommand(0.0, &link);
  EXPECT_EQ(w.outcome, CommandWait::kFirstReceived);
  EXPECT_NEAR(w.waited_s, 0.35, 1e-9);
  ASSERT_EQ(link.resends_.size(), 3u);  // after 0.1, 0.2 and 0.3 s
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_GT(link.resends_[i] - from, static_cast<int64_t>(i + 1) * 100 * kMs);
    EXPECT_LE(link.resends_[i] - from, static_cast<int64_t>(i + 1) * 100 * kMs + StepPacer::kPollNs);
  }
  EXPECT_EQ(pacer.timeouts(), 0u);
}

TEST(StepPacer, ShutdownEndsTheWait) {
  FakeClock clock;
  FakeLink link(&clock);
  link.ok_ = false;
  StepPacer pacer(options(true, 1.0), &clock);
  const CommandWaitResult w = pacer.awaitCommand(0.0, &link);
  EXPECT_EQ(w.outcome, CommandWait::kTimedOut);
  EXPECT_EQ(link.serves_, 0);
}
