// Swept volumes computed from the gait's real motion, checked against the real link geometry.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <thread>

#include "replan_core/common/logger.h"
#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/replanner/replanner.h"
#include "replan_core/swept_volume/sampled_motion_checker.h"
#include "replan_core/swept_volume/swept_volume_builder.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

using namespace replan;

namespace {

/// The small set's parameters: 4 x 2 x 3 regular poses at 2 apex levels, and a small crossing family (lead landings
/// at the ends of the full set's range, trail landings beside the lead foot, at the feet separation and one crossing
/// step wider, straight, at the higher apex); for hrp2c x -0.10 to 0.20 m, leads 0.33 and 0.39 m ahead, apexes 0.05
/// and 0.20 m. Scaled as the robot's full set is (ActionSetParameters::robotScale), on top of that set's other
/// parameters.
ActionSetParameters smallParams(const RobotConfig& robot) {
  const double k = ActionSetParameters::robotScale(robot),
               h = std::min(1.0, k);  // forRobot scales the apexes down only
  ActionSetParameters ap = ActionSetParameters::forRobot(robot);
  ap.x_min = -0.10 * k;
  ap.x_max = 0.20 * k;
  ap.x_step = 0.10 * k;
  ap.y_min = robot.feet_separation;
  ap.y_max = robot.feet_separation + 0.10 * k;
  ap.y_step = 0.10 * k;
  ap.yaw_min = -0.2;
  ap.yaw_max = 0.2;
  ap.yaw_step = 0.2;
  ap.apex_levels = {0.05 * h, 0.20 * h};
  ap.cross_x_step = ap.cross_x_max - ap.cross_x_min;
  ap.trail_x_min = 0.0;
  ap.trail_x_max = 0.0;
  ap.cross_y_min = robot.feet_separation;
  ap.cross_y_max = robot.feet_separation + 0.03 * k;
  ap.cross_y_step = 0.03 * k;
  ap.cross_yaw_max = 0.0;
  return ap;
}

/// The swept-volume parameters of the test's own sets: both levels, each held to the exact check below.
SweptVolumeParameters testVolumeParams() {
  SweptVolumeParameters sp;
  sp.threads = 2;
  sp.fine_piece_travel = 0.02;
  return sp;
}

/// One small action set per robot for the whole file (smallParams), built once and cached on disk; or, for hrp2c
/// with `long_turned_steps`, forward steps out to the planner's longest, widest and most turned ones (x 0 to 0.24 m,
/// y 0.16 to 0.28 m, yaw ±0.3 rad: the full set's bounds) at the normal apex.
struct Volumes {
  std::shared_ptr<const Robot> robot;
  GaitParameters gait;
  std::shared_ptr<WalkingPatternGenerator> generator;
  std::shared_ptr<RobotBodies> bodies;
  std::shared_ptr<SweptVolumeSet> set;
  BuildReport report;
  std::string error;

  static const Volumes& get(const std::string& robot_name = "hrp2c", bool long_turned_steps = false) {
    static std::map<std::string, Volumes> built;  // by robot and set; entries never move
    const std::string key = robot_name + (long_turned_steps ? "/long" : "");
    auto it = built.find(key);
    if (it == built.end()) {
      it = built.emplace(key, Volumes()).first;
      it->second.build(robot_name, long_turned_steps);
    }
    return it->second;
  }

  /// The planner's own set (the robot's default action-set and swept-volume parameters), from the default cache:
  /// `./replan test` precomputes it first.
  static const Volumes& production() {
    static Volumes v;
    static bool built = false;
    if (!built) {
      built = true;
      v.robot = loadRobotShared("hrp2c", &v.error);
      if (!v.robot || !GaitParameters::forRobot(*v.robot, &v.gait, &v.error)) return v;
      v.generator = std::make_shared<WalkingPatternGenerator>(v.robot, v.gait);
      v.bodies = std::make_shared<RobotBodies>();
      if (!RobotBodies::fromRobot(v.robot, v.bodies.get(), &v.error)) return v;
      v.set = std::make_shared<SweptVolumeSet>();
      if (loadOrBuildSweptVolumes(v.bodies, v.gait, ActionSetParameters::forRobot(v.robot->config),
                                  motionSourceFor(v.generator), SweptVolumeParameters(), defaultSweptVolumeCacheDir(),
                                  nullptr, v.set.get(), &v.report, &v.error) != SweptVolumeStatus::kOk)
        v.set.reset();
    }
    return v;
  }

