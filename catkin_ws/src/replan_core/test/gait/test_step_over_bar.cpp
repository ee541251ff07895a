// Stepping over a bar: forward kinematics of the generated motion keeps the swing leg's collision geometry out of
// a bar placed midway between the stance toe and the landing heel, within joint position and velocity limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "replan_core/gait/walk_timeline.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

namespace {

// Leg collision shapes of hrp2c's URDF, in the frame of the chain link they belong to (child of joint i).
struct Shape {
  int link;  // 3 shank, 4 ankle pitch, 5 foot
  bool cylinder;
  Eigen::Vector3d centre;
  Eigen::Vector3d size;  // box: x y z; cylinder: radius, -, length (along z)
};
const Shape kLegShapes[] = {
    {3, true, {0.0, 0.0, -0.15}, {0.05, 0.0, 0.26}},
    {4, false, {0.0, 0.0, 0.0}, {0.07, 0.07, 0.07}},
    {5, false, {0.0, 0.0, -0.09}, {0.24, 0.14, 0.03}},
};

// Surface points of a shape at about `spacing`, in its link frame.
std::vector<Eigen::Vector3d> surfacePoints(const Shape& s, double spacing) {
  std::vector<Eigen::Vector3d> pts;
  if (s.cylinder) {
    const double r = s.size.x(), len = s.size.z();
    const int na = static_cast<int>(std::ceil(2.0 * M_PI * r / spacing)),
              nz = static_cast<int>(std::ceil(len / spacing));
    for (int iz = 0; iz <= nz; ++iz)
      for (int ia = 0; ia < na; ++ia) {
        const double a = 2.0 * M_PI * ia / na, z = -0.5 * len + len * iz / nz;
        pts.push_back(s.centre + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z));
      }
    return pts;
  }
  const Eigen::Vector3d h = 0.5 * s.size;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(s.size[a] / spacing)));
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        if (i != 0 && i != n[0] && j != 0 && j != n[1] && k != 0 && k != n[2]) continue;  // surface only
        pts.push_back(s.centre + Eigen::Vector3d(-h.x() + s.size.x() * i / n[0], -h.y() + s.size.y() * j / n[1],
                                                 -h.z() + s.size.z() * k / n[2]));
      }
  return pts;
}

struct Bar {
  double x_min, x_max, height;
};

// Smallest distance (outside, m) of the swing leg's shapes to the bar over the swing of `step`; a negative value
// means a point inside. The bar spans the whole width.
double clearanceOverBar(const Robot& r, const LowerBodyTrajectory& t, int side, const Bar& bar, size_t step = 0) {
  std::vector<std::vector<Eigen::Vector3d>> pts;
  for (const Shape& s : kLegShapes) pts.push_back(surfacePoints(s, 0.005));
  double worst = 1e9;
  for (int64_t k = t.timing[step].swing_begin; k <= t.timing[step].swing_end; ++k) {
    const LowerBodySample& smp = t.at(k);
    const Vector6d q = Eigen::Map<const Vector6d>(smp.q.data() + 6 * side);
    Eigen::Isometry3d links[LegChain::kNumJoints];
    r.legs[side].linkPoses(q, links);
    for (size_t i = 0; i < pts.size(); ++i)
      for (const Eigen::Vector3d& p_link : pts[i]) {
        const Eigen::Vector3d p = smp.base * links[kLegShapes[i].link] * p_link;
        const double dx = std::max(bar.x_min - p.x(), p.x() - bar.x_max), dz = p.z() - bar.height;
        // Outside distance to the bar's x-z rectangle (it is infinite in y and stands on the floor).
        const double d = (dx > 0.0 && dz > 0.0) ? std::hypot(dx, dz) : std::max(dx, dz);
        worst = std::min(worst, d);
      }
  }
  return worst;
}

const WalkingPatternGenerator& generator1ms() {
  static std::unique_ptr<WalkingPatternGenerator> g;
  if (!g) {
    std::string error;
    auto r = loadRobotShared("hrp2c", &error);
    EXPECT_TRUE(r) << error;
    GaitParameters p;
    EXPECT_TRUE(GaitParameters::forRobot(*r, &p, &error)) << error;
    p.dt = 0.001;
    g = std::make_unique<WalkingPatternGenerator>(r, p);
    EXPECT_EQ(g->initError(), "");
  }
  return *g;
}

