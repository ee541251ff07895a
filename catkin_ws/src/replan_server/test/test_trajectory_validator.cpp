// The server's verdicts: each malformation is caught with its own verdict, valid trajectories pass, and the
// gate's mirror follows the controller's replacement semantics.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "replan_control/standing_posture.h"
#include "replan_server/trajectory_gate.h"

using namespace replan;
using namespace replan::server;
using replan::control::ControlSample;

namespace {

struct Scene {
  std::shared_ptr<const Robot> robot;
  ControlSample standing;
  ValidatorConfig config;
  Scene() {
    std::string error;
    robot = loadRobotShared("hrp2c", &error);
    EXPECT_TRUE(robot) << error;
    EXPECT_TRUE(control::standingSample(*robot, Pose2D(), &standing, &error)) << error;
  }
  /// A smooth bend of the knees from `from` and back, then 30 samples standing still (n samples in all).
  TrajectoryCandidate bend(const ControlSample& from, int64_t k0, int n, double amplitude, uint32_t id = 1) const {
    TrajectoryCandidate t;
    t.id = id;
    t.start_index = k0;
    t.dt = 0.005;
    t.frame_id = "map";
    t.joint_names = robot->legJointNames();
    const int moving = n - 30;
    for (int i = 0; i < n; ++i) {
      ControlSample s = from;
      const double phase = i < moving ? 0.5 * (1.0 - std::cos(2.0 * M_PI * i / (moving - 1))) : 0.0;
      for (int j : {3, 9}) s.q[j] += amplitude * phase;  // knees
      t.samples.push_back(s);
    }
    return t;
  }
  control::TrajectoryBuffer buffer() const {
    control::TrajectoryBuffer b(1000);
    b.reset(0, standing);
    return b;
  }
};

}  // namespace

TEST(TrajectoryValidator, AcceptsASmoothTrajectoryEndingAtRest) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  const auto r = v.validate(s.bend(s.standing, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kAccepted) << r.reason;
}

TEST(TrajectoryValidator, NonFiniteWrongNamesDtOrFrameAreMalformed) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  auto t = s.bend(s.standing, 20, 200, 0.1);
  t.samples[57].q[4] = std::numeric_limits<double>::quiet_NaN();
  auto r = v.validate(t, 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kMalformed);
  EXPECT_NE(r.reason.find("sample 57"), std::string::npos) << r.reason;

  t = s.bend(s.standing, 20, 200, 0.1);
  t.samples[3].com.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
  t = s.bend(s.standing, 20, 200, 0.1);
  std::swap(t.joint_names[0], t.joint_names[1]);
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
  t = s.bend(s.standing, 20, 200, 0.1);
  t.dt = 0.01;
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
  t = s.bend(s.standing, 20, 200, 0.1);
  t.frame_id = "odom";
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
  t = s.bend(s.standing, 20, 200, 0.1);
  t.samples[10].base_orientation.coeffs() *= 2.0;
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
  t = s.bend(s.standing, 20, 200, 0.1);
  for (size_t i = 0; i < t.samples.size(); ++i) t.samples[i].step_index = i < 100 ? 0 : 2;  // skips step 1
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kMalformed);
}

TEST(TrajectoryValidator, JointOutsideItsLimitIsRejected) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  auto t = s.bend(s.standing, 20, 200, 0.1);
  t.samples[100].q[3] = s.robot->legs[0].upper()[3] + 0.01;
  const auto r = v.validate(t, 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kJointLimits);
  EXPECT_NE(r.reason.find(s.robot->legJointNames()[3]), std::string::npos) << r.reason;
}

TEST(TrajectoryValidator, StartInsideTheMarginIsTooLate) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  const auto t = s.bend(s.standing, 100, 200, 0.1);
  EXPECT_EQ(v.validate(t, 100 - s.config.start_margin_cycles, s.buffer()).verdict, Verdict::kAccepted);
  EXPECT_EQ(v.validate(t, 100 - s.config.start_margin_cycles + 1, s.buffer()).verdict, Verdict::kTooLate);
  EXPECT_EQ(v.validate(t, 150, s.buffer()).verdict, Verdict::kTooLate);
}

TEST(TrajectoryValidator, AJumpFromTheBufferAtK0IsDiscontinuous) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  ControlSample shifted = s.standing;
  shifted.q[9] += 1.5 * s.config.continuity_tolerance;
  auto r = v.validate(s.bend(shifted, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kDiscontinuous);
  EXPECT_NE(r.reason.find(s.robot->legJointNames()[9]), std::string::npos) << r.reason;
  shifted = s.standing;
  shifted.q[9] += 0.5 * s.config.continuity_tolerance;
  EXPECT_EQ(v.validate(s.bend(shifted, 20, 200, 0.1), 0, s.buffer()).verdict, Verdict::kAccepted);
  shifted = s.standing;
  shifted.base_position.x() += 0.05;
  EXPECT_EQ(v.validate(s.bend(shifted, 20, 200, 0.1), 0, s.buffer()).verdict, Verdict::kDiscontinuous);
}

