// Walking in physics, no ROS: gait trajectories played at 200 Hz (the controller's Algorithm 1: legs from φ_lower,
// upper body fixed) into the Bullet world at 1 kHz. Measures how well the simulated free-flyer follows the plan.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>

#include "replan_bullet_sim/ankle_stabilizer.h"
#include "replan_bullet_sim/contact_monitor.h"
#include "replan_bullet_sim/fall_detector.h"
#include "replan_bullet_sim/run_monitor.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/action_set/action_set.h"
#include "replan_core/gait/multibody_zmp.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;
using namespace replan::sim;

namespace {

constexpr double kControlDt = 0.005;
constexpr double kBarDepth = 0.02;  // m, along the walk

// Builds footsteps by moving a walking frame (the feet centre) before each step; the foot lands beside it.
class StepBuilder {
 public:
  StepBuilder(const Pose2D& start, double separation) : centre_(start), separation_(separation) {}
  StepBuilder& step(Side side, double dx, double dy, double dyaw, double apex = 0.0) {
    centre_ = centre_.compose(Pose2D(dx, dy, dyaw));
    Footstep f;
    f.side = side;
    f.pose = centre_.compose(Pose2D(0.0, sideSign(side) * 0.5 * separation_, 0.0));
    f.apex_height = apex;
    steps_.push_back(f);
    return *this;
  }
  const std::vector<Footstep>& steps() const { return steps_; }
  const Pose2D& centre() const { return centre_; }

 private:
  Pose2D centre_;
  double separation_;
  std::vector<Footstep> steps_;
};

struct Tracking {
  bool fell = false;
  std::string fall_reason;
  double max_position_error = 0.0;  // m, free-flyer position, 3D
  double rms_position_error = 0.0;
  double max_horizontal_error = 0.0;
  double max_orientation_error = 0.0;  // rad
  double max_tilt_error = 0.0;         // rad, roll/pitch part
  double max_yaw_error = 0.0;          // rad
  double final_feet_error = 0.0;       // m, simulated vs planned feet centre at the end
  uint64_t obstacle_contacts = 0;
  int steps = 0;
  double seconds = 0.0;
  /// Physics steps × joints at the effort limit, from the first lift-off on (placing the robot at the start, its
  /// soles a hair above the floor, saturates the legs for a few milliseconds).
  uint64_t walking_saturations = 0;
};

void print(const char* name, const Tracking& t) {
  std::printf(
      "{\"case\": \"%s\", \"fell\": %s, \"free_flyer_error_m\": {\"max\": %.4f, \"rms\": %.4f, \"max_horizontal\": "
      "%.4f}, \"orientation_error_rad_max\": %.4f, \"tilt_error_rad_max\": %.4f, \"yaw_error_rad_max\": %.4f, "
      "\"final_feet_error_m\": %.4f, \"obstacle_contacts\": %lu, "
      "\"steps_measured\": %d, \"simulated_s\": %.1f, \"walking_saturations\": %lu}\n",
      name, t.fell ? "true" : "false", t.max_position_error, t.rms_position_error, t.max_horizontal_error,
      t.max_orientation_error, t.max_tilt_error, t.max_yaw_error, t.final_feet_error,
      static_cast<unsigned long>(t.obstacle_contacts), t.steps, t.seconds,
      static_cast<unsigned long>(t.walking_saturations));
  std::fflush(stdout);
}

class WalkingInPhysics : public ::testing::Test {
 protected:
  void SetUp() override { load("hrp2c"); }

  // `robot` with its gait from GaitParameters::forRobot, `adjust` applied to those parameters before the generator
  // is made.
  void load(const std::string& robot, const std::function<void(GaitParameters*)>& adjust = nullptr) {
    std::string error;
    robot_ = loadRobotShared(robot, &error);
    ASSERT_TRUE(robot_) << error;
    GaitParameters params;
    ASSERT_TRUE(GaitParameters::forRobot(*robot_, &params, &error)) << error;
    if (adjust) adjust(&params);
    gait_ = std::make_unique<WalkingPatternGenerator>(robot_, params);
    world_ = std::make_unique<SimulatedWorld>();
    ASSERT_EQ(world_->init(robot_, WorldOptions(), &error), WorldStatus::kOk) << error;
  }

