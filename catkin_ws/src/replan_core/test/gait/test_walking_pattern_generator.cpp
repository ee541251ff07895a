// The walking pattern generator end to end: walks of every kind, physical checks on the samples, bad input, splice.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "replan_core/gait/footstep_pattern.h"
#include "replan_core/gait/support_polygon.h"
#include "replan_core/gait/walk_timeline.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

namespace {

std::shared_ptr<const Robot> robot(const std::string& name) {
  std::string error;
  auto r = loadRobotShared(name, &error);
  EXPECT_TRUE(r) << error;
  return r;
}

const WalkingPatternGenerator& generator(const std::string& name) {
  static std::map<std::string, std::unique_ptr<WalkingPatternGenerator>> cache;
  auto& g = cache[name];
  if (!g) {
    auto r = robot(name);
    GaitParameters p;
    std::string error;
    EXPECT_TRUE(GaitParameters::forRobot(*r, &p, &error)) << error;
    g = std::make_unique<WalkingPatternGenerator>(r, p);
    EXPECT_EQ(g->initError(), "");
  }
  return *g;
}

// URDF velocity limits of the 12 leg joints, in sample order.
std::array<double, 12> velocityLimits(const Robot& r) {
  std::array<double, 12> v;
  for (int j = 0; j < 12; ++j) v[j] = r.model.joints()[r.model.jointIndex(r.legs[j / 6].jointNames()[j % 6])].velocity;
  return v;
}

double yawOf(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

LowerBodyTrajectory walk(const WalkingPatternGenerator& gen, const RegularWalk& w, int64_t start = 0) {
  const std::vector<Footstep> steps = regularWalk(Pose2D(), gen.robot().config.feet_separation, w);
  LowerBodyTrajectory t;
  std::string error;
  const GaitStatus s = gen.generate(gen.standingState(Pose2D()), steps, start, &t, &error);
  EXPECT_EQ(s, GaitStatus::kOk) << error;
  return t;
}

// Every physical property that every trajectory must have.
void expectSound(const WalkingPatternGenerator& gen, const LowerBodyTrajectory& t) {
  ASSERT_FALSE(t.samples.empty());
  const Robot& r = gen.robot();
  ASSERT_EQ(t.timing.size() + 2, t.footsteps.size());
  // Forward kinematics of the joints puts each sole where the sample says, within 1 mm and 1 mrad.
  double worst_pos = 0.0, worst_rot = 0.0;
  for (const LowerBodySample& s : t.samples) {
    for (int side = 0; side < 2; ++side) {
      const Vector6d q = Eigen::Map<const Vector6d>(s.q.data() + 6 * side);
      EXPECT_TRUE(r.legs[side].withinLimits(q)) << "joint limits";
      const Eigen::Isometry3d fk = s.base * r.legs[side].forward(q);
      worst_pos = std::max(worst_pos, (fk.translation() - s.feet[side].translation()).norm());
      worst_rot = std::max(worst_rot, Eigen::AngleAxisd(fk.linear() * s.feet[side].linear().transpose()).angle());
      EXPECT_GE(s.feet[side].translation().z(), -1e-12);
    }
    EXPECT_TRUE(s.com.allFinite() && s.base.matrix().allFinite());
  }
  EXPECT_LT(worst_pos, 1e-3);
  EXPECT_LT(worst_rot, 1e-3);
  EXPECT_EQ(t.checks.joint_limit_violations, 0);
  EXPECT_EQ(t.checks.joint_velocity_violations, 0);
  EXPECT_GT(t.checks.max_joint_speed_ratio, 0.0);
  EXPECT_LE(t.checks.max_joint_speed_ratio, 1.0);
  EXPECT_LT(t.checks.max_ik_residual, 1e-6);
  // Both the reference and the cart-table ZMP stay inside the support polygon.
  EXPECT_GT(t.checks.min_zmp_margin, 0.01);
  EXPECT_GT(t.checks.min_cart_table_zmp_margin, 0.0);
  // The whole-body CoM (all link masses) follows the planned one.
  EXPECT_LT(t.checks.max_com_tracking_error, 0.003);
  EXPECT_LT(t.checks.max_multibody_zmp_deviation, 0.15);
  EXPECT_GT(t.checks.min_multibody_zmp_margin, 0.02) << "the multibody ZMP leaves the feet";

  // Ends at rest: double support, CoM over the feet centre, still, the last samples identical.
  const LowerBodySample& last = t.samples.back();
  EXPECT_EQ(last.support, SupportPhase::kDouble);
  EXPECT_EQ(last.step_index, -1);
  const Eigen::Vector3d centre = 0.5 * (last.feet[0].translation() + last.feet[1].translation());
  EXPECT_LT((last.com - centre).head<2>().norm(), 1e-6);
  EXPECT_LT(last.com_velocity.norm(), 1e-3);
  EXPECT_LT(last.com_acceleration.norm(), 1e-3);
  EXPECT_LT(t.checks.rest_blend_correction, 0.003) << "the preview had not settled before the rest blend";
  for (size_t i = t.samples.size() - 10; i < t.samples.size(); ++i) {
    EXPECT_EQ(t.samples[i].q, last.q);
    EXPECT_TRUE(t.samples[i].base.matrix() == last.base.matrix());
  }
  EXPECT_NEAR(last.feet[0].translation().z(), 0.0, 1e-12);
  EXPECT_NEAR(last.feet[1].translation().z(), 0.0, 1e-12);
  // The feet end where the footsteps say.
  Pose2D feet[2] = {t.footsteps[0].pose, t.footsteps[1].pose};
  for (size_t i = 2; i < t.footsteps.size(); ++i) feet[static_cast<int>(t.footsteps[i].side)] = t.footsteps[i].pose;
  for (int side = 0; side < 2; ++side) {
    EXPECT_LT((last.feet[side].translation().head<2>() - feet[side].position()).norm(), 1e-9);
    EXPECT_NEAR(wrapAngle(yawOf(last.feet[side]) - feet[side].yaw), 0.0, 1e-9);
  }
  // Waist: its height (lowered by at most obstacle_waist_drop around obstacle steps, standing at the end), and
  // the heading halfway between the feet.
  bool obstacle = false;
  for (size_t i = 2; i < t.footsteps.size(); ++i)
    obstacle = obstacle || t.footsteps[i].apex_height > gen.parameters().obstacle_apex;
  const double lowest = r.config.standing_waist_height - (obstacle ? gen.parameters().obstacle_waist_drop : 0.0);
  EXPECT_NEAR(last.base.translation().z(), r.config.standing_waist_height, 1e-12);
  for (const LowerBodySample& s : t.samples) {
    EXPECT_LE(s.base.translation().z(), r.config.standing_waist_height + 1e-12);
    EXPECT_GE(s.base.translation().z(), lowest - 1e-12);
    const double a = yawOf(s.feet[0]), b = yawOf(s.feet[1]);
    EXPECT_NEAR(wrapAngle(yawOf(s.base) - (a + 0.5 * wrapAngle(b - a))), 0.0, 1e-9);
  }
  // Continuity: no joint moves faster than its URDF velocity limit; the CoM velocity changes by its acceleration
  // (no jump), and the acceleration is bounded by the ZMP staying in the feet (|a| <= g/zc * 0.3 m).
  const std::array<double, 12> vmax = velocityLimits(r);
  for (size_t i = 1; i < t.samples.size(); ++i) {
    for (int j = 0; j < 12; ++j) EXPECT_LT(std::abs(t.samples[i].q[j] - t.samples[i - 1].q[j]), vmax[j] * t.dt);
    const LowerBodySample &p = t.samples[i - 1], &c = t.samples[i];
    EXPECT_LT((c.com_velocity - p.com_velocity - 0.5 * (p.com_acceleration + c.com_acceleration) * t.dt).norm(), 1e-4);
    EXPECT_LT(c.com_acceleration.norm(), 9.81 / gen.comHeight() * 0.3);
  }
}

// The splice `s` of `t` at k0 starts with t's sample k0 and moves on from it by one step of the motion.
// The preview reacts at once to a new future, so the CoM acceleration may change within one cycle, but by
// less than what moves the cart-table ZMP by 5 cm.
void expectContinuousAt(const WalkingPatternGenerator& gen, const LowerBodyTrajectory& t, const LowerBodyTrajectory& s,
                        int64_t k0) {
  const double max_acc_step = 0.05 * 9.81 / gen.comHeight();
  ASSERT_EQ(s.start_index, k0);
  ASSERT_GE(s.samples.size(), 2u);
  const LowerBodySample &a = t.at(k0), &b = s.samples[0], &c = s.samples[1];
  EXPECT_EQ(a.q, b.q);
  EXPECT_TRUE(a.com == b.com && a.com_velocity == b.com_velocity && a.com_acceleration == b.com_acceleration);
  const std::array<double, 12> vmax = velocityLimits(gen.robot());
  for (int j = 0; j < 12; ++j) EXPECT_LT(std::abs(c.q[j] - b.q[j]), vmax[j] * t.dt) << "k0 " << k0;
  EXPECT_LT((c.com - (b.com + b.com_velocity * t.dt)).norm(), 1e-4) << "k0 " << k0;
  EXPECT_LT((c.com_velocity - (b.com_velocity + b.com_acceleration * t.dt)).norm(), 2e-3) << "k0 " << k0;
  EXPECT_LT((c.com_acceleration - b.com_acceleration).norm(), max_acc_step) << "k0 " << k0;
}

}  // namespace

TEST(WalkingPatternGenerator, StraightWalkAdvancesTheCoMByTheStrides) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 8;
  w.stride = 0.2;
  const LowerBodyTrajectory t = walk(gen, w, 1000);
  expectSound(gen, t);
  EXPECT_EQ(t.start_index, 1000);
  EXPECT_EQ(t.timing.size(), 8u);
  // 7 advancing steps of 0.2 m: the robot stops 1.4 m ahead, never moving sideways by more than the sway.
  EXPECT_NEAR(t.samples.back().com.x(), 1.4, 1e-6);
  for (const auto& s : t.samples) EXPECT_LT(std::abs(s.com.y()), 0.095);
  // The CoM never walks backwards by more than the start transient.
  for (size_t i = 1; i < t.samples.size(); ++i) EXPECT_GT(t.samples[i].com.x() - t.samples[i - 1].com.x(), -1e-4);
  // Timing: 0.6 s initial double support, then 0.7 s swings separated by 0.1 s, then 1.2 s settling.
  EXPECT_EQ(t.timing[0].double_support_begin, 1000);
  EXPECT_EQ(t.timing[0].swing_begin, 1120);
  EXPECT_EQ(t.timing[0].swing_end, 1260);
  EXPECT_EQ(t.timing[1].swing_begin, 1280);
  EXPECT_EQ(t.endIndex(), t.timing.back().swing_end + 240);
}