  void build(const std::string& robot_name, bool long_turned_steps) {
    robot = loadRobotShared(robot_name, &error);
    if (!robot || !GaitParameters::forRobot(*robot, &gait, &error)) return;
    generator = std::make_shared<WalkingPatternGenerator>(robot, gait);
    bodies = std::make_shared<RobotBodies>();
    if (!RobotBodies::fromRobot(robot, bodies.get(), &error)) return;
    ActionSetParameters ap = smallParams(robot->config);
    if (long_turned_steps) {
      ap.crossing = false;
      ap.x_min = 0.0;
      ap.x_max = 0.24;
      ap.x_step = 0.08;
      ap.y_min = robot->config.feet_separation - 0.03;  // the stance (feet side by side) closes a walk
      ap.y_max = 0.28;
      ap.y_step = 0.03;
      ap.yaw_min = -0.30;
      ap.yaw_max = 0.30;
      ap.yaw_step = 0.15;
      ap.apex_levels = {0.05};
    }
    const SweptVolumeParameters sp = testVolumeParams();
    set = std::make_shared<SweptVolumeSet>();
    const SweptVolumeStatus st =
        loadOrBuildSweptVolumes(bodies, gait, ap, motionSourceFor(generator), sp,
                                ::testing::TempDir() + "/replan_sv_test_cache", nullptr, set.get(), &report, &error);
    if (st != SweptVolumeStatus::kOk) set.reset();
  }
};

/// The volumes a check of step (prev, action) uses: up(prev's pose) and down(action), or down(action) alone for a
/// crossing prep or lead (it holds the whole swing). With `fine`, each half's fine volume where it has one.
std::vector<const VolumeRange*> stepVolumes(const Volumes& v, int prev, int action, bool fine = false) {
  const ActionSet& set = v.set->actions();
  const int pose = set.action(prev).pose_index;
  const VolumeRange* down = &v.set->downVolume(action);
  const VolumeRange* up = &v.set->upVolume(pose);
  if (fine && v.set->fineDownVolume(action).piece_count > 0) down = &v.set->fineDownVolume(action);
  if (fine && v.set->fineUpVolume(pose).piece_count > 0) up = &v.set->fineUpVolume(pose);
  if (set.ownsLiftOff(action)) return {down};
  return {up, down};
}

/// A walk of actions from the standing stance at the origin, the first swing left.
struct Walk {
  std::vector<int> actions;
  std::vector<Pose2D> supports;
  std::vector<Side> support_sides;
  LowerBodyTrajectory traj;
};

bool walkActions(const Volumes& v, const std::vector<int>& actions, Walk* w) {
  const ActionSet& set = v.set->actions();
  const WalkState start = v.generator->standingState(Pose2D());
  Pose2D feet[2] = {start.feet[0], start.feet[1]};
  Side support = Side::kRight;
  std::vector<Footstep> steps;
  w->actions = actions;
  w->supports.clear();
  w->support_sides.clear();
  for (int a : actions) {
    const Footstep f = set.apply(feet[static_cast<int>(support)], support, a);
    w->supports.push_back(feet[static_cast<int>(support)]);
    w->support_sides.push_back(support);
    steps.push_back(f);
    feet[static_cast<int>(f.side)] = f.pose;
    support = f.side;
  }
  std::string error;
  return v.generator->generate(start, steps, 0, &w->traj, &error) == GaitStatus::kOk &&
         w->traj.checks.joint_limit_violations == 0;
}

/// How far the box corners of the bodies stick out of the pieces of step `step`'s volumes (the up volume of the
/// previous action's pose and the down volume of its action; with `fine`, their fine volumes) over the span a check
/// of the step covers, every 1 ms; 0 when the volumes hold them all. Names the worst body and instant.
double protrusion(const Volumes& v, const LowerBodyTrajectory& traj, const std::vector<int>& actions, size_t step,
                  std::string* worst_at, bool fine = false) {
  const Footstep& f = traj.footsteps[step + 2];
  Pose2D feet[2] = {traj.footsteps[0].pose, traj.footsteps[1].pose};
  for (size_t j = 0; j < step; ++j) feet[static_cast<int>(traj.footsteps[j + 2].side)] = traj.footsteps[j + 2].pose;
  const Pose2D support = feet[static_cast<int>(otherSide(f.side))];
  const bool mirror = f.side == Side::kRight;  // volumes are stored for a left swing
  const ActionSet& set = v.set->actions();
  const int prev = step == 0 ? set.standingAction(v.robot->config.feet_separation) : actions[step - 1];
  const auto& bodies = v.bodies->bodies();
  std::vector<std::vector<const VolumePiece*>> pieces(bodies.size());
  for (const VolumeRange* r : stepVolumes(v, prev, actions[step], fine))
    for (uint32_t k = 0; k < r->piece_count; ++k) {
      const VolumePiece& piece = v.set->pieces()[r->first_piece + k];
      pieces[static_cast<size_t>(piece.link)].push_back(&piece);
    }
  double t0, t1;
  stepSpan(traj, step, v.gait.double_support, &t0, &t1);
  const Eigen::Isometry3d inv = support.toIsometry().inverse();
  std::vector<Eigen::Isometry3d> poses;
  Eigen::VectorXd q;
  double worst = 0.0;
  for (double t = t0; t <= t1 + 1e-9; t += 0.001) {
    v.bodies->linkPosesAt(traj, t, &poses, &q);
    for (size_t b = 0; b < bodies.size(); ++b) {
      const size_t slot = mirror ? static_cast<size_t>(v.bodies->mirrorBody(static_cast<int>(b))) : b;
      for (const auto& c : bodies[b].corners) {
        Eigen::Vector3d p = inv * (poses[static_cast<size_t>(bodies[b].link)] * c);
        if (mirror) p.y() = -p.y();
        const double best = distanceOutside(p, pieces[slot]);
        if (best > worst) {
          worst = best;
          *worst_at = bodies[b].name + " at " + std::to_string(t - t0) + " s after lift-off";
        }
      }
    }
  }
  return worst;
}

/// How far the body's box corners at time t stick out of the nearest piece of the step's volume holding that body.
std::string outside(const Volumes& v, const Walk& w, size_t step, double t, const std::string& body) {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::VectorXd q;
  v.bodies->linkPosesAt(w.traj, t, &poses, &q);
  const bool mirror = w.support_sides[step] == Side::kLeft;
  const Eigen::Isometry3d inv = w.supports[step].toIsometry().inverse();
  const ActionSet& set = v.set->actions();
  const int prev = step == 0 ? set.standingAction(v.robot->config.feet_separation) : w.actions[step - 1];
  int b = -1;
  for (size_t i = 0; i < v.bodies->bodies().size(); ++i)
    if (v.bodies->bodies()[i].name == body) b = static_cast<int>(i);
  const int slot = mirror ? v.bodies->mirrorBody(b) : b;
  double worst = 0.0;
  for (const auto& c : v.bodies->bodies()[static_cast<size_t>(b)].corners) {
    Eigen::Vector3d p = inv * (poses[static_cast<size_t>(v.bodies->bodies()[static_cast<size_t>(b)].link)] * c);
    if (mirror) p.y() = -p.y();
    double best = 1e9;
    for (const VolumeRange* r : stepVolumes(v, prev, w.actions[step]))
      for (uint32_t k = 0; k < r->piece_count; ++k) {
        const VolumePiece& piece = v.set->pieces()[r->first_piece + k];
        if (piece.link != slot) continue;
        const Eigen::Vector3d l = piece.rotation().transpose() * (p - piece.centre());
        best = std::min(best, (l.cwiseAbs() - piece.halfExtents()).cwiseMax(0.0).norm());
      }
    worst = std::max(worst, best);
  }
  return "; its corners stick out of its pieces by up to " + std::to_string(worst) + " m (support " +
         sideName(w.support_sides[step]) + ", previous action " + std::to_string(prev) + ")";
}

}  // namespace