  int addBar(double x, double height) {
    ObstacleBody bar;
    bar.id = "bar";
    bar.size = Eigen::Vector3d(kBarDepth, 1.2, height);
    bar.pose = Eigen::Isometry3d::Identity();
    bar.pose.translation() = Eigen::Vector3d(x, 0.0, 0.5 * height);
    std::string error;
    const int i = world_->addObstacle(bar, &error);
    EXPECT_GE(i, 0) << error;
    return i;
  }

  // Plays `first` and, from cycle `k0` on, `second` (when given): the controller's replacement semantics.
  // Holds the last sample for `hold_s` after the end.
  Tracking play(const LowerBodyTrajectory& first, const LowerBodyTrajectory* second = nullptr, int64_t k0 = -1,
                double hold_s = 1.0) {
    auto sampleAt = [&](int64_t k) -> const LowerBodySample& {
      const LowerBodyTrajectory& t = (second && k >= k0) ? *second : first;
      const int64_t kk = std::max(t.start_index, std::min(k, t.endIndex() - 1));
      return t.at(kk);
    };
    const LowerBodyTrajectory& last = second ? *second : first;
    const int64_t k_end = last.endIndex() + static_cast<int64_t>(hold_s / kControlDt);
    auto legs = [&](const LowerBodySample& s) {
      Vector6d l, r;
      for (int i = 0; i < 6; ++i) {
        l[i] = s.q[i];
        r[i] = s.q[6 + i];
      }
      return robot_->composeConfiguration(l, r);
    };
    const LowerBodySample& s0 = sampleAt(first.start_index);
    EXPECT_TRUE(world_->humanoid().setState(s0.base, legs(s0)));
    FallDetector fall(FallOptions{0.6 * robot_->config.standing_waist_height, 0.6});
    ContactMonitor contacts(static_cast<int>(robot_->model.links().size()), world_->numObstacles());
    RunMonitor steps(Scenario(), *world_, RunMonitorOptions());
    AnkleStabilizer stabilizer(*robot_, AnkleStabilizerOptions());
    Tracking t;
    const int64_t k_walk = first.timing.empty() ? k_end : first.timing.front().swing_begin;
    uint64_t saturations_at_walk = 0;
    double sum_sq = 0.0;
    int64_t n = 0;
    const int substeps = static_cast<int>(std::lround(kControlDt / world_->timeStep()));
    for (int64_t k = first.start_index; k < k_end; ++k) {
      if (k == k_walk) saturations_at_walk = world_->motors().saturations();
      const LowerBodySample& s = sampleAt(k);
      const LowerBodySample& s_next = sampleAt(k + 1);
      Eigen::VectorXd q = legs(s);
      const Eigen::VectorXd qd = (legs(s_next) - q) / kControlDt;
      if (use_stabilizer_) {
        const SimulatedHumanoid& h = world_->humanoid();
        stabilizer.correct(s, h.basePose(), h.baseAngularVelocity(), world_->footForces(), &q);
      }
      world_->motors().setTargets(q, qd);
      for (int i = 0; i < substeps; ++i) {
        world_->step();
        contacts.update(world_->time(), world_->contacts());
        steps.update(*world_, world_->time());
      }
      // Compare at the end of the cycle with the sample that commands it.
      const Eigen::Isometry3d base = world_->humanoid().basePose();
      const Eigen::Isometry3d& plan = s_next.base;
      const double e = (base.translation() - plan.translation()).norm();
      sum_sq += e * e;
      ++n;
      t.max_position_error = std::max(t.max_position_error, e);
      t.max_horizontal_error =
          std::max(t.max_horizontal_error, (base.translation() - plan.translation()).head<2>().norm());
      const Eigen::AngleAxisd rot(base.linear() * plan.linear().transpose());
      const Eigen::Vector3d rv = rot.angle() * rot.axis();
      t.max_orientation_error = std::max(t.max_orientation_error, rot.angle());
      t.max_tilt_error = std::max(t.max_tilt_error, rv.head<2>().norm());
      t.max_yaw_error = std::max(t.max_yaw_error, std::abs(rv.z()));
      if (fall.update(world_->time(), base)) {
        t.fell = true;
        t.fall_reason = fall.reason() + " at t=" + std::to_string(world_->time());
        break;
      }
    }
    t.rms_position_error = std::sqrt(sum_sq / std::max<int64_t>(1, n));
    const LowerBodySample& end = last.samples.back();
    const Eigen::Vector3d planned_centre = 0.5 * (end.feet[0].translation() + end.feet[1].translation());
    const Pose2D c = RunMonitor::feetCentre(*world_);
    t.final_feet_error = std::hypot(c.x - planned_centre.x(), c.y - planned_centre.y());
    t.obstacle_contacts = contacts.totalEvents();
    t.steps = steps.steps();
    t.seconds = world_->time();
    if (k_walk < k_end) t.walking_saturations = world_->motors().saturations() - saturations_at_walk;
    return t;
  }