// One step of the left foot over a bar from standing; with `follow`, the right foot follows over it and lands
// beside. The bar is `depth` deep, its near face `toe_gap` ahead of the stance toe (default: midway between the
// stance toe and the landing heel).
void stepOver(double stride, double apex, double bar_height, double margin, bool follow = false, double depth = 0.05,
              double toe_gap = -1.0) {
  const auto& gen = generator1ms();
  const Robot& r = gen.robot();
  const double sep = r.config.feet_separation, half_length = 0.5 * r.config.sole_length;
  std::vector<Footstep> steps = {{Side::kLeft, Pose2D(stride, 0.5 * sep, 0.0), apex}};
  if (follow) steps.push_back({Side::kRight, Pose2D(stride, -0.5 * sep, 0.0), apex});
  LowerBodyTrajectory t;
  std::string error;
  ASSERT_EQ(gen.generate(gen.standingState(Pose2D()), steps, 0, &t, &error), GaitStatus::kOk) << error;
  const double near = toe_gap >= 0.0 ? half_length + toe_gap : 0.5 * (half_length + stride - half_length) - 0.5 * depth;
  ASSERT_LT(near + depth, stride - half_length) << "the bar is under the landing sole";
  const Bar bar{near, near + depth, bar_height};
  const double clearance = clearanceOverBar(r, t, 0, bar);
  testing::Test::RecordProperty("clearance_mm", static_cast<int>(std::floor(clearance * 1000.0)));
  EXPECT_GT(clearance, margin);
  if (follow) {
    // The trailing foot starts `stride` behind the stance foot: it lifts with its sole toe-down.
    const double trailing = clearanceOverBar(r, t, 1, bar, 1);
    testing::Test::RecordProperty("trailing_clearance_mm", static_cast<int>(std::floor(trailing * 1000.0)));
    EXPECT_GT(trailing, margin);
    double pitch = 0.0;
    for (int64_t k = t.timing[1].swing_begin; k <= t.timing[1].swing_end; ++k)
      pitch = std::max(pitch, -std::asin(std::clamp(t.at(k).feet[1].linear()(2, 0), -1.0, 1.0)));
    EXPECT_GT(pitch, 0.1);                                                 // toe down
    EXPECT_LT(t.at(t.timing[1].swing_end).feet[1].linear()(2, 0), 1e-12);  // flat at touch-down
  }
  // Joint position and velocity limits, from the samples themselves (1 ms apart).
  double worst_speed = 0.0;
  for (size_t i = 0; i < t.samples.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      const Vector6d q = Eigen::Map<const Vector6d>(t.samples[i].q.data() + 6 * side);
      EXPECT_TRUE(r.legs[side].withinLimits(q)) << i;
      if (i == 0) continue;
      for (int j = 0; j < 6; ++j) {
        const double v = r.model.joints()[r.model.jointIndex(r.legs[side].jointNames()[j])].velocity;
        const double speed = std::abs(q[j] - t.samples[i - 1].q[6 * side + j]) / t.dt;
        worst_speed = std::max(worst_speed, speed / v);
      }
    }
  EXPECT_LE(worst_speed, 1.0);
  EXPECT_EQ(t.checks.joint_limit_violations, 0);
  EXPECT_EQ(t.checks.joint_velocity_violations, 0);
  EXPECT_GT(t.checks.min_zmp_margin, 0.0);
  EXPECT_GT(t.checks.min_cart_table_zmp_margin, 0.0);
  // What the robot itself does: the ZMP of all link masses stays well inside the feet too.
  EXPECT_GT(t.checks.min_multibody_zmp_margin, 0.02);
  // The walk ends at rest in the standing posture: the waist back at its standing height.
  EXPECT_NEAR(t.samples.back().base.translation().z(), r.config.standing_waist_height, 1e-9);
  EXPECT_NEAR(t.samples.back().com.z(), gen.comHeight(), 1e-9);
}

}  // namespace

// 0.38 m: at 0.40 m the leg is nearly straight at touch-down and the multibody ZMP leaves the sole.
TEST(StepOverBar, A38cmStepClearsA15cmBarByAtLeast1cm) { stepOver(0.38, 0.20, 0.15, 0.01); }

TEST(StepOverBar, A25cmApexClearsA20cmBarByAtLeast1cm) { stepOver(0.38, 0.25, 0.20, 0.01); }

// Both feet over a 0.15 m bar 2 cm deep, 4 cm ahead of the toes: the leading foot 0.33 m ahead (heel 3 cm past
// the bar), then the trailing foot from 0.33 m behind the stance foot to beside it, its sole pitched toe-down.
TEST(StepOverBar, BothFeetClearA15cmBarByAtLeast1cm) { stepOver(0.33, 0.20, 0.15, 0.01, true, 0.02, 0.04); }

