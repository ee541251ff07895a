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
  /// The controller after its start signal, holding the standing posture (its buffer ran out at k = 0).
  ControllerTimeline holdingStanding() const {
    ControllerTimeline timeline;
    timeline.mode = 2;
    timeline.cycle = 5;
    timeline.buffer_end = 1;
    timeline.held = standing;
    return timeline;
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
  // While the buffer still plays at k0 (a walk in progress), the base must continue too.
  control::TrajectoryBuffer playing(1000);
  const TrajectoryCandidate first = s.bend(s.standing, 0, 200, 0.0);
  const control::TrajectoryBuffer standing = s.buffer();
  ASSERT_EQ(playing.splice(standing, 0, 0, first.samples.data(), first.samples.size(), 1, 0.005),
            control::SpliceStatus::kOk);
  shifted = s.standing;
  shifted.base_position.x() += 0.05;
  r = v.validate(s.bend(shifted, 20, 200, 0.1), 0, playing);
  EXPECT_EQ(r.verdict, Verdict::kDiscontinuous);
  EXPECT_NE(r.reason.find("while walking"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.reanchored);
  // The base's heading too: 0.05 rad of turn at k0 is refused, 0.01 rad taken.
  shifted = s.standing;
  shifted.base_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()));
  r = v.validate(s.bend(shifted, 20, 200, 0.1), 0, playing);
  EXPECT_EQ(r.verdict, Verdict::kDiscontinuous);
  EXPECT_NE(r.reason.find("turns 0.05"), std::string::npos) << r.reason;
  shifted.base_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(v.validate(s.bend(shifted, 20, 200, 0.1), 0, playing).verdict, Verdict::kAccepted);
}

// A walk from rest (the controller holds the buffer's last, double-support sample at k0) may start its base where the
// planner measured the robot to stand, within rest_base_continuity_tolerance; its joints must still continue.
TEST(TrajectoryValidator, AWalkFromRestMayReanchorTheBaseButNotTheJoints) {
  Scene s;
  TrajectoryValidator v(*s.robot, s.config);
  ControlSample drifted = s.standing;
  drifted.base_position += Eigen::Vector3d(0.15, -0.06, 0.0);  // 16 cm of drift
  drifted.com += Eigen::Vector3d(0.15, -0.06, 0.0);            // the posture moved as a whole, CoM over the feet
  drifted.base_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  auto r = v.validate(s.bend(drifted, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kAccepted) << r.reason;
  EXPECT_TRUE(r.reanchored);
  EXPECT_NE(r.reason.find("0.161"), std::string::npos) << r.reason;
  // Within the walking tolerance nothing is re-anchored.
  ControlSample close = s.standing;
  close.base_position.x() += 0.5 * s.config.base_continuity_tolerance;
  r = v.validate(s.bend(close, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kAccepted) << r.reason;
  EXPECT_FALSE(r.reanchored);
  // Farther than the rest tolerance: not a drift.
  ControlSample far = s.standing;
  far.base_position.x() += 1.1 * s.config.rest_base_continuity_tolerance;
  r = v.validate(s.bend(far, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kDiscontinuous);
  EXPECT_NE(r.reason.find("from rest"), std::string::npos) << r.reason;
  // Turned farther than the rest tolerance (the base where it stood, its heading 0.6 rad off): refused.
  ControlSample turned = s.standing;
  turned.base_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
  r = v.validate(s.bend(turned, 20, 200, 0.1), 0, s.buffer());
  EXPECT_EQ(r.verdict, Verdict::kDiscontinuous);
  EXPECT_NE(r.reason.find("turns 0.6"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("from rest"), std::string::npos) << r.reason;
  // The joints of the standing posture do not depend on where it stands: a joint jump is still refused.
  ControlSample bent = drifted;
  bent.q[3] += 2.0 * s.config.continuity_tolerance;
  EXPECT_EQ(v.validate(s.bend(bent, 20, 200, 0.1), 0, s.buffer()).verdict, Verdict::kDiscontinuous);
  // A first sample in single support is no walk from rest.
  auto single = s.bend(drifted, 20, 200, 0.1);
  single.samples.front().support = 1;
  EXPECT_EQ(v.validate(single, 0, s.buffer()).verdict, Verdict::kDiscontinuous);
  // The tolerance is bounded by the walking one.
  ValidatorConfig bad = s.config;
  bad.rest_base_continuity_tolerance = 0.5 * bad.base_continuity_tolerance;
  std::string error;
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_NE(error.find("rest_base_continuity_tolerance"), std::string::npos) << error;
  bad = s.config;
  bad.rest_base_orientation_tolerance = 0.5 * bad.base_orientation_continuity_tolerance;
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_NE(error.find("rest_base_orientation_tolerance"), std::string::npos) << error;
}

TEST(TrajectoryGate, CountsTheWalksFromRestItReanchors) {
  Scene s;
  TrajectoryGate gate(*s.robot, s.config);
  gate.updateTimeline(s.holdingStanding());
  const auto first = s.bend(s.standing, 20, 200, 0.2, 1);
  ASSERT_TRUE(gate.offer(first, 5).accepted());
  EXPECT_EQ(gate.reanchored(), 0u);
  // After the walk, from its last sample moved by the drift.
  ControlSample drifted = gate.mirror().last();
  drifted.base_position.y() += 0.1;
  drifted.com.y() += 0.1;
  const auto r = gate.offer(s.bend(drifted, 230, 200, 0.2, 2), 215);
  EXPECT_TRUE(r.accepted()) << r.reason;
  EXPECT_EQ(gate.reanchored(), 1u);
  EXPECT_EQ(gate.accepted(), 2u);
  EXPECT_DOUBLE_EQ(gate.mirror().at(230).base_position.y(), drifted.base_position.y());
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
  ControllerTimeline timeline = s.holdingStanding();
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