TEST(SweptVolumes, BuiltFromTheGaitWithinTheRobotsBounds) {
  const Volumes& v = Volumes::get();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  EXPECT_GT(set.size(), 20u);
  // The standing stance is in the set: it is the previous action of a first step.
  const int stand = set.standingAction(v.robot->config.feet_separation);
  EXPECT_NEAR(set.action(stand).landing.y, v.robot->config.feet_separation, 1e-9);
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    EXPECT_TRUE(solesClear(set.action(a).landing, v.robot->config.sole_length, v.robot->config.sole_width, 0.0));
    EXPECT_GT(v.set->downVolume(a).piece_count, 10u);
  }
  // Every kept action walks without joint-limit violation after the standing stance (a crossing as a whole: a
  // forward step, prep, lead, trail).
  int lead = -1, trail = -1, prep = -1;
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    if (set.kind(a) == ActionKind::kCrossingLead && lead < 0) lead = a;
    if (set.kind(a) == ActionKind::kCrossingTrail && trail < 0) trail = a;
    if (set.kind(a) == ActionKind::kCrossingPrep && prep < 0) prep = a;
  }
  ASSERT_GE(lead, 0) << "no crossing lead action kept";
  ASSERT_GE(trail, 0) << "no crossing trail action kept";
  ASSERT_GE(prep, 0) << "no crossing prep action kept";
  const int forward = set.nearest({0.20, v.robot->config.feet_separation, 0.0}, 0.05);
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    Walk w;
    std::vector<int> walk = {a, stand};
    if (set.kind(a) == ActionKind::kCrossingPrep) walk = {forward, a, lead, trail, stand};
    if (set.kind(a) == ActionKind::kCrossingLead) walk = {forward, prep, a, trail, stand};
    if (set.kind(a) == ActionKind::kCrossingTrail) walk = {forward, prep, lead, a, stand};
    for (size_t i = 1; i < walk.size(); ++i) EXPECT_TRUE(set.canFollow(walk[i - 1], walk[i]));
    EXPECT_TRUE(walkActions(v, walk, &w)) << "action " << a << " (" << toString(set.kind(a)) << ")";
  }
}

// The crossing family is there, within the gait's limits: leads land beyond the grid, far enough ahead to put a sole
// past a 5 cm bar in front of the support toe, at an apex above a 15 cm bar; they follow only feet side by side, and
// only trails follow them.
TEST(SweptVolumes, CrossingActionsLandBeyondABarAndPairUp) {
  const Volumes& v = Volumes::get();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  const ActionSetParameters ap = smallParams(v.robot->config);
  const int stand = set.standingAction(v.robot->config.feet_separation);
  int leads = 0, trails = 0, preps = 0, regular_forward = -1;
  double longest = 0.0;
  for (int a = 0; a < static_cast<int>(set.size()); ++a) {
    const FootstepAction& f = set.action(a);
    if (f.kind == ActionKind::kRegular) {
      EXPECT_LE(f.landing.x, ap.x_max + 1e-9);
      if (f.landing.x > 0.15 && std::abs(f.landing.yaw) < 1e-9 &&
          std::abs(f.landing.y - v.robot->config.feet_separation) < 1e-6)
        regular_forward = a;
      continue;
    }
    if (f.kind == ActionKind::kCrossingPrep) {
      ++preps;
      EXPECT_FALSE(set.canFollow(stand, a));  // from beside, the swing foot would start towards the bar
      if (regular_forward >= 0) {
        EXPECT_TRUE(set.canFollow(regular_forward, a));
      }
      EXPECT_FALSE(set.canFollow(a, stand));
      continue;
    }
    EXPECT_GE(f.apex_height, 0.15 + 0.015);
    if (f.kind == ActionKind::kCrossingLead) {
      ++leads;
      longest = std::max(longest, f.landing.x);
      EXPECT_FALSE(set.canFollow(stand, a));
      if (regular_forward >= 0) {
        EXPECT_FALSE(set.canFollow(regular_forward, a));  // only after a prep
      }
      EXPECT_FALSE(set.canFollow(a, stand));
      EXPECT_FALSE(set.canFollow(a, a));
    } else {
      ++trails;
      EXPECT_FALSE(set.canFollow(stand, a));
      EXPECT_TRUE(set.canFollow(a, stand));
    }
  }
  EXPECT_GE(leads, 2);
  EXPECT_GE(trails, 1);
  EXPECT_GE(preps, 1);
  // Gap between the support toe and the landing heel of the longest: a 5 cm bar and 1.5 cm of margin on each side
  // fit in it.
  EXPECT_GE(longest - v.robot->config.sole_length, 0.05 + 2 * 0.015 - 1e-9);
}