TEST(StepOverBar, ObstacleStepsAreSlowerAndNormalStepsUnchanged) {
  TimelineDurations d;
  d.single_support = 140;
  d.obstacle_apex = 0.10;
  d.obstacle_single_support = 240;
  d.double_support = 20;
  d.obstacle_double_support = 60;
  EXPECT_EQ(swingCycles(d, 0.05), 140);
  EXPECT_EQ(swingCycles(d, 0.15), 168);        // slow_swing_apex rule: 140 · 0.15 / 0.125
  EXPECT_EQ(swingCycles(d, 0.15, true), 240);  // lift-traverse-lower
  EXPECT_EQ(swingCycles(d, 0.25, true), 280);
  EXPECT_EQ(doubleSupportCycles(d, false, false), 20);
  EXPECT_EQ(doubleSupportCycles(d, false, true), 60);
  EXPECT_EQ(doubleSupportCycles(d, true, false), 60);
  // Every obstacle step lifts, traverses and lowers; the waist is lowered for a leading foot (from beside or
  // ahead), not for a trailing foot far behind, which pitches its sole toe-down instead.
  EXPECT_TRUE(liftsTraversesLowers(d, Pose2D(), Pose2D(0.0, 0.19, 0.0), 0.2));
  EXPECT_TRUE(liftsTraversesLowers(d, Pose2D(), Pose2D(-0.2, 0.19, 0.0), 0.2));
  EXPECT_FALSE(liftsTraversesLowers(d, Pose2D(), Pose2D(0.0, 0.19, 0.0), 0.08));
  EXPECT_TRUE(lowersWaist(d, Pose2D(), Pose2D(0.0, 0.19, 0.0), 0.2));
  EXPECT_FALSE(lowersWaist(d, Pose2D(), Pose2D(-0.2, 0.19, 0.0), 0.2));
  EXPECT_FALSE(lowersWaist(d, Pose2D(), Pose2D(0.0, 0.19, 0.0), 0.08));
  d.obstacle_toe_pitch = 0.6;
  EXPECT_EQ(toePitch(d, Pose2D(), Pose2D(0.0, 0.19, 0.0), 0.2), 0.0);
  EXPECT_NEAR(toePitch(d, Pose2D(), Pose2D(-0.15, 0.19, 0.0), 0.2), 0.3, 1e-12);
  EXPECT_NEAR(toePitch(d, Pose2D(), Pose2D(-0.40, 0.19, 0.0), 0.2), 0.6, 1e-12);
  EXPECT_EQ(toePitch(d, Pose2D(), Pose2D(-0.40, 0.19, 0.0), 0.08), 0.0);
}

TEST(StepOverBar, WaistLoweringIsSmooth) {
  const auto& gen = generator1ms();
  const double sep = gen.robot().config.feet_separation;
  LowerBodyTrajectory t;
  std::string error;
  ASSERT_EQ(
      gen.generate(gen.standingState(Pose2D()), {{Side::kLeft, Pose2D(0.40, 0.5 * sep, 0.0), 0.20}}, 0, &t, &error),
      GaitStatus::kOk)
      << error;
  double lowest = 1e9, max_jump = 0.0, max_rate_jump = 0.0;
  for (size_t i = 2; i < t.samples.size(); ++i) {
    const double z0 = t.samples[i - 2].base.translation().z(), z1 = t.samples[i - 1].base.translation().z(),
                 z2 = t.samples[i].base.translation().z();
    lowest = std::min(lowest, z2);
    max_jump = std::max(max_jump, std::abs(z2 - z1));
    max_rate_jump = std::max(max_rate_jump, std::abs((z2 - z1) - (z1 - z0)) / (t.dt * t.dt));
    // The stored CoM vertical velocity (sample i − 1) matches the waist's motion.
    EXPECT_NEAR(t.samples[i - 1].com_velocity.z(), (z2 - z0) / (2 * t.dt), 1e-4) << i;
  }
  EXPECT_NEAR(lowest, gen.robot().config.standing_waist_height - gen.parameters().obstacle_waist_drop, 1e-9);
  EXPECT_LT(max_jump, 0.001);     // < 1 m/s at 1 ms
  EXPECT_LT(max_rate_jump, 5.0);  // bounded vertical acceleration, m/s²
}
