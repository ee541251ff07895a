// The 200 Hz cycle allocates nothing: every operator new of this test binary is counted while step() runs,
// through hold, playback, a hand-over and a stop.
#include <gtest/gtest.h>

#include "replan_control/control_loop.h"
#include "replan_control/standing_posture.h"
#include "replan_core/testing/allocation_counter.h"

REPLAN_COUNT_ALLOCATIONS_IN_THIS_BINARY()

using namespace replan;
using namespace replan::control;

namespace {

class NullRobot : public RobotInterface {
 public:
  void write(const JointCommandData& c) override { last_cycle = c.cycle; }
  bool readMeasured(MeasuredStateData* m) override {
    m->zmp.x() = 0.01;
    return true;
  }
  int64_t last_cycle = -2;
};

}  // namespace

TEST(ControlLoop, AStepAllocatesNothing) {
  std::string error;
  auto robot = loadRobotShared("hrp2c", &error);
  ASSERT_TRUE(robot) << error;
  NullRobot io;
  ControlLoopConfig config;
  config.buffer_duration = 10.0;
  ControlLoop loop(*robot, config, &io, nullptr);
  ControlSample standing;
  ASSERT_TRUE(standingSample(*robot, Pose2D(), &standing, &error)) << error;
  loop.setInitialPosture(standing);
  std::vector<ControlSample> walk(400, standing);
  for (size_t i = 100; i < 200; ++i) walk[i].support = 1;

  auto counted_steps = [&](int n) {
    return countAllocations([&] {
      for (int i = 0; i < n; ++i) loop.step();
    });
  };
  // The counter sees allocations (the check below would pass vacuously otherwise).
  EXPECT_GE(countAllocations([] { delete new std::vector<double>(3); }), 2);
  EXPECT_EQ(counted_steps(5), 0);  // idle
  loop.requestStart();
  EXPECT_EQ(counted_steps(5), 0);  // start, underrun
  ASSERT_EQ(loop.submit(10, walk, 1, &error), SubmitStatus::kAccepted) << error;
  EXPECT_EQ(counted_steps(150), 0);  // hand-over, playback
  loop.requestStop();
  EXPECT_EQ(counted_steps(100), 0);  // stopping, touch-down, hold
  EXPECT_EQ(io.last_cycle, 254);     // 5 idle cycles, then k = 0..254
  EXPECT_EQ(loop.status().mode, ControlMode::kHolding);
  EXPECT_EQ(loop.status().trajectories_applied, 1u);
}