TEST(SweptVolumes, CacheIsKeyedByContent) {
  const Volumes& v = Volumes::get();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSetParameters ap = ActionSetParameters::forRobot(v.robot->config);
  SweptVolumeParameters sp = testVolumeParams();
  const uint64_t h = sweptVolumeContentHash(*v.robot, v.gait, ap, sp);
  sp.threads = 1;  // not part of the content
  EXPECT_EQ(sweptVolumeContentHash(*v.robot, v.gait, ap, sp), h);
  sp.margin += 0.001;
  EXPECT_NE(sweptVolumeContentHash(*v.robot, v.gait, ap, sp), h);
  GaitParameters g = v.gait;
  g.single_support += 0.05;
  EXPECT_NE(sweptVolumeContentHash(*v.robot, g, ap, testVolumeParams()), h);
  sp = testVolumeParams();
  sp.fine_piece_travel = 0.0;  // the fine level is part of the content
  EXPECT_NE(sweptVolumeContentHash(*v.robot, v.gait, ap, sp), h);
  // The set the fixture built is found again in the cache: nothing is walked the second time.
  SweptVolumeSet again;
  BuildReport report;
  std::string error;
  const ActionSetParameters small = smallParams(v.robot->config);
  ASSERT_EQ(loadOrBuildSweptVolumes(v.bodies, v.gait, small, motionSourceFor(v.generator), testVolumeParams(),
                                    ::testing::TempDir() + "/replan_sv_test_cache", nullptr, &again, &report, &error),
            SweptVolumeStatus::kOk)
      << error;
  EXPECT_EQ(report.gait_runs, 0u);
  EXPECT_EQ(again.contentHash(), v.set->contentHash());
  EXPECT_EQ(again.pieces().size(), v.set->pieces().size());
}

/// A robot the conservativeness checks run for, with the steps each walks: JVRC-1's collision meshes (convex hulls in
/// the exact check) make its 1 ms checks slower than hrp2c's boxes and cylinders. The checks' floors on colliding and
/// free steps are shares of these counts.
struct RobotCase {
  std::string robot;
  int random_steps;  ///< ConservativeAgainstTheFinelySampledRealGeometry
  int near_steps;    ///< ConservativeNextToLargeObstacles
  /// The floor on the random steps' share of crossing steps. The walks reach a crossing only after one of the two
  /// regular steps a prep may follow; JVRC-1's small set has 48 regular actions (hrp2c's 30), so they come up
  /// less often: 3.8 % of its random steps were crossings, 6.1 % of hrp2c's.
  double crossing_share;
};

/// Names the case in gtest's messages.
void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.robot; }

class SweptVolumesOf : public ::testing::TestWithParam<RobotCase> {};