  std::shared_ptr<const Robot> robot_;
  std::unique_ptr<WalkingPatternGenerator> gait_;
  std::unique_ptr<SimulatedWorld> world_;
  bool use_stabilizer_ = std::getenv("REPLAN_SIM_NO_STABILIZER") == nullptr;
};

TEST_F(WalkingInPhysics, StandsForSixtySeconds) {
  LowerBodyTrajectory traj;
  traj.start_index = 0;
  traj.dt = kControlDt;
  const WalkState standing = gait_->standingState(Pose2D(0.0, 0.0, 0.0));
  // A one-sample trajectory held for 60 s: the standing posture the generator starts every walk from.
  std::string error;
  StepBuilder b(Pose2D(), robot_->config.feet_separation);
  b.step(Side::kLeft, 0.0, 0.0, 0.0);
  LowerBodyTrajectory walk;
  ASSERT_EQ(gait_->generate(standing, b.steps(), 0, &walk, &error), GaitStatus::kOk) << error;
  traj.samples = {walk.samples.front()};
  traj.footsteps = walk.footsteps;
  const Tracking t = play(traj, nullptr, -1, 60.0);
  print("standing_60s", t);
  EXPECT_FALSE(t.fell) << t.fall_reason;
  EXPECT_LT(t.max_position_error, 0.01);
  EXPECT_LT(t.max_orientation_error, 0.02);
  EXPECT_EQ(t.steps, 0);
}

// The bar of the issue: 0.15 m high, 2 cm deep. Both feet step over it with the gait's obstacle steps: the leading
// foot lifts, traverses and lowers with the waist lowered; the trailing foot, starting far behind the stance foot,
// lifts with its sole pitched toe-down (test_step_over_bar checks both clearances by forward kinematics).
constexpr double kBarHeight = 0.15;
constexpr double kObstacleApex = 0.20;  // m, both steps over the bar
double barHeight() {
  return std::getenv("REPLAN_SIM_BAR_HEIGHT") ? std::atof(std::getenv("REPLAN_SIM_BAR_HEIGHT")) : kBarHeight;
}

constexpr double kBarNearFace = 0.5 + 0.12 + 0.04;  // m: 4 cm past the toes of the feet standing at x = 0.5

// `trailing_apex`: the swing apex of the trailing foot following over the bar.
std::vector<Footstep> twentySteps(double sep, double trailing_apex = kObstacleApex) {
  StepBuilder b(Pose2D(), sep);
  // Straight on, then the right foot closes beside the left at x = 0.5, its toe 4 cm short of the bar (near face
  // at 0.66): the step over the bar starts from beside the stance foot, where the legs reach furthest.
  for (int i = 0; i < 5; ++i) b.step(i % 2 ? Side::kRight : Side::kLeft, 0.1, 0, 0);
  b.step(Side::kRight, 0.0, 0, 0);
  // Over it: the left foot lands 0.33 m ahead, heel 3 cm past the far face; the right foot follows from 0.33 m
  // behind to beside it.
  b.step(Side::kLeft, 0.33, 0, 0, kObstacleApex).step(Side::kRight, 0.0, 0, 0, trailing_apex);
  // A left turn, side steps to the left, a right turn, feet together at the end.
  for (int i = 0; i < 4; ++i) b.step(i % 2 ? Side::kRight : Side::kLeft, 0.1, 0, 0.2);
  b.step(Side::kLeft, 0, 0.1, 0).step(Side::kRight, 0, 0.0, 0).step(Side::kLeft, 0, 0.1, 0).step(Side::kRight, 0, 0, 0);
  b.step(Side::kRight, 0.12, 0, -0.2).step(Side::kLeft, 0.12, 0, -0.2).step(Side::kRight, 0.12, 0, -0.2);
  b.step(Side::kLeft, 0.0, 0, 0);
  return b.steps();
}

TEST_F(WalkingInPhysics, WalksTwentyStepsWithTurnsSideStepsAndABar) {
  const std::vector<Footstep> steps = twentySteps(robot_->config.feet_separation);
  ASSERT_EQ(steps.size(), 20u);
  addBar(kBarNearFace + 0.5 * kBarDepth, barHeight());
  LowerBodyTrajectory walk;
  std::string error;
  ASSERT_EQ(gait_->generate(gait_->standingState(Pose2D()), steps, 0, &walk, &error), GaitStatus::kOk) << error;
  const Tracking t = play(walk);
  print("walk_20_steps_turns_side_bar", t);
  EXPECT_FALSE(t.fell) << t.fall_reason;
  EXPECT_EQ(t.obstacle_contacts, 0u);
  EXPECT_EQ(t.steps, 20);
  EXPECT_LT(t.max_horizontal_error, 0.05);
  EXPECT_LT(t.final_feet_error, 0.05);
}

TEST_F(WalkingInPhysics, TripsOverABarTheSwingDoesNotClear) {
  // The same walk with the trailing foot on a normal 6 cm swing: its toe catches the bar, the contact is counted
  // and the robot falls.
  addBar(kBarNearFace + 0.5 * kBarDepth, kBarHeight);
  LowerBodyTrajectory walk;
  std::string error;
  ASSERT_EQ(gait_->generate(gait_->standingState(Pose2D()), twentySteps(robot_->config.feet_separation, 0.06), 0, &walk,
                            &error),
            GaitStatus::kOk)
      << error;
  const Tracking t = play(walk);
  print("walk_trailing_foot_low_swing", t);
  EXPECT_GE(t.obstacle_contacts, 1u);
  EXPECT_TRUE(t.fell);
}

TEST_F(WalkingInPhysics, FollowsAReplanSplicedMidWalk) {
  const double sep = robot_->config.feet_separation;
  StepBuilder b(Pose2D(), sep);
  for (int i = 0; i < 8; ++i) b.step(i % 2 ? Side::kRight : Side::kLeft, 0.18, 0, 0);
  b.step(Side::kLeft, 0, 0, 0);
  LowerBodyTrajectory walk;
  std::string error;
  ASSERT_EQ(gait_->generate(gait_->standingState(Pose2D()), b.steps(), 0, &walk, &error), GaitStatus::kOk) << error;
  // Mid-walk, the planner turns left: replace every step not yet begun, from the start of step 4's double support.
  const int64_t k0 = walk.timing[4].double_support_begin;
  // Steps 0-3 are kept (their swings began before k0): the walking frame resumes from step 3's landing.
  StepBuilder turn(Pose2D(walk.footsteps[2 + 3].pose.x, 0.0, 0.0), sep);
  for (int i = 0; i < 6; ++i) turn.step(i % 2 ? Side::kRight : Side::kLeft, 0.12, 0, 0.15);
  turn.step(Side::kLeft, 0, 0, 0);
  LowerBodyTrajectory spliced;
  ASSERT_EQ(gait_->splice(walk, k0, turn.steps(), &spliced, &error), GaitStatus::kOk) << error;
  const Tracking t = play(walk, &spliced, k0);
  print("replan_splice_mid_walk", t);
  EXPECT_FALSE(t.fell) << t.fall_reason;
  EXPECT_LT(t.max_horizontal_error, 0.05);
  EXPECT_LT(t.final_feet_error, 0.05);
}

// JVRC-1, whose URDF limits every joint to 100 N m, walks without the ankle stabilizer, as in the closed loop (the
// controller's stabilizer is none): 19 straight steps of the action set's longest forward step, then one closing.
// At hrp2c's timing (0.7 s swings) its gait plans the stance knee at 0.92 of that limit, the servos saturate from the
// second step on and the waist tilts until it falls; GaitParameters::forRobot stretches the timing until the plan
// stays within max_stance_effort of the limit, which leaves the servos their headroom.
class JvrcWalkingInPhysics : public WalkingInPhysics {
 protected:
  static constexpr int kSteps = 20;
  void SetUp() override {}