TEST(WalkingPatternGenerator, SupportPhasesMatchTheTimeline) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 4;
  const LowerBodyTrajectory t = walk(gen, w);
  for (size_t i = 0; i < t.timing.size(); ++i) {
    const StepTiming& st = t.timing[i];
    const Side swing = t.footsteps[i + 2].side;
    const SupportPhase single = swing == Side::kLeft ? SupportPhase::kRight : SupportPhase::kLeft;
    EXPECT_EQ(t.at(st.swing_begin - 1).support, SupportPhase::kDouble);
    EXPECT_EQ(t.at(st.swing_begin).support, single);
    EXPECT_EQ(t.at(st.swing_end - 1).support, single);
    EXPECT_EQ(t.at(st.swing_end).support, SupportPhase::kDouble);
    EXPECT_EQ(t.at(st.swing_begin).step_index, static_cast<int>(i + 2));
    // The stance foot does not move while the other one swings.
    const int stance = 1 - static_cast<int>(swing);
    EXPECT_TRUE(t.at(st.swing_begin).feet[stance].matrix() == t.at(st.swing_end - 1).feet[stance].matrix());
    // Single support: the ZMP reference sits on the stance sole centre.
    EXPECT_LT((t.at(st.swing_begin + 10).zmp - t.at(st.swing_begin).feet[stance].translation()).norm(), 1e-9);
  }
}