// Zero false-free over the robot's random steps (10,000 for hrp2c): random action sequences among random obstacles,
// the real generated trajectory, every link's exact geometry checked every 1 ms.
TEST_P(SweptVolumesOf, ConservativeAgainstTheFinelySampledRealGeometry) {
  const int n = GetParam().random_steps;
  const Volumes& v = Volumes::get(GetParam().robot);
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  const int stand = set.standingAction(v.robot->config.feet_separation);
  // Two workers with their own random streams, maps and checkers: the generator and the set are shared read-only.
  struct Tally {
    int trials = 0, exact_collisions = 0, sv_collisions = 0, false_free = 0, false_collision = 0, walks_failed = 0;
    int walks_stretched = 0;  ///< walks in which the gait stretched a swing to keep the joints within their limits
    int crossing_steps = 0, crossing_collisions = 0;  ///< steps of crossing actions, and those the 1 ms check hits
    /// The coarse volumes alone (without the second level): their collisions, and those the full check still refuses
    int coarse_collisions = 0, coarse_false_free = 0, coarse_false_collision = 0, refined_outside_coarse = 0;
    std::string first_false_free;
  };
  auto work = [&](unsigned seed, int quota, Tally* t) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(set.size()) - 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<int> preps;
    for (int a = 0; a < static_cast<int>(set.size()); ++a)
      if (set.kind(a) == ActionKind::kCrossingPrep) preps.push_back(a);
    while (t->trials < quota) {
      // Sequences the planner may take (ActionSet::canFollow); a crossing, where its prep may follow, one time in
      // three, so that crossings make a good share of the steps (its lead and trail then follow by the rule).
      std::vector<int> actions;
      for (int i = 0; i < 10; ++i) {
        const int prev = i == 0 ? stand : actions.back();
        int a = -1;
        if (!preps.empty() && set.canFollow(prev, preps.front()) && u(rng) < 1.0 / 3.0) a = preps[rng() % preps.size()];
        while (a < 0 || !set.canFollow(prev, a)) a = pick(rng);
        actions.push_back(a);
      }
      Walk w;
      if (!walkActions(v, actions, &w)) {
        ++t->walks_failed;
        continue;
      }
      t->walks_stretched += w.traj.checks.slowed_swings > 0;
      OccupancyMap map;
      // Obstacles scattered around the footsteps: thin bars, boxes, spheres and cylinders, from the floor up
      // to the waist, so that steps collide, graze and pass.
      for (int k = 0; k < 4; ++k) {
        const Pose2D& near = w.supports[static_cast<size_t>(rng() % w.supports.size())];
        const double x = near.x + (u(rng) - 0.5) * 1.2, y = near.y + (u(rng) - 0.5) * 1.2, z = u(rng) * 0.6;
        const double yaw = u(rng) * M_PI;
        ObstacleShape shape;
        switch (rng() % 4) {
          case 0:
            shape = ObstacleShape::box(0.01, 0.2 + 0.4 * u(rng), 0.01);
            break;
          case 1:
            shape = ObstacleShape::box(0.02 + 0.08 * u(rng), 0.02 + 0.08 * u(rng), 0.02 + 0.08 * u(rng));
            break;
          case 2:
            shape = ObstacleShape::sphere(0.01 + 0.04 * u(rng));
            break;
          default:
            shape = ObstacleShape::cylinder(0.005 + 0.02 * u(rng), 0.05 + 0.15 * u(rng));
            break;
        }
        map.setObstacle("o" + std::to_string(k), shape, ObstaclePose::fromXyzRpy(x, y, z, 0, 0, yaw));
      }
      SweptVolumeChecker checker(v.set, map.fclTree());
      SweptVolumeChecker coarse(v.set, map.fclTree());
      coarse.setRefine(false);
      SampledMotionChecker exact(v.bodies, map.fclTree());
      for (size_t i = 0; i < actions.size() && t->trials < quota; ++i, ++t->trials) {
        double t0, t1;
        stepSpan(w.traj, i, v.gait.double_support, &t0, &t1);
        double t_hit = 0.0;
        std::string body;
        const bool hit = exact.collides(w.traj, t0, t1, 0.001, true, &t_hit, &body);
        const int prev = i == 0 ? stand : actions[i - 1];
        const bool sv = checker.check(w.supports[i], w.support_sides[i], prev, actions[i]) == StepCheck::kCollision;
        const bool sv_coarse =
            coarse.check(w.supports[i], w.support_sides[i], prev, actions[i]) == StepCheck::kCollision;
        t->coarse_collisions += sv_coarse;
        t->coarse_false_collision += sv_coarse && !hit;
        t->coarse_false_free += hit && !sv_coarse;
        t->refined_outside_coarse += sv && !sv_coarse;
        t->exact_collisions += hit;
        t->sv_collisions += sv;
        t->crossing_steps += set.isCrossing(actions[i]);
        t->crossing_collisions += set.isCrossing(actions[i]) && hit;
        t->false_collision += sv && !hit;
        if (hit && !sv && t->false_free++ == 0) {
          t->first_false_free = "step " + std::to_string(i) + " action " + std::to_string(actions[i]) + " body " +
                                body + " at t - lift-off = " + std::to_string(t_hit - t0) +
                                outside(v, w, i, t_hit, body);
        }
      }
    }
  };
  Tally a, b;
  std::thread second(work, 20261215u, n - n / 2, &b);
  work(20261214u, n / 2, &a);
  second.join();
  const int trials = a.trials + b.trials, exact_collisions = a.exact_collisions + b.exact_collisions;
  const int sv_collisions = a.sv_collisions + b.sv_collisions, false_free = a.false_free + b.false_free;
  const int false_collision = a.false_collision + b.false_collision, walks_failed = a.walks_failed + b.walks_failed;
  const std::string first_false_free = a.first_false_free + " " + b.first_false_free;
  const int walks_stretched = a.walks_stretched + b.walks_stretched;
  const int crossing_steps = a.crossing_steps + b.crossing_steps;
  const int crossing_collisions = a.crossing_collisions + b.crossing_collisions;
  const int coarse_false_collision = a.coarse_false_collision + b.coarse_false_collision;
  RecordProperty("exact_collisions", exact_collisions);
  RecordProperty("false_collisions", false_collision);
  RecordProperty("coarse_false_collisions", coarse_false_collision);
  std::printf(
      "trials %d, exact collisions %d, swept-volume collisions %d, false free %d, false collisions %d, "
      "walks the gait refused %d, walks with stretched swings %d; crossing steps %d (%d colliding); coarse volumes "
      "alone: %d collisions, %d false\n",
      trials, exact_collisions, sv_collisions, false_free, false_collision, walks_failed, walks_stretched,
      crossing_steps, crossing_collisions, a.coarse_collisions + b.coarse_collisions, coarse_false_collision);
  EXPECT_EQ(false_free, 0) << first_false_free;
  EXPECT_EQ(a.coarse_false_free + b.coarse_false_free, 0);  // the planner's default, without the second level
  // The second level only ever clears steps the coarse volumes refuse, and it clears some.
  EXPECT_EQ(a.refined_outside_coarse + b.refined_outside_coarse, 0);
  EXPECT_LT(false_collision, coarse_false_collision);
  // The obstacles make a real mix, or the test would prove nothing.
  EXPECT_GT(exact_collisions, n / 10);
  EXPECT_GT(trials - sv_collisions, n / 10);
  // The crossing family is sampled too, with collisions among its steps.
  EXPECT_GT(crossing_steps, static_cast<int>(n * GetParam().crossing_share));
  EXPECT_GT(crossing_collisions, n / 200);
}