  Tracking walkStraight(const std::function<void(GaitParameters*)>& adjust, StanceEffortPeak* planned) {
    load("jvrc1", adjust);
    use_stabilizer_ = false;
    const double length = ActionSetParameters::forRobot(robot_->config).x_max;
    StepBuilder b(Pose2D(), robot_->config.feet_separation);
    for (int i = 0; i + 1 < kSteps; ++i) b.step(i % 2 ? Side::kRight : Side::kLeft, length, 0, 0);
    b.step(Side::kLeft, 0.0, 0, 0);
    LowerBodyTrajectory walk;
    std::string error;
    EXPECT_EQ(gait_->generate(gait_->standingState(Pose2D()), b.steps(), 0, &walk, &error), GaitStatus::kOk) << error;
    LinkMasses masses;
    EXPECT_TRUE(masses.build(*robot_, &error)) << error;
    *planned = stanceEffortPeak(masses, *robot_, walk);
    return walk.samples.empty() ? Tracking() : play(walk);
  }
};

TEST_F(JvrcWalkingInPhysics, WalksTwentyStepsOnFlatFloorWithinItsEffortLimits) {
  StanceEffortPeak planned;
  const Tracking t = walkStraight(nullptr, &planned);
  print("jvrc1_walk_20_steps_flat", t);
  // The nominal walk forRobot timed is 6 steps of this length: the 20 plan the same torques, to a percent.
  EXPECT_LE(planned.ratio, gait_->parameters().max_stance_effort + 0.01);
  EXPECT_FALSE(t.fell) << t.fall_reason;
  EXPECT_EQ(t.steps, kSteps);
  EXPECT_LT(t.max_horizontal_error, 0.05);
  EXPECT_LT(t.final_feet_error, 0.05);
  // What is left are one-millisecond touch-down and lift-off transients of the hip roll: fewer than one a step.
  EXPECT_LT(t.walking_saturations, static_cast<uint64_t>(kSteps));
}

TEST_F(JvrcWalkingInPhysics, FallsAtTheTimingThatPlansItsKneesNearTheirLimit) {
  StanceEffortPeak planned;
  const Tracking t = walkStraight(
      [](GaitParameters* p) {
        const GaitParameters defaults;
        p->single_support = defaults.single_support;
        p->double_support = defaults.double_support;
      },
      &planned);
  print("jvrc1_walk_flat_unstretched_timing", t);
  EXPECT_GT(planned.ratio, gait_->parameters().max_stance_effort);
  EXPECT_TRUE(t.fell);
  EXPECT_GT(t.walking_saturations, static_cast<uint64_t>(kSteps));
  EXPECT_LT(t.steps, kSteps);
}

}  // namespace
