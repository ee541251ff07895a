// Benchmark of the swept-volume step check in a 10 m x 10 m cluttered room at 2 cm, against the 15 ms
// sampled leg-link check of the original HRP-2 planner and the exact 1 ms sampled check, in one process.
// Prints JSON. Usage: bench_swept_volume [--robot hrp2c] [--cache DIR] [--steps N] [--seed S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "replan_core/common/command_line.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/swept_volume/sampled_motion_checker.h"
#include "replan_core/swept_volume/swept_volume_builder.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

using namespace replan;
using Clock = std::chrono::steady_clock;

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

/// Walls, furniture-sized boxes and cylinders, thin bars near the floor, beams and spheres.
void buildRoom(OccupancyMap* map, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto put = [&](const std::string& id, const ObstacleShape& s, double x, double y, double z, double yaw) {
    map->setObstacle(id, s, ObstaclePose::fromXyzRpy(x, y, z, 0, 0, yaw));
  };
  put("wall_n", ObstacleShape::box(10.0, 0.1, 2.0), 5.0, 10.0, 1.0, 0);
  put("wall_s", ObstacleShape::box(10.0, 0.1, 2.0), 5.0, 0.0, 1.0, 0);
  put("wall_e", ObstacleShape::box(0.1, 10.0, 2.0), 10.0, 5.0, 1.0, 0);
  put("wall_w", ObstacleShape::box(0.1, 10.0, 2.0), 0.0, 5.0, 1.0, 0);
  for (int i = 0; i < 100; ++i) {
    const double x = 0.5 + 9.0 * u(*rng), y = 0.5 + 9.0 * u(*rng), yaw = M_PI * u(*rng);
    const std::string id = "o" + std::to_string(i);
    switch (i % 5) {
      case 0: {
        const double h = 0.3 + 0.9 * u(*rng);
        put(id, ObstacleShape::box(0.2 + 0.5 * u(*rng), 0.2 + 0.5 * u(*rng), h), x, y, 0.5 * h, yaw);
        break;
      }
      case 1: {
        const double h = 0.4 + 1.2 * u(*rng);
        put(id, ObstacleShape::cylinder(0.05 + 0.2 * u(*rng), h), x, y, 0.5 * h, 0);
        break;
      }
      case 2:
        put(id, ObstacleShape::box(0.01 + 0.04 * u(*rng), 0.5 + 1.0 * u(*rng), 0.01 + 0.04 * u(*rng)), x, y,
            0.01 + 0.25 * u(*rng), yaw);
        break;
      case 3:
        put(id, ObstacleShape::box(0.1, 1.0 + 1.0 * u(*rng), 0.1), x, y, 0.9 + 0.6 * u(*rng), yaw);
        break;
      default:
        put(id, ObstacleShape::sphere(0.05 + 0.15 * u(*rng)), x, y, 0.05 + 0.6 * u(*rng), 0);
        break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "hrp2c", cache = defaultSweptVolumeCacheDir();
  int target_steps = 2000, repeats = 20;
  unsigned seed = 1;
  CommandLine cl("bench_swept_volume", "Times the swept-volume checks; prints JSON.");
  cl.option("--robot", &robot_name, "NAME", "robot name")
      .option("--cache", &cache, "DIR", "swept-volume cache folder")
      .option("--steps", &target_steps, "N", "steps checked")
      .option("--seed", &seed, "S", "RNG seed");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  std::string error;
  auto robot = loadRobotShared(robot_name, &error);
  GaitParameters gait;
  if (!robot || !GaitParameters::forRobot(*robot, &gait, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  auto generator = std::make_shared<WalkingPatternGenerator>(robot, gait);
  auto bodies = std::make_shared<RobotBodies>();
  if (!RobotBodies::fromRobot(robot, bodies.get(), &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  auto set = std::make_shared<SweptVolumeSet>();
  BuildReport report;
  const auto tb = Clock::now();
  if (loadOrBuildSweptVolumes(bodies, gait, ActionSetParameters::forRobot(robot->config), motionSourceFor(generator),
                              SweptVolumeParameters(), cache, nullptr, set.get(), &report,
                              &error) != SweptVolumeStatus::kOk) {
    std::fprintf(stderr, "swept volumes: %s\n", error.c_str());
    return 1;
  }
  const double load_or_build_s = micros(tb, Clock::now()) * 1e-6;

  std::mt19937 rng(seed);
  OccupancyMap map;
  buildRoom(&map, &rng);
  SweptVolumeChecker checker(set, map.fclTree());
  SampledMotionChecker sampled(bodies, map.fclTree());
  const ActionSet& actions = set->actions();
  const int stand = actions.standingAction(robot->config.feet_separation);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(actions.size()) - 1);

  std::vector<double> sv_us, base_us, exact_us, sv_free_us, sv_hit_us;
  int steps = 0, exact_hits = 0, sv_hits = 0, base_hits = 0;
  int sv_false_free = 0, sv_false_collision = 0, base_false_free = 0, base_false_collision = 0, refused = 0;
  while (steps < target_steps) {
    // A random walk of 10 steps from a random stance in the room.
    const Pose2D centre(1.0 + 8.0 * u(rng), 1.0 + 8.0 * u(rng), M_PI * (2.0 * u(rng) - 1.0));
    const WalkState start = generator->standingState(centre);
    Pose2D feet[2] = {start.feet[0], start.feet[1]};
    Side support = Side::kRight;
    std::vector<Footstep> footsteps;
    std::vector<Pose2D> supports;
    std::vector<Side> sides;
    std::vector<int> ids;
    for (int i = 0; i < 10; ++i) {
      const int a = pick(rng);
      const Footstep f = actions.apply(feet[static_cast<int>(support)], support, a);
      supports.push_back(feet[static_cast<int>(support)]);
      sides.push_back(support);
      ids.push_back(a);
      footsteps.push_back(f);
      feet[static_cast<int>(f.side)] = f.pose;
      support = f.side;
    }
    LowerBodyTrajectory traj;
    if (generator->generate(start, footsteps, 0, &traj, &error) != GaitStatus::kOk) {
      ++refused;
      continue;
    }
    for (size_t i = 0; i < ids.size() && steps < target_steps; ++i, ++steps) {
      double t0, t1;
      stepSpan(traj, i, gait.double_support, &t0, &t1);
      const int prev = i == 0 ? stand : ids[i - 1];
      StepCheck c = StepCheck::kFree;
      const auto a0 = Clock::now();
      for (int r = 0; r < repeats; ++r) c = checker.check(supports[i], sides[i], prev, ids[i]);
      const auto a1 = Clock::now();
      const bool base = sampled.collides(traj, t0, t1, 0.015, false);
      const auto a2 = Clock::now();
      const bool exact = sampled.collides(traj, t0, t1, 0.001, true);
      const auto a3 = Clock::now();
      sv_us.push_back(micros(a0, a1) / repeats);
      base_us.push_back(micros(a1, a2));
      exact_us.push_back(micros(a2, a3));
      const bool sv = c == StepCheck::kCollision;
      (sv ? sv_hit_us : sv_free_us).push_back(sv_us.back());
      exact_hits += exact;
      sv_hits += sv;
      base_hits += base;
      sv_false_free += exact && !sv;
      sv_false_collision += sv && !exact;
      base_false_free += exact && !base;
      base_false_collision += base && !exact;
    }
  }
  double sv_total = 0.0;
  for (double t : sv_us) sv_total += t;

  // Moving one tracked 0.5 m box: 2 cm per update (a mocap rate at walking speeds), and 1 m jumps.
  ObstacleShape box = ObstacleShape::box(0.5, 0.5, 0.5);
  map.setObstacle("tracked", box, ObstaclePose::fromXyzRpy(5.0, 5.0, 0.25, 0, 0, 0));
  std::vector<double> move_us, jump_us;
  ObstacleUpdate up;
  size_t cleared = 0;
  for (int i = 1; i <= 200; ++i) {
    const double x = 5.0 + 0.02 * (i % 50 < 25 ? i % 25 : 25 - i % 25);
    const auto m0 = Clock::now();
    map.moveObstacle("tracked", ObstaclePose::fromXyzRpy(x, 5.0, 0.25, 0, 0, 0.01 * i), &up);
    move_us.push_back(micros(m0, Clock::now()));
    cleared += up.cells_cleared;
  }
  for (int i = 0; i < 20; ++i) {
    const auto m0 = Clock::now();
    map.moveObstacle("tracked", ObstaclePose::fromXyzRpy(i % 2 ? 4.0 : 5.0, 5.0, 0.25, 0, 0, 0), &up);
    jump_us.push_back(micros(m0, Clock::now()));
  }

  const double sv_median = percentile(sv_us, 0.5), base_median = percentile(base_us, 0.5);
  std::printf("{\n  \"benchmark\": \"swept_volume\", \"robot\": \"%s\", \"seed\": %u,\n", robot->config.name.c_str(),
              seed);
  std::printf(
      "  \"room\": {\"size_m\": [10, 10], \"resolution_m\": %.3f, \"obstacles\": %zu, \"occupied_cells\": %zu,"
      " \"map_memory_mb\": %.2f},\n",
      map.resolution(), map.obstacleIds().size(), map.numOccupiedCells(), map.memoryUsage() / 1e6);
  std::printf(
      "  \"swept_volumes\": {\"actions\": %zu, \"landing_poses\": %zu, \"pieces\": %zu, \"memory_mb\": %.2f,"
      " \"load_or_build_s\": %.2f, \"built\": %s, \"build_threads\": %d, \"margin_m\": %.3f},\n",
      actions.size(), actions.poses().size(), set->pieces().size(), set->memoryUsage() / 1e6, load_or_build_s,
      report.gait_runs > 0 ? "true" : "false", report.threads, set->parameters().margin);
  std::printf("  \"steps\": %d, \"walks_refused_by_gait\": %d, \"exact_collisions\": %d,\n", steps, refused,
              exact_hits);
  std::printf(
      "  \"swept_volume_check\": {\"median_us\": %.2f, \"p95_us\": %.2f, \"max_us\": %.2f, \"checks_per_s\": %.0f,"
      " \"median_free_us\": %.2f, \"median_collision_us\": %.2f, \"collisions\": %d, \"false_free\": %d,"
      " \"false_collision\": %d},\n",
      sv_median, percentile(sv_us, 0.95), percentile(sv_us, 1.0), 1e6 * sv_us.size() / sv_total,
      percentile(sv_free_us, 0.5), percentile(sv_hit_us, 0.5), sv_hits, sv_false_free, sv_false_collision);
  std::printf(
      "  \"sampled_15ms_check\": {\"median_us\": %.2f, \"p95_us\": %.2f, \"collisions\": %d, \"false_free\": %d,"
      " \"false_collision\": %d},\n",
      base_median, percentile(base_us, 0.95), base_hits, base_false_free, base_false_collision);
  std::printf("  \"exact_1ms_check\": {\"median_us\": %.2f, \"p95_us\": %.2f},\n", percentile(exact_us, 0.5),
              percentile(exact_us, 0.95));
  std::printf("  \"speedup_vs_15ms_median\": %.1f,\n", base_median / std::max(1e-9, sv_median));
  std::printf(
      "  \"move_tracked_box_0_5m\": {\"step_m\": 0.02, \"median_us\": %.1f, \"p95_us\": %.1f, \"max_us\": %.1f,"
      " \"cells\": %zu, \"mean_cells_cleared\": %.0f, \"jump_1m_median_us\": %.1f}\n}\n",
      percentile(move_us, 0.5), percentile(move_us, 0.95), percentile(move_us, 1.0),
      map.obstacleCells("tracked")->size(), cleared / 200.0, percentile(jump_us, 0.5));
  return 0;
}