// Beside a crate, a wall or a pillar 0.2 to 0.6 m from the feet centre, where the lift-off half of every step from the
// stance meets the obstacle: the check stays conservative there too.
TEST_P(SweptVolumesOf, ConservativeNextToLargeObstacles) {
  const int n = GetParam().near_steps;
  const Volumes& v = Volumes::get(GetParam().robot);
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  const int stand = set.standingAction(v.robot->config.feet_separation);
  std::mt19937 rng(20261221u);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(set.size()) - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int steps = 0, exact_collisions = 0, false_free = 0, false_collision = 0, coarse_false_collision = 0;
  std::string first_false_free;
  while (steps < n) {
    std::vector<int> actions;
    for (int i = 0; i < 3; ++i) {
      int a = pick(rng);
      while (!set.canFollow(i == 0 ? stand : actions.back(), a) || set.isCrossing(a)) a = pick(rng);
      actions.push_back(a);
    }
    Walk w;
    if (!walkActions(v, actions, &w)) continue;
    // The obstacle's near face (or surface) `d` from the feet centre at the origin, along a random bearing.
    const double d = 0.2 + 0.4 * u(rng), bearing = M_PI * (2.0 * u(rng) - 1.0);
    const double c = std::cos(bearing), s = std::sin(bearing);
    OccupancyMap map;
    switch (rng() % 3) {
      case 0: {  // a crate, its face towards the robot
        const double half = 0.15 + 0.25 * u(rng), h = 0.3 + 0.9 * u(rng);
        map.setObstacle("crate", ObstacleShape::box(2.0 * half, 2.0 * half, h),
                        ObstaclePose::fromXyzRpy((d + half) * c, (d + half) * s, 0.5 * h, 0, 0, bearing));
        break;
      }
      case 1:  // a wall across the bearing
        map.setObstacle("wall", ObstacleShape::box(0.1, 3.0, 2.0),
                        ObstaclePose::fromXyzRpy((d + 0.05) * c, (d + 0.05) * s, 1.0, 0, 0, bearing));
        break;
      default: {  // a pillar
        const double r = 0.05 + 0.15 * u(rng);
        map.setObstacle("pillar", ObstacleShape::cylinder(r, 2.0),
                        ObstaclePose::fromXyzRpy((d + r) * c, (d + r) * s, 1.0, 0, 0, 0));
        break;
      }
    }
    SweptVolumeChecker checker(v.set, map.fclTree());
    SweptVolumeChecker coarse(v.set, map.fclTree());
    coarse.setRefine(false);
    SampledMotionChecker exact(v.bodies, map.fclTree());
    for (size_t i = 0; i < actions.size(); ++i, ++steps) {
      double t0, t1, t_hit = 0.0;
      stepSpan(w.traj, i, v.gait.double_support, &t0, &t1);
      std::string body;
      const bool hit = exact.collides(w.traj, t0, t1, 0.001, true, &t_hit, &body);
      const int prev = i == 0 ? stand : actions[i - 1];
      const bool sv = checker.check(w.supports[i], w.support_sides[i], prev, actions[i]) == StepCheck::kCollision;
      exact_collisions += hit;
      false_collision += sv && !hit;
      coarse_false_collision +=
          !hit && coarse.check(w.supports[i], w.support_sides[i], prev, actions[i]) == StepCheck::kCollision;
      if (hit && !sv && false_free++ == 0)
        first_false_free = "step " + std::to_string(i) + " action " + std::to_string(actions[i]) + " body " + body +
                           outside(v, w, i, t_hit, body);
    }
  }
  std::printf(
      "near obstacles: %d steps, %d exact collisions, false free %d, false collisions %d (coarse volumes alone %d)\n",
      steps, exact_collisions, false_free, false_collision, coarse_false_collision);
  EXPECT_EQ(false_free, 0) << first_false_free;
  EXPECT_LT(false_collision, coarse_false_collision);  // the second level clears steps there
  EXPECT_GT(exact_collisions, n / 9);                  // the obstacles are close enough to matter
  EXPECT_GT(steps - exact_collisions, n / 9);          // and leave free steps
}

// hrp2c, and JVRC-1, whose every collision geometry is a mesh (`./replan setup` installs it).
INSTANTIATE_TEST_SUITE_P(Robots, SweptVolumesOf,
                         ::testing::Values(RobotCase{"hrp2c", 10000, 900, 0.05}, RobotCase{"jvrc1", 2500, 450, 0.025}),
                         [](const ::testing::TestParamInfo<RobotCase>& info) { return info.param.robot; });

// A 1 cm bar that the legs touch only between two 15 ms samples: the sampled check misses it, the swept
// volume does not. A long straight step at both apex levels: the normal step moves fast, the obstacle step (lift,
// traverse, lower) slowly, so that most of the bar positions missed at 15 ms come from the normal one.
TEST(SweptVolumes, ThinBarBetweenTwoSamplesIsCaught) {
  const Volumes& v = Volumes::get();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  const int stand = set.standingAction(v.robot->config.feet_separation);
  int candidates = 0, missed_by_15ms = 0, caught = 0;
  for (double apex : {0.05, 0.20}) {
    const int a = set.nearest({0.20, v.robot->config.feet_separation, 0.0}, apex);
    Walk w;
    ASSERT_TRUE(walkActions(v, {a, stand}, &w));
    double t0, t1;
    stepSpan(w.traj, 0, v.gait.double_support, &t0, &t1);
    const double res = 0.02, bar = 0.01;
    const Pose2D& s = w.supports[0];  // right sole, yaw 0 at the origin
    ASSERT_NEAR(s.yaw, 0.0, 1e-9);
    // World boxes of every body at every 1 ms instant: they preselect bar positions that only a short
    // interval of the motion can touch; the real checks below decide.
    const int n = static_cast<int>(std::floor((t1 - t0) / 0.001 + 1e-9));
    std::vector<std::vector<Eigen::AlignedBox3d>> boxes(static_cast<size_t>(n + 1));
    std::vector<Eigen::Isometry3d> poses;
    Eigen::VectorXd q;
    for (int k = 0; k <= n; ++k) {
      v.bodies->linkPosesAt(w.traj, t0 + 0.001 * k, &poses, &q);
      for (const auto& b : v.bodies->bodies()) {
        Eigen::AlignedBox3d box;
        for (const auto& c : b.corners) box.extend(poses[static_cast<size_t>(b.link)] * c);
        boxes[static_cast<size_t>(k)].push_back(box);
      }
    }
    const double y_lo = s.y + 0.10, y_hi = s.y + 0.40;  // across the swing foot's path, clear of the support leg
    for (double xc = std::floor((s.x - 0.3) / res) * res + 0.5 * res; xc < s.x + 0.5; xc += res)
      for (double zc = 0.5 * res; zc < 0.45; zc += res) {
        const Eigen::AlignedBox3d cell(Eigen::Vector3d(xc - 0.5 * res, y_lo, zc - 0.5 * res),
                                       Eigen::Vector3d(xc + 0.5 * res, y_hi, zc + 0.5 * res));
        bool touched = false, touched_at_15ms = false;
        for (int k = 0; k <= n; ++k)
          for (const auto& b : boxes[static_cast<size_t>(k)])
            if (b.intersects(cell)) {
              touched = true;
              if (k % 15 == 0) touched_at_15ms = true;
            }
        if (!touched || touched_at_15ms) continue;
        ++candidates;
        OccupancyMap map;
        ASSERT_EQ(map.setObstacle("bar", ObstacleShape::box(bar, y_hi - y_lo - res, bar),
                                  ObstaclePose::fromXyzRpy(xc, 0.5 * (y_lo + y_hi), zc, 0, 0, 0)),
                  MapStatus::kOk);
        SampledMotionChecker sampled(v.bodies, map.fclTree());
        if (!sampled.collides(w.traj, t0, t1, 0.001, true)) continue;  // the boxes touched, the shapes did not
        if (sampled.collides(w.traj, t0, t1, 0.015, false)) continue;
        ++missed_by_15ms;
        SweptVolumeChecker checker(v.set, map.fclTree());
        PieceHit hit;
        if (checker.check(s, Side::kRight, stand, a, &hit) == StepCheck::kCollision) ++caught;
      }
  }
  std::printf("bar positions touched only between 15 ms samples: %d candidates, %d confirmed missed, %d caught\n",
              candidates, missed_by_15ms, caught);
  ASSERT_GE(missed_by_15ms, 1) << "no bar position found between two 15 ms samples";
  EXPECT_EQ(caught, missed_by_15ms);
}