TEST(WalkingPatternGenerator, TurnInPlace) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  w.stride = 0.0;
  w.turn = 0.2;
  const LowerBodyTrajectory t = walk(gen, w);
  expectSound(gen, t);
  // Five turning steps of 0.2 rad: both feet and the waist end at 1.0 rad, around the same spot.
  const LowerBodySample& last = t.samples.back();
  EXPECT_NEAR(yawOf(last.base), 1.0, 1e-9);
  EXPECT_NEAR(yawOf(last.feet[0]), 1.0, 1e-9);
  EXPECT_LT(last.com.head<2>().norm(), 1e-6);
}

TEST(WalkingPatternGenerator, SideStepsToTheRight) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  w.stride = 0.0;
  w.lateral = -0.1;
  const LowerBodyTrajectory t = walk(gen, w);
  expectSound(gen, t);
  EXPECT_EQ(t.footsteps[2].side, Side::kRight);  // the foot on the side of the motion leads
  EXPECT_NEAR(t.samples.back().com.y(), -0.3, 1e-6);
  EXPECT_NEAR(t.samples.back().com.x(), 0.0, 1e-6);
}

TEST(WalkingPatternGenerator, BackwardSteps) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  w.stride = -0.15;
  const LowerBodyTrajectory t = walk(gen, w);
  expectSound(gen, t);
  EXPECT_NEAR(t.samples.back().com.x(), -0.75, 1e-6);
}