TEST(TrajectoryValidator, MustEndInDoubleSupportStillWithTheCoMOverTheFeet) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  auto t = s.bend(s.standing, 20, 200, 0.1);
  t.samples.resize(150);  // cut while the knees still move
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kNotAtRest);
  t = s.bend(s.standing, 20, 200, 0.1);
  t.samples.back().support = 1;
  EXPECT_EQ(v.validate(t, 0, s.buffer()).verdict, Verdict::kNotAtRest);
  t = s.bend(s.standing, 20, 200, 0.1);
  for (auto& sample : t.samples) sample.com.x() += 0.5;  // CoM half a metre ahead of the feet
  t.samples.front().com = s.standing.com;
  const auto r = v.validate(t, 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kNotAtRest);
  EXPECT_NE(r.reason.find("CoM"), std::string::npos) << r.reason;
}

TEST(TrajectoryGate, MirrorsTheControllerBufferAndCountsEveryVerdict) {
  Scene s;
  TrajectoryGate gate(*s.robot, s.config);
  const auto first = s.bend(s.standing, 20, 200, 0.2, 1);
  EXPECT_EQ(gate.offer(first, 0).verdict, Verdict::kNotStarted);
  ControllerTimeline timeline;
  timeline.mode = 2;
  timeline.cycle = 5;
  timeline.buffer_end = 1;
  timeline.held = s.standing;
  gate.updateTimeline(timeline);
  EXPECT_EQ(gate.offer(first, 5).verdict, Verdict::kAccepted);
  EXPECT_EQ(gate.mirror().endIndex(), 220);
  // A replacement from k0 = 120 must continue the first trajectory there (knees bent), not the standing pose.
  EXPECT_EQ(gate.offer(s.bend(s.standing, 120, 100, 0.1, 2), 50).verdict, Verdict::kDiscontinuous);
  const auto second = s.bend(first.samples[100], 120, 100, -0.1, 3);
  EXPECT_EQ(gate.offer(second, 50).verdict, Verdict::kAccepted);
  EXPECT_EQ(gate.mirror().endIndex(), 220);
  EXPECT_DOUBLE_EQ(gate.mirror().at(110).q[3], first.samples[90].q[3]);  // the past of the mirror is kept
  EXPECT_DOUBLE_EQ(gate.mirror().at(150).q[3], second.samples[30].q[3]);
  auto nan = second;
  nan.start_index = 160;
  nan.samples[0].q[0] = std::nan("");
  EXPECT_EQ(gate.offer(nan, 60).verdict, Verdict::kMalformed);
  gate.startSignal(false);
  EXPECT_EQ(gate.offer(s.bend(gate.mirror().last(), 300, 50, 0.1, 5), 60).verdict, Verdict::kNotStarted);
  EXPECT_EQ(gate.accepted(), 2u);
  EXPECT_EQ(gate.rejected(), 4u);
  EXPECT_EQ(gate.counts()[static_cast<size_t>(Verdict::kNotStarted)], 2u);
  EXPECT_EQ(gate.counts()[static_cast<size_t>(Verdict::kDiscontinuous)], 1u);
  EXPECT_EQ(gate.counts()[static_cast<size_t>(Verdict::kMalformed)], 1u);
  // The controller reports that it stopped our latest trajectory early: the mirror follows.
  timeline.active_trajectory_id = 3;
  timeline.buffer_end = 180;
  gate.updateTimeline(timeline);
  EXPECT_EQ(gate.mirror().endIndex(), 180);
  // A restarted controller (idle, clock back at 0) holds its standing posture again: the mirror follows.
  ControllerTimeline restarted;
  restarted.held = s.standing;
  restarted.buffer_end = 1;
  gate.updateTimeline(restarted);
  EXPECT_EQ(gate.mirror().endIndex(), 1);
  EXPECT_EQ(gate.mirror().last().q, s.standing.q);
  EXPECT_EQ(gate.offer(first, 0).verdict, Verdict::kNotStarted);
}

TEST(ConvexHull, InsideOutsideAndMargin) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
  EXPECT_TRUE(insideConvexHull(square, {0.5, 0.5}, 0.0));
  EXPECT_TRUE(insideConvexHull(square, {0.5, 0.5}, 0.4));
  EXPECT_FALSE(insideConvexHull(square, {0.5, 0.5}, 0.6));
  EXPECT_FALSE(insideConvexHull(square, {1.2, 0.5}, 0.0));
  EXPECT_TRUE(insideConvexHull(square, {1.05, 0.5}, -0.1));
}