// The case the gait used to refuse: the planner's walks over its long turned steps, cut at the replanner's gait
// horizon, where a swing right after the first step from rest (or next to a sharp turn) asks a few percent more of a
// joint than the builder's context walks did. The gait stretches those swings; each walk must be accepted as cut,
// stay within the joint speed limits, and every body must stay inside the precomputed volumes of its steps.
TEST(SweptVolumes, PlannedBoundedHorizonWalksAreAcceptedAndCoveredByTheVolumes) {
  const Volumes& v = Volumes::get("hrp2c", true);
  ASSERT_TRUE(v.set) << v.error;
  auto map = std::make_shared<OccupancyMap>();
  auto zones = std::make_shared<FloorZones>();
  const Eigen::AlignedBox2d floor(Eigen::Vector2d(-3.0, -3.0), Eigen::Vector2d(5.0, 3.0));
  auto checker = std::make_shared<EnvironmentStepChecker>(v.set, map, zones, v.robot->config, floor);
  PlannerParameters pp;
  pp.time_budget = 2.0;
  pp.improvement_time = 0.0;
  ReplannerParameters rp;
  rp.improvement_budget = 0.0;
  int walks = 0, stretched_walks = 0, steps = 0, later_cuts = 0;
  double most_stretched = 1.0;
  for (const Pose2D& goal : {Pose2D(1.0, 0.5, 0.0), Pose2D(2.0, 0.0, 0.0), Pose2D(2.0, -0.5, 0.7),
                             Pose2D(3.0, 1.0, -0.7), Pose2D(1.5, -1.0, 0.0), Pose2D(3.0, 0.0, 1.5)}) {
    SCOPED_TRACE("goal " + std::to_string(goal.x) + " " + std::to_string(goal.y) + " " + std::to_string(goal.yaw));
    double clock = 0.0;
    Replanner replanner(checker, v.generator, pp, rp, [&clock] { return clock; });
    Footstep l, r;
    stanceAround(Pose2D(), v.robot->config.feet_separation, &l, &r);
    replanner.setStance(l, r);
    replanner.setGoal(goal, 0.1, 0.15);
    const ReplanOutcome o = replanner.update(0, "");
    ASSERT_TRUE(o.emitted) << o.message;
    ASSERT_FALSE(o.stop) << o.message;
    const LowerBodyTrajectory& t = replanner.trajectory();
    // Walked as cut at the horizon. The replanner cuts later only when the walk stopping right after the cut's last
    // step is out of the legs' reach; never for joint speeds any more.
    const int cut = std::min(rp.horizon_steps, replanner.plannedStepCount());
    if (static_cast<int>(t.timing.size()) != cut) {
      ++later_cuts;
      std::vector<Footstep> feet;
      for (int j = 0; j < cut; ++j) feet.push_back(replanner.plannedStep(j).foot);
      LowerBodyTrajectory c;
      std::string why;
      EXPECT_NE(v.generator->generate(v.generator->standingState(Pose2D()), feet, 0, &c, &why), GaitStatus::kOk);
      EXPECT_EQ(why.find("rad/s"), std::string::npos) << why;
    }
    EXPECT_EQ(t.checks.joint_velocity_violations, 0);
    EXPECT_LE(t.checks.max_joint_speed_ratio, 1.0);
    EXPECT_LE(t.checks.max_swing_slowdown, v.gait.max_swing_slowdown);
    ++walks;
    stretched_walks += t.checks.slowed_swings > 0;
    most_stretched = std::max(most_stretched, t.checks.max_swing_slowdown);
    for (size_t i = 0; i < t.timing.size(); ++i, ++steps) {
      std::string where;
      EXPECT_EQ(protrusion(v, t, replanner.actions(), i, &where), 0.0) << "step " << i << ": " << where;
      // The fine volumes hold them too: each holds the corners of the links' end segments, the links' own corners.
      EXPECT_EQ(protrusion(v, t, replanner.actions(), i, &where, true), 0.0) << "step " << i << " (fine): " << where;
    }
  }
  std::printf(
      "%d planned walks (%d steps), %d with stretched swings, the most by %.3f; %d cut later than the horizon\n", walks,
      steps, stretched_walks, most_stretched, later_cuts);
  EXPECT_LT(later_cuts, walks / 2);
  // The walks include the case that was refused, or this test would prove nothing about it.
  EXPECT_GE(stretched_walks, 1);
}