TEST(WalkingPatternGenerator, StepOverWithA25cmApex) {
  // Stepping over a bar: both feet pass it with a 0.25 m apex; the closing step is a normal one.
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 4;
  w.stride = 0.2;
  std::vector<Footstep> steps = regularWalk(Pose2D(), gen.robot().config.feet_separation, w);
  for (int i = 0; i < 3; ++i) steps[i].apex_height = 0.25;
  LowerBodyTrajectory t;
  std::string error;
  ASSERT_EQ(gen.generate(gen.standingState(Pose2D()), steps, 0, &t, &error), GaitStatus::kOk) << error;
  expectSound(gen, t);
  for (size_t i = 0; i < 3; ++i) {
    const StepTiming& st = t.timing[i];
    const int side = static_cast<int>(t.footsteps[i + 2].side);
    // The apex is the height of the sole's lowest point (a trailing foot's sole pitches toe-down about its toe).
    const double l = 0.5 * gen.robot().config.sole_length, hw = 0.5 * gen.robot().config.sole_width;
    double top = 0.0;
    for (int64_t k = st.swing_begin; k < st.swing_end; ++k) {
      double lowest = 1e9;
      for (double cx : {-l, l})
        for (double cy : {-hw, hw}) lowest = std::min(lowest, (t.at(k).feet[side] * Eigen::Vector3d(cx, cy, 0)).z());
      top = std::max(top, lowest);
    }
    EXPECT_NEAR(top, 0.25, 1e-4) << "step " << i;
    // A high step takes longer: 0.25 / 0.125 times the 0.7 s swing.
    EXPECT_EQ(st.swing_end - st.swing_begin, 280);
    // Vertical lift-off and touch-down: below 1 cm the toe edge (the pivot of a pitched sole, else moving with
    // the whole sole) moves straight up or down.
    const Eigen::Vector3d toe(l, 0.0, 0.0);
    const Eigen::Vector2d lift = (t.at(st.swing_begin).feet[side] * toe).head<2>();
    const Eigen::Vector2d land = (t.at(st.swing_end).feet[side] * toe).head<2>();
    const int64_t n = st.swing_end - st.swing_begin;
    int vertical = 0;
    for (int64_t k = st.swing_begin; k < st.swing_end; ++k) {
      const Eigen::Vector3d p = t.at(k).feet[side] * toe;
      if (p.z() >= 0.01 - 1e-9) continue;
      ++vertical;
      EXPECT_LT((p.head<2>() - (k - st.swing_begin < n / 2 ? lift : land)).norm(), 1e-9) << k;
    }
    EXPECT_GT(vertical, 10);
  }
}

TEST(WalkingPatternGenerator, GenericIkWalksTheMiniBiped) {
  const auto& gen = generator("mini_biped");
  RegularWalk w;
  w.steps = 6;
  w.stride = 0.08;
  w.apex_height = 0.03;
  const LowerBodyTrajectory t = walk(gen, w);
  expectSound(gen, t);
  EXPECT_NEAR(t.samples.back().com.x(), 0.4, 1e-6);
}

TEST(WalkingPatternGenerator, RejectsBadInputWithAReasonAndNoTrajectory) {
  const auto& gen = generator("hrp2c");
  const double sep = gen.robot().config.feet_separation;
  const WalkState start = gen.standingState(Pose2D());
  LowerBodyTrajectory t;
  std::string error;
  int line = 0;
  auto expectRejected = [&](const WalkState& s, const std::vector<Footstep>& steps, GaitStatus expected) {
    SCOPED_TRACE("case " + std::to_string(++line));
    t.samples.resize(3);
    error.clear();
    EXPECT_EQ(gen.generate(s, steps, 0, &t, &error), expected);
    EXPECT_TRUE(t.samples.empty());
    EXPECT_FALSE(error.empty());
  };
  expectRejected(start, {}, GaitStatus::kEmptySequence);
  expectRejected(start, {{Side::kLeft, Pose2D(NAN, sep / 2, 0.0), 0.05}}, GaitStatus::kNonFinite);
  expectRejected(start, {{Side::kLeft, Pose2D(0.1, sep / 2, 0.0), INFINITY}}, GaitStatus::kNonFinite);
  WalkState nan_state = start;
  nan_state.com_velocity.x() = NAN;
  expectRejected(nan_state, {{Side::kLeft, Pose2D(0.1, sep / 2, 0.0), 0.05}}, GaitStatus::kNonFinite);
  // Beyond the reach of the legs: a 1 m step, a 0.5 m lateral step, a 1 rad twist.
  expectRejected(start, {{Side::kLeft, Pose2D(1.0, sep / 2, 0.0), 0.05}}, GaitStatus::kUnreachableStep);
  EXPECT_NE(error.find("reach"), std::string::npos) << error;
  expectRejected(start, {{Side::kLeft, Pose2D(0.0, 0.6, 0.0), 0.05}}, GaitStatus::kUnreachableStep);
  expectRejected(start, {{Side::kLeft, Pose2D(0.0, sep / 2, 1.2), 0.05}}, GaitStatus::kUnreachableStep);
  // Feet overlapping, and legs crossing.
  expectRejected(start, {{Side::kLeft, Pose2D(0.05, -sep / 2 + 0.1, 0.0), 0.05}}, GaitStatus::kUnreachableStep);
  EXPECT_NE(error.find("overlap"), std::string::npos) << error;
  expectRejected(start, {{Side::kLeft, Pose2D(0.1, -sep, 0.0), 0.05}}, GaitStatus::kUnreachableStep);
  // Apex out of range.
  expectRejected(start, {{Side::kLeft, Pose2D(0.1, sep / 2, 0.0), 0.5}}, GaitStatus::kUnreachableStep);
  expectRejected(start, {{Side::kLeft, Pose2D(0.1, sep / 2, 0.0), -0.01}}, GaitStatus::kUnreachableStep);
  // A bad step later in the sequence is found too.
  std::vector<Footstep> steps = regularWalk(Pose2D(), sep, RegularWalk());
  steps[3].pose.x += 0.9;
  expectRejected(start, steps, GaitStatus::kUnreachableStep);
  EXPECT_NE(error.find("step 3"), std::string::npos) << error;
}

TEST(WalkingPatternGenerator, StepReachabilityHelper) {
  const auto& gen = generator("hrp2c");
  const double sep = gen.robot().config.feet_separation;
  EXPECT_TRUE(gen.isStepReachable(Side::kLeft, Pose2D(0.2, sep, 0.0)));
  EXPECT_TRUE(gen.isStepReachable(Side::kRight, Pose2D(-0.1, -sep - 0.05, -0.2)));
  EXPECT_FALSE(gen.isStepReachable(Side::kLeft, Pose2D(0.9, sep, 0.0)));
  EXPECT_FALSE(gen.isStepReachable(Side::kLeft, Pose2D(0.0, 0.05, 0.0)));  // overlapping
  EXPECT_FALSE(gen.isStepReachable(Side::kRight, Pose2D(0.0, sep, 0.0)));  // crossing
  std::string error;
  EXPECT_EQ(gen.checkStep(Side::kLeft, Pose2D(0.9, sep, 0.0), 0.05, &error), GaitStatus::kUnreachableStep);
  EXPECT_FALSE(error.empty());
}

TEST(WalkingPatternGenerator, SplicedTrajectoryIsContinuousAtRandomK0) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 8;
  w.stride = 0.2;
  const LowerBodyTrajectory t = walk(gen, w, 500);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> pick(t.start_index, t.endIndex() - 2);
  for (int trial = 0; trial < 12; ++trial) {
    const int64_t k0 = pick(rng);
    // The new suffix: shorter strides, from the feet after the kept steps.
    const SpliceStance stance = spliceStance(t, k0);
    const size_t kept = static_cast<size_t>(stance.kept_steps);
    RegularWalk more;
    more.steps = 4;
    more.stride = 0.1;
    more.first = stance.next == Side::kLeft ? RegularWalk::First::kLeft : RegularWalk::First::kRight;
    const std::vector<Footstep> suffix = regularWalk(stance.centre, gen.robot().config.feet_separation, more);
    LowerBodyTrajectory s;
    std::string error;
    ASSERT_EQ(gen.splice(t, k0, suffix, &s, &error), GaitStatus::kOk) << "k0 " << k0 << ": " << error;
    expectSound(gen, s);
    ASSERT_EQ(s.start_index, k0);
    expectContinuousAt(gen, t, s, k0);
    // The steps whose swing had begun are kept, with their timing; the new ones follow.
    ASSERT_EQ(s.timing.size(), kept + suffix.size());
    for (size_t i = 0; i < kept; ++i) {
      EXPECT_EQ(s.timing[i].swing_begin, t.timing[i].swing_begin);
      EXPECT_EQ(s.timing[i].swing_end, t.timing[i].swing_end);
    }
    for (size_t i = 0; i < suffix.size(); ++i) EXPECT_EQ(s.footsteps[kept + 2 + i].pose.x, suffix[i].pose.x);
    // While a kept swing finishes, the swing foot follows exactly the old path.
    if (kept > 0) {
      for (int64_t k = k0; k < std::min(t.timing[kept - 1].swing_end, s.endIndex()); ++k)
        for (int side = 0; side < 2; ++side) EXPECT_TRUE(s.at(k).feet[side].isApprox(t.at(k).feet[side], 1e-12));
    }
  }
}