namespace {

/// A plan of the small set's planner from standing at the origin to `goal` in `map`, walked by the gait.
struct PlannedWalk {
  PlanResult plan;
  std::vector<int> actions;
  LowerBodyTrajectory traj;
  GaitStatus gait = GaitStatus::kOk;
  std::string why;
};

PlannedWalk planAndWalk(const Volumes& v, std::shared_ptr<OccupancyMap> map, const Eigen::AlignedBox2d& floor,
                        const Pose2D& goal, const PlannerParameters& pp) {
  auto checker =
      std::make_shared<EnvironmentStepChecker>(v.set, map, std::make_shared<FloorZones>(), v.robot->config, floor);
  FootstepPlanner planner(checker, pp);
  PlanRequest req;
  stanceAround(Pose2D(), v.robot->config.feet_separation, &req.left, &req.right);
  req.goal = goal;
  PlannedWalk out;
  out.plan = planner.plan(req);
  std::vector<Footstep> feet;
  for (const PlannedStep& s : out.plan.steps) {
    out.actions.push_back(s.action);
    feet.push_back(s.foot);
  }
  if (out.plan.status == PlanStatus::kSolved)
    out.gait = v.generator->generate(v.generator->standingState(Pose2D()), feet, 0, &out.traj, &out.why);
  return out;
}

}  // namespace

// The scene suite's 8 cm bar (5 cm deep, 8 cm of 2 cm map cells) across the whole floor, with the planner's own set:
// no regular action lands beyond it, so the plan must cross it with a prep, a lead and a trail action. The gait walks
// the plan within the joint limits, every body stays inside the volumes of its steps, and the legs' exact geometry
// every 1 ms touches nothing.
TEST(SweptVolumes, PlannerStepsOverABarAndThePlanPassesTheExactCheck) {
  const Volumes& v = Volumes::production();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  auto map = std::make_shared<OccupancyMap>();
  ASSERT_EQ(
      map->setObstacle("bar", ObstacleShape::box(0.05, 3.0, 0.08), ObstaclePose::fromXyzRpy(1.20, 0.0, 0.04, 0, 0, 0)),
      MapStatus::kOk);
  const Eigen::AlignedBox2d floor(Eigen::Vector2d(-1.0, -1.2), Eigen::Vector2d(3.0, 1.2));
  PlannerParameters pp;
  pp.time_budget = 10.0;  // generous: the machine is shared; nothing below depends on time
  pp.improvement_time = 0.0;
  const PlannedWalk w = planAndWalk(v, map, floor, Pose2D(2.3, 0.0, 0.0), pp);
  ASSERT_EQ(w.plan.status, PlanStatus::kSolved) << w.plan.message;
  ASSERT_EQ(w.gait, GaitStatus::kOk) << w.why;
  int leads = 0;
  for (size_t i = 0; i < w.actions.size(); ++i) {
    const int prev = i == 0 ? set.standingAction(v.robot->config.feet_separation) : w.actions[i - 1];
    EXPECT_TRUE(set.canFollow(prev, w.actions[i])) << "step " << i;
    leads += set.kind(w.actions[i]) == ActionKind::kCrossingLead;
    // No sole on the bar (x 1.175 to 1.225).
    EXPECT_GT(std::abs(w.plan.steps[i].foot.pose.x - 1.20), 0.025 + 0.5 * v.robot->config.sole_length);
  }
  EXPECT_EQ(leads, 1) << "one crossing (prep, lead, trail) passes the bar";
  EXPECT_EQ(w.traj.checks.joint_limit_violations, 0);
  EXPECT_LE(w.traj.checks.max_joint_speed_ratio, 1.0);
  SampledMotionChecker exact(v.bodies, map->fclTree());
  for (size_t i = 0; i < w.actions.size(); ++i) {
    double t0, t1, t_hit = 0.0;
    std::string body, where;
    stepSpan(w.traj, i, v.gait.double_support, &t0, &t1);
    EXPECT_FALSE(exact.collides(w.traj, t0, t1, 0.001, false, &t_hit, &body))
        << "step " << i << " (" << toString(set.kind(w.actions[i])) << "): " << body << " at " << t_hit - t0;
    EXPECT_EQ(protrusion(v, w.traj, w.actions, i, &where), 0.0)
        << "step " << i << " (" << toString(set.kind(w.actions[i])) << "): " << where;
  }
}

// On open floor the planner, with its anytime improvement, walks regular steps only: a crossing costs more than the
// regular steps over the same distance, and ranks behind them.
TEST(SweptVolumes, PlannerPrefersRegularStepsOnOpenFloor) {
  const Volumes& v = Volumes::get();
  ASSERT_TRUE(v.set) << v.error;
  const ActionSet& set = v.set->actions();
  auto map = std::make_shared<OccupancyMap>();
  const Eigen::AlignedBox2d floor(Eigen::Vector2d(-1.0, -1.5), Eigen::Vector2d(3.0, 1.5));
  for (uint32_t seed : {1u, 2u, 3u}) {
    PlannerParameters pp;
    pp.time_budget = 5.0;
    pp.improvement_time = 0.5;
    pp.max_iterations = 3000;  // the same plan whatever the machine's load
    pp.seed = seed;
    const PlannedWalk w = planAndWalk(v, map, floor, Pose2D(2.0, 0.0, 0.0), pp);
    ASSERT_EQ(w.plan.status, PlanStatus::kSolved) << w.plan.message;
    for (size_t i = 0; i < w.actions.size(); ++i)
      EXPECT_FALSE(set.isCrossing(w.actions[i]))
          << "seed " << seed << ": step " << i << " of " << w.actions.size() << " " << toString(set.kind(w.actions[i]));
  }
}