TEST(WalkingPatternGenerator, SpliceWithTheSameStepsReproducesTheTrajectory) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  const LowerBodyTrajectory t = walk(gen, w);
  for (int64_t k0 :
       {t.timing[2].swing_begin + 30, t.timing[3].double_support_begin + 5, t.timing[0].swing_begin - 50}) {
    size_t kept = 0;
    while (kept < t.timing.size() && t.timing[kept].swing_begin < k0) ++kept;
    const std::vector<Footstep> suffix(t.footsteps.begin() + 2 + kept, t.footsteps.end());
    LowerBodyTrajectory s;
    std::string error;
    ASSERT_EQ(gen.splice(t, k0, suffix, &s, &error), GaitStatus::kOk) << error;
    ASSERT_EQ(s.endIndex(), t.endIndex());
    for (int64_t k = k0; k < t.endIndex(); ++k) {
      EXPECT_LT((s.at(k).com - t.at(k).com).norm(), 1e-9) << k;
      for (int j = 0; j < 12; ++j) ASSERT_NEAR(s.at(k).q[j], t.at(k).q[j], 1e-9) << k;
    }
  }
}

TEST(WalkingPatternGenerator, SpliceWithNoStepsStopsWithTheFeetTogether) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  const LowerBodyTrajectory t = walk(gen, w);
  const int64_t k0 = t.timing[2].swing_begin + 20;  // during the third swing
  LowerBodyTrajectory s;
  std::string error;
  ASSERT_EQ(gen.splice(t, k0, {}, &s, &error), GaitStatus::kOk) << error;
  expectSound(gen, s);
  // The third step lands, then one closing step brings the trailing foot beside it.
  ASSERT_EQ(s.timing.size(), 4u);
  const Pose2D rel = s.footsteps[4].pose.relative(s.footsteps[5].pose);
  EXPECT_NEAR(rel.x, 0.0, 1e-9);
  EXPECT_NEAR(std::abs(rel.y), gen.robot().config.feet_separation, 1e-9);
  EXPECT_LT(s.endIndex(), t.endIndex());
}

TEST(WalkingPatternGenerator, SpliceRejectsAnIndexOutsideTheTrajectory) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 3;
  const LowerBodyTrajectory t = walk(gen, w, 100);
  LowerBodyTrajectory s;
  std::string error;
  EXPECT_EQ(gen.splice(t, 99, {}, &s, &error), GaitStatus::kBadSpliceIndex);
  EXPECT_EQ(gen.splice(t, t.endIndex(), {}, &s, &error), GaitStatus::kBadSpliceIndex);
  EXPECT_TRUE(s.samples.empty());
  EXPECT_FALSE(error.empty());
}

TEST(WalkingPatternGenerator, CartTableAndMultibodyZmpStayInsideTheSupportPolygon) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 6;
  w.stride = 0.25;
  const LowerBodyTrajectory t = walk(gen, w);
  const double zc_g = gen.comHeight() / 9.81;
  const double l = gen.robot().config.sole_length, wd = gen.robot().config.sole_width;
  for (const LowerBodySample& s : t.samples) {
    std::vector<Eigen::Vector2d> poly;
    auto pose = [](const Eigen::Isometry3d& f) { return Pose2D(f.translation().x(), f.translation().y(), yawOf(f)); };
    if (s.support == SupportPhase::kDouble)
      poly = supportPolygon(pose(s.feet[0]), pose(s.feet[1]), l, wd);
    else
      poly = supportPolygon(pose(s.feet[s.support == SupportPhase::kLeft ? 0 : 1]), l, wd);
    EXPECT_GT(polygonMargin(poly, s.zmp.head<2>()), 0.01);
    EXPECT_GT(polygonMargin(poly, s.com.head<2>() - zc_g * s.com_acceleration.head<2>()), 0.0);
  }
  EXPECT_GT(t.checks.min_cart_table_zmp_margin, 0.0);
}

TEST(WalkingPatternGenerator, SpliceInEveryPhase) {
  // k0 in the initial double support (the new walk starts with the other foot), in a double support between
  // steps (new steps from the other foot than planned), during a swing, and in the final settle (walk on).
  const auto& gen = generator("hrp2c");
  const double sep = gen.robot().config.feet_separation;
  RegularWalk w;
  w.steps = 5;
  const LowerBodyTrajectory t = walk(gen, w);
  struct Case {
    int64_t k0;
    bool flip_first_foot;
  };
  const Case cases[] = {{t.timing[0].double_support_begin + 30, true},  {t.timing[2].double_support_begin + 10, true},
                        {t.timing[2].double_support_begin + 10, false}, {t.timing[3].swing_begin + 70, false},
                        {t.timing.back().swing_end + 100, false},       {t.endIndex() - 1, false}};
  for (const Case& c : cases) {
    const SpliceStance stance = spliceStance(t, c.k0);
    RegularWalk more;
    more.steps = 3;
    more.stride = 0.15;
    const Side first = c.flip_first_foot ? otherSide(stance.next) : stance.next;
    more.first = first == Side::kLeft ? RegularWalk::First::kLeft : RegularWalk::First::kRight;
    LowerBodyTrajectory s;
    std::string error;
    ASSERT_EQ(gen.splice(t, c.k0, regularWalk(stance.centre, sep, more), &s, &error), GaitStatus::kOk)
        << "k0 " << c.k0 << ": " << error;
    SCOPED_TRACE("k0 " + std::to_string(c.k0));
    expectSound(gen, s);
    expectContinuousAt(gen, t, s, c.k0);
    EXPECT_EQ(s.footsteps[2 + stance.kept_steps].side, first);
    // The new first swing never starts before a full double support has shifted the weight.
    const StepTiming& st = s.timing[stance.kept_steps];
    EXPECT_GE(st.swing_begin, c.k0);
    EXPECT_NEAR(s.samples.back().com.x(), stance.centre.x + 0.3, 1e-6);
  }
}

TEST(WalkingPatternGenerator, GenericIkGivesTheSameWalkAsTheClosedFormOnHrp2c) {
  auto r = robot("hrp2c");
  GaitParameters p;
  std::string error;
  ASSERT_TRUE(GaitParameters::forRobot(*r, &p, &error)) << error;
  p.closed_form_ik = false;
  const WalkingPatternGenerator generic(r, p);
  const auto& closed = generator("hrp2c");
  RegularWalk w;
  w.steps = 5;
  w.turn = 0.1;
  const LowerBodyTrajectory a = walk(closed, w), b = walk(generic, w);
  expectSound(generic, b);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i)
    for (int j = 0; j < 12; ++j) ASSERT_NEAR(a.samples[i].q[j], b.samples[i].q[j], 1e-6) << i;
}

TEST(WalkingPatternGenerator, RejectsANonFiniteInitialFoot) {
  const auto& gen = generator("hrp2c");
  WalkState s = gen.standingState(Pose2D());
  s.feet[1].yaw = NAN;
  LowerBodyTrajectory t;
  std::string error;
  EXPECT_EQ(gen.generate(s, regularWalk(Pose2D(), 0.19, RegularWalk()), 0, &t, &error), GaitStatus::kNonFinite);
  EXPECT_TRUE(t.samples.empty());
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  // A CoM off the cart-table height is refused rather than silently moved.
  s = gen.standingState(Pose2D());
  s.com.z() += 0.1;
  EXPECT_EQ(gen.generate(s, regularWalk(Pose2D(), 0.19, RegularWalk()), 0, &t, &error), GaitStatus::kBadParameters);
  EXPECT_TRUE(t.samples.empty());
}

TEST(WalkingPatternGenerator, SpliceIntoItselfAndFailureLeavesNoTrajectory) {
  const auto& gen = generator("hrp2c");
  RegularWalk w;
  w.steps = 4;
  LowerBodyTrajectory t = walk(gen, w);
  const LowerBodyTrajectory original = t;
  std::string error;
  // A failing splice into another trajectory empties it; into the current one leaves it untouched.
  LowerBodyTrajectory other = t;
  const std::vector<Footstep> bad = {{Side::kLeft, Pose2D(3.0, 0.1, 0.0), 0.05}};
  EXPECT_EQ(gen.splice(t, t.timing[1].swing_begin + 10, bad, &other, &error), GaitStatus::kUnreachableStep);
  EXPECT_TRUE(other.samples.empty());
  EXPECT_EQ(gen.splice(t, t.timing[1].swing_begin + 10, bad, &t, &error), GaitStatus::kUnreachableStep);
  ASSERT_EQ(t.samples.size(), original.samples.size());
  // A good splice into itself replaces it from k0 on.
  const int64_t k0 = t.timing[1].swing_begin + 10;
  ASSERT_EQ(gen.splice(t, k0, {}, &t, &error), GaitStatus::kOk) << error;
  EXPECT_EQ(t.start_index, k0);
  expectContinuousAt(gen, original, t, k0);
  expectSound(gen, t);
}

// The planner's walk towards (1.0, 0.5) on the open floor, long turned steps of its action set. The second swing,
// right after the first step from rest, would move l_ankle_pitch at 5.03 rad/s (limit 5.00) in the nominal 0.70 s:
// the generator stretches the swings that need it, just enough, instead of refusing the walk.
TEST(WalkingPatternGenerator, ASwingTooFastForItsJointsIsStretchedNotRefused) {
  const auto& gen = generator("hrp2c");
  const std::vector<Footstep> steps = {
      {Side::kRight, Pose2D(0.240, -0.065, 0.300), 0.05},      {Side::kLeft, Pose2D(0.386535, 0.273419, 0.525), 0.05},
      {Side::kRight, Pose2D(0.704480, 0.203339, 0.450), 0.05}, {Side::kLeft, Pose2D(0.824895, 0.505829, 0.150), 0.05},
      {Side::kRight, Pose2D(1.001604, 0.340378, 0.0), 0.05},   {Side::kLeft, Pose2D(1.001604, 0.530378, 0.0), 0.05}};
  const WalkState start = gen.standingState(Pose2D());
  GaitParameters p = gen.parameters();
  p.max_swing_slowdown = 1.0;
  const WalkingPatternGenerator never(gen.sharedRobot(), p);
  LowerBodyTrajectory t;
  std::string error;
  EXPECT_EQ(never.generate(start, steps, 0, &t, &error), GaitStatus::kUnreachableStep);
  EXPECT_NE(error.find("rad/s, above its"), std::string::npos) << error;
  EXPECT_NE(error.find("swing of step 1"), std::string::npos) << error;

  ASSERT_EQ(gen.generate(start, steps, 0, &t, &error), GaitStatus::kOk) << error;
  expectSound(gen, t);
  const int64_t nominal = std::llround(gen.parameters().single_support / gen.parameters().dt);
  const double cap = gen.parameters().max_swing_slowdown;
  EXPECT_GT(t.checks.max_swing_slowdown, 1.0);
  EXPECT_LE(t.checks.max_swing_slowdown, cap);
  int stretched = 0;
  for (const StepTiming& s : t.timing) {
    const int64_t len = s.swing_end - s.swing_begin;
    EXPECT_GE(len, nominal);
    EXPECT_LE(len, static_cast<int64_t>(std::ceil(nominal * t.checks.max_swing_slowdown)));
    stretched += len > nominal;
  }
  EXPECT_EQ(stretched, t.checks.slowed_swings);
  EXPECT_LT(stretched, static_cast<int>(steps.size()));  // only the swings that need it
  EXPECT_GT(t.timing[1].swing_end - t.timing[1].swing_begin, nominal);
  // Just enough: the fastest joint still runs close to its limit.
  EXPECT_GT(t.checks.max_joint_speed_ratio, 0.95);

  // A splice that walks the same steps on from the double support before step 2 keeps the stretched step 1 and
  // stretches the new ones as a fresh walk does.
  const int64_t k0 = t.timing[2].double_support_begin + 5;
  LowerBodyTrajectory s;
  ASSERT_EQ(gen.splice(t, k0, std::vector<Footstep>(steps.begin() + 2, steps.end()), &s, &error), GaitStatus::kOk)
      << error;
  expectContinuousAt(gen, t, s, k0);
  expectSound(gen, s);
  ASSERT_EQ(s.timing.size(), t.timing.size());
  for (size_t j = 0; j < t.timing.size(); ++j) {
    EXPECT_EQ(s.timing[j].swing_begin, t.timing[j].swing_begin) << j;
    EXPECT_EQ(s.timing[j].swing_end, t.timing[j].swing_end) << j;
  }

  // A cap below what the step needs: refused, and the reason says the stretch was not enough.
  p.max_swing_slowdown = 1.005;
  const WalkingPatternGenerator capped(gen.sharedRobot(), p);
  EXPECT_EQ(capped.generate(start, steps, 0, &t, &error), GaitStatus::kUnreachableStep);
  EXPECT_NE(error.find("max_swing_slowdown"), std::string::npos) << error;
  EXPECT_TRUE(t.samples.empty());
}
