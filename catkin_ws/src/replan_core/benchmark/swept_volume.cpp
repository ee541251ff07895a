// Benchmark of the swept-volume step check in a 10 m x 10 m cluttered room at 2 cm, against the 15 ms
// sampled leg-link check of the original HRP-2 planner and the exact 1 ms sampled check, in one process; and the
// same on stances 0.2 to 0.6 m from one obstacle (a crate, a wall, a corner or a pillar). Counts which half of the
// check (lift-off or landing) refuses the steps the exact check finds free; the coarse volumes alone against the
// check with its second level (the fine volumes where the coarse ones collide), and the second level's cost apart;
// and the cost of the check against moving obstacles (three crates crossing near each step), untimed and timed.
// Prints JSON. Usage: bench_swept_volume [--robot hrp2c] [--cache DIR] [--steps N] [--seed S]
// [--upper-body-margin M] [--fine-piece-travel M] (a set built so: replan_precompute_swept_volumes takes the same
// options)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "replan_core/common/command_line.h"
#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/moving_obstacles.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/planner/environment_step_checker.h"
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

/// How much of their margin the links' motion uses (marginUse): the worst lower-body and upper-body links.
struct MarginUse {
  double lower = 0.0, upper = 0.0;
  std::string lower_body, upper_body;
  void merge(const MarginUse& o) {
    if (o.lower > lower) std::tie(lower, lower_body) = std::tie(o.lower, o.lower_body);
    if (o.upper > upper) std::tie(upper, upper_body) = std::tie(o.upper, o.upper_body);
  }
};

/// What the checks answered over a set of steps, against the exact 1 ms check.
struct StepStats {
  std::vector<double> sv_us, base_us, exact_us, sv_free_us, sv_hit_us;
  int steps = 0, exact_hits = 0, sv_hits = 0, base_hits = 0;
  int sv_false_free = 0, sv_false_collision = 0, base_false_free = 0, base_false_collision = 0;
  /// The coarse volumes alone (no second level), timed likewise
  std::vector<double> coarse_us;
  int coarse_hits = 0, coarse_false_free = 0, coarse_false_collision = 0;
  /// Steps whose coarse check collided (the second level ran): the full check's time less the coarse one's
  std::vector<double> refine_us;
  /// How much of their margin the links' motion uses (marginUse), worst over the steps of regular walks the planner
  /// may take (regularContext); and over those walks in which the gait stretched no swing (no context walk does)
  int margin_steps = 0, margin_steps_unstretched = 0;
  MarginUse margin_used, margin_used_unstretched;
  /// Steps the exact check finds free that each half of the swept volumes refuses (both may)
  int false_collision_up = 0, false_collision_down = 0;
  /// Those steps by the half and link of their earliest colliding piece ("up r_hand_link")
  std::map<std::string, int> false_collision_pieces;
  /// The exactly free steps by their clearance (Clearance): those the swept volumes refuse, and those they accept
  std::map<std::string, int> clearance_refused, clearance_accepted;
  /// The refused ones that clear the map by the ladder's largest margin, by their earliest colliding piece
  std::map<std::string, int> clear_refused_pieces;
};

/// How close the real motion of a free step comes to the map: the exact 1 ms check with the robot's shapes grown by
/// each margin of a ladder (RobotBodies::inflated); the first that collides bounds the clearance from above.
class Clearance {
 public:
  /// Empty (clearances not measured, `why` says why) for a robot whose shapes cannot be grown (meshes).
  Clearance(const RobotBodies& bodies, std::string* why) {
    for (double m : {0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.06, 0.08, 0.12, 0.16}) {
      auto grown = std::make_shared<RobotBodies>();
      if (!bodies.inflated(m, grown.get(), why)) {
        ladder_.clear();
        return;
      }
      ladder_.emplace_back(m, std::move(grown));
    }
  }
  bool measured() const { return !ladder_.empty(); }
  /// The class of a span that clears the map by the ladder's largest margin.
  std::string clearBucket() const { return ">= " + centimetres(ladder_.back().first); }
  /// The clearance class of the span t0..t1 of `traj` against `tree` ("< 1.5 cm", ..., ">= 8 cm").
  std::string bucket(const LowerBodyTrajectory& traj, double t0, double t1,
                     const std::shared_ptr<const fcl::OcTree<double>>& tree) const {
    for (const auto& [margin, grown] : ladder_) {
      const SampledMotionChecker checker(grown, tree);
      if (checker.collides(traj, t0, t1, 0.001, true)) return "< " + centimetres(margin);
    }
    return clearBucket();
  }

 private:
  static std::string centimetres(double m) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g cm", 100.0 * m);
    return buf;
  }
  std::vector<std::pair<double, std::shared_ptr<const RobotBodies>>> ladder_;
};

/// One random walk's steps: the support soles, their sides, the actions, and the gait's trajectory of them.
struct Walk {
  std::vector<Pose2D> supports;
  std::vector<Side> sides;
  std::vector<int> ids;
  LowerBodyTrajectory traj;
};

/// Walks `n` random actions from standing at `centre`; false when the gait refuses the walk.
bool randomWalk(const WalkingPatternGenerator& generator, const ActionSet& actions, const Pose2D& centre, int n,
                std::mt19937* rng, Walk* w) {
  std::uniform_int_distribution<int> pick(0, static_cast<int>(actions.size()) - 1);
  const WalkState start = generator.standingState(centre);
  Pose2D feet[2] = {start.feet[0], start.feet[1]};
  Side support = Side::kRight;
  std::vector<Footstep> footsteps;
  *w = Walk();
  for (int i = 0; i < n; ++i) {
    const int a = pick(*rng);
    const Footstep f = actions.apply(feet[static_cast<int>(support)], support, a);
    w->supports.push_back(feet[static_cast<int>(support)]);
    w->sides.push_back(support);
    w->ids.push_back(a);
    footsteps.push_back(f);
    feet[static_cast<int>(f.side)] = f.pose;
    support = f.side;
  }
  std::string error;
  return generator.generate(start, footsteps, 0, &w->traj, &error) == GaitStatus::kOk;
}

/// How far the box corners of every body stick out of its pieces of the step's coarse volumes shrunk by the body's
/// margin, every 1 ms of the span [t0, t1] the check covers: the share of the margin that the motion of this context
/// needs (the volumes' windows and sampling allowance hold the context walks exactly; the margin holds the rest).
void marginUse(const SweptVolumeSet& set, const RobotBodies& rb, const Walk& w, size_t i, int prev, double t0,
               double t1, MarginUse* use) {
  const ActionSet& actions = set.actions();
  const auto& bodies = rb.bodies();
  std::vector<std::vector<const VolumePiece*>> pieces(bodies.size());
  const int a = w.ids[i];
  std::vector<const VolumeRange*> ranges = {&set.downVolume(a)};
  if (!actions.ownsLiftOff(a)) ranges.push_back(&set.upVolume(actions.action(prev).pose_index));
  for (const VolumeRange* r : ranges)
    for (uint32_t k = 0; k < r->piece_count; ++k) {
      const VolumePiece& p = set.pieces()[r->first_piece + k];
      if (p.link >= 0 && static_cast<size_t>(p.link) < pieces.size()) pieces[static_cast<size_t>(p.link)].push_back(&p);
    }
  const bool mirror = w.sides[i] == Side::kLeft;  // volumes are stored for a left swing (right support)
  const Eigen::Isometry3d inv = w.supports[i].toIsometry().inverse();
  std::vector<Eigen::Isometry3d> poses;
  Eigen::VectorXd q;
  for (double t = t0; t <= t1 + 1e-9; t += 0.001) {
    rb.linkPosesAt(w.traj, t, &poses, &q);
    for (size_t b = 0; b < bodies.size(); ++b) {
      const size_t slot = mirror ? static_cast<size_t>(rb.mirrorBody(static_cast<int>(b))) : b;
      const double margin = bodies[b].lower_body ? set.parameters().margin : set.parameters().upper_body_margin;
      double& worst = bodies[b].lower_body ? use->lower : use->upper;
      for (const auto& c : bodies[b].corners) {
        Eigen::Vector3d p = inv * (poses[static_cast<size_t>(bodies[b].link)] * c);
        if (mirror) p.y() = -p.y();
        const double best = distanceOutside(p, pieces[slot], margin);
        if (best > worst) {
          worst = best;
          (bodies[b].lower_body ? use->lower_body : use->upper_body) = bodies[b].name;
        }
      }
    }
  }
}

/// Whether step `i` of `w` lies in a context the planner may produce from regular steps alone: the steps up to the
/// next one regular and each allowed after the one before (ActionSet::canFollow). The random walks also string
/// crossing actions out of their family's order, contexts their volumes do not cover and the planner never takes.
bool regularContext(const ActionSet& actions, const Walk& w, size_t i, int stand) {
  for (size_t k = 0; k <= i + 1 && k < w.ids.size(); ++k)
    if (actions.isCrossing(w.ids[k]) || !actions.canFollow(k == 0 ? stand : w.ids[k - 1], w.ids[k])) return false;
  return true;
}

/// Does one half collide as the check takes it: its coarse volume, then its fine one (when it has one)?
bool halfCollides(const SweptVolumeChecker& checker, const VolumeRange& coarse, const VolumeRange& fine,
                  const Pose2D& support, Side side) {
  return checker.collides(coarse, support, side) && (fine.piece_count == 0 || checker.collides(fine, support, side));
}

/// Checks step `i` of `w` with the swept volumes (timed over `repeats`; `coarse` is a checker without the second
/// level), the 15 ms baseline and the exact check.
void measureStep(const SweptVolumeChecker& checker, const SweptVolumeChecker& coarse,
                 const SampledMotionChecker& sampled, const RobotBodies& bodies, const Clearance& clearance,
                 const std::shared_ptr<const fcl::OcTree<double>>& tree, double double_support, int stand,
                 const Walk& w, size_t i, int repeats, StepStats* st) {
  const SweptVolumeSet& set = checker.set();
  const ActionSet& actions = set.actions();
  double t0, t1;
  stepSpan(w.traj, i, double_support, &t0, &t1);
  const int prev = i == 0 ? stand : w.ids[i - 1], a = w.ids[i];
  StepCheck c = StepCheck::kFree;
  const auto a0 = Clock::now();
  for (int r = 0; r < repeats; ++r) c = checker.check(w.supports[i], w.sides[i], prev, a);
  const auto a1 = Clock::now();
  StepCheck cc = StepCheck::kFree;
  for (int r = 0; r < repeats; ++r) cc = coarse.check(w.supports[i], w.sides[i], prev, a);
  const double coarse_us = micros(a1, Clock::now()) / repeats;
  const auto b1 = Clock::now();
  const bool base = sampled.collides(w.traj, t0, t1, 0.015, false);
  const auto a2 = Clock::now();
  const bool exact = sampled.collides(w.traj, t0, t1, 0.001, true);
  const auto a3 = Clock::now();
  const double us = micros(a0, a1) / repeats;
  st->sv_us.push_back(us);
  st->base_us.push_back(micros(b1, a2));
  st->coarse_us.push_back(coarse_us);
  const bool coarse_hit = cc == StepCheck::kCollision;
  if (coarse_hit) st->refine_us.push_back(us - coarse_us);
  st->coarse_hits += coarse_hit;
  st->coarse_false_free += exact && !coarse_hit;
  st->coarse_false_collision += coarse_hit && !exact;
  if (regularContext(actions, w, i, stand)) {
    MarginUse use;
    marginUse(set, bodies, w, i, prev, t0, t1, &use);
    ++st->margin_steps;
    st->margin_used.merge(use);
    if (w.traj.checks.slowed_swings == 0) {
      ++st->margin_steps_unstretched;
      st->margin_used_unstretched.merge(use);
    }
  }
  st->exact_us.push_back(micros(a2, a3));
  const bool sv = c == StepCheck::kCollision;
  (sv ? st->sv_hit_us : st->sv_free_us).push_back(us);
  // The halves on their own: the lift-off half of the stance (none for a crossing prep or lead), the landing half.
  const int pose = actions.action(prev).pose_index;
  const bool up = !actions.ownsLiftOff(a) &&
                  halfCollides(checker, set.upVolume(pose), set.fineUpVolume(pose), w.supports[i], w.sides[i]);
  const bool down = halfCollides(checker, set.downVolume(a), set.fineDownVolume(a), w.supports[i], w.sides[i]);
  ++st->steps;
  st->exact_hits += exact;
  st->sv_hits += sv;
  st->base_hits += base;
  st->sv_false_free += exact && !sv;
  st->sv_false_collision += sv && !exact;
  st->false_collision_up += up && !exact;
  st->false_collision_down += down && !exact;
  std::string piece;
  if (sv && !exact) {
    PieceHit hit;
    checker.check(w.supports[i], w.sides[i], prev, a, &hit);
    piece = std::string(toString(hit.phase)) + " " + hit.link;
    ++st->false_collision_pieces[piece];
  }
  st->base_false_free += exact && !base;
  st->base_false_collision += base && !exact;
  if (!exact && clearance.measured()) {
    const std::string bucket = clearance.bucket(w.traj, t0, t1, tree);
    ++(sv ? st->clearance_refused : st->clearance_accepted)[bucket];
    if (sv && bucket == clearance.clearBucket()) ++st->clear_refused_pieces[piece];
  }
}

/// Free steps (under the exact check) that the swept volumes refuse, as a fraction.
double refusedRate(int false_collisions, int steps, int exact_hits) {
  return steps > exact_hits ? static_cast<double>(false_collisions) / (steps - exact_hits) : 0.0;
}

/// The `n` most frequent entries of `counts`, as a JSON object.
std::string topCounts(const std::map<std::string, int>& counts, size_t n) {
  std::vector<std::pair<int, std::string>> v;
  for (const auto& e : counts) v.emplace_back(-e.second, e.first);
  std::sort(v.begin(), v.end());
  std::string out = "{";
  for (size_t i = 0; i < v.size() && i < n; ++i)
    out += (i ? ", \"" : "\"") + v[i].second + "\": " + std::to_string(-v[i].first);
  return out + "}";
}

void printCheck(const char* name, const StepStats& st, const char* tail) {
  double total = 0.0;
  for (double t : st.sv_us) total += t;
  std::printf(
      "  \"%s\": {\"steps\": %d, \"exact_collisions\": %d, \"median_us\": %.2f, \"p95_us\": %.2f,"
      " \"max_us\": %.2f, \"checks_per_s\": %.0f, \"median_free_us\": %.2f, \"median_collision_us\": %.2f,"
      " \"collisions\": %d, \"false_free\": %d, \"false_collision\": %d, \"free_refused_rate\": %.4f,"
      " \"false_collision_up_half\": %d, \"false_collision_down_half\": %d, \"false_collision_first_piece\": %s,\n",
      name, st.steps, st.exact_hits, percentile(st.sv_us, 0.5), percentile(st.sv_us, 0.95), percentile(st.sv_us, 1.0),
      1e6 * st.sv_us.size() / std::max(1e-9, total), percentile(st.sv_free_us, 0.5), percentile(st.sv_hit_us, 0.5),
      st.sv_hits, st.sv_false_free, st.sv_false_collision, refusedRate(st.sv_false_collision, st.steps, st.exact_hits),
      st.false_collision_up, st.false_collision_down, topCounts(st.false_collision_pieces, 6).c_str());
  std::printf(
      "    \"coarse_only\": {\"median_us\": %.2f, \"collisions\": %d, \"false_free\": %d, \"false_collision\": %d,"
      " \"free_refused_rate\": %.4f},\n",
      percentile(st.coarse_us, 0.5), st.coarse_hits, st.coarse_false_free, st.coarse_false_collision,
      refusedRate(st.coarse_false_collision, st.steps, st.exact_hits));
  std::printf("    \"second_level\": {\"steps\": %zu, \"median_us\": %.2f, \"p95_us\": %.2f},\n", st.refine_us.size(),
              percentile(st.refine_us, 0.5), percentile(st.refine_us, 0.95));
  std::printf("    \"free_step_clearance\": {\"refused\": %s, \"accepted\": %s, \"refused_clear_first_piece\": %s},\n",
              topCounts(st.clearance_refused, 20).c_str(), topCounts(st.clearance_accepted, 20).c_str(),
              topCounts(st.clear_refused_pieces, 8).c_str());
  std::printf(
      "    \"margin_used_m\": {\"steps\": %d, \"lower_body\": %.4f, \"lower_body_link\": \"%s\", \"upper_body\": %.4f,"
      " \"upper_body_link\": \"%s\", \"unstretched_steps\": %d, \"unstretched_lower_body\": %.4f,"
      " \"unstretched_upper_body\": %.4f, \"unstretched_upper_body_link\": \"%s\"}}%s\n",
      st.margin_steps, st.margin_used.lower, st.margin_used.lower_body.c_str(), st.margin_used.upper,
      st.margin_used.upper_body.c_str(), st.margin_steps_unstretched, st.margin_used_unstretched.lower,
      st.margin_used_unstretched.upper, st.margin_used_unstretched.upper_body.c_str(), tail);
}

/// One obstacle of the near case, and the distance (m) from a floor point to its footprint.
struct NearObstacle {
  std::vector<std::pair<ObstacleShape, ObstaclePose>> parts;
  std::vector<Eigen::Vector3d> boxes;  ///< per part: half x, half y of its footprint, and radius (> 0: a cylinder)
  std::vector<Pose2D> frames;
  double distance(double x, double y) const {
    double d = 1e30;
    for (size_t i = 0; i < boxes.size(); ++i) {
      const Pose2D l = frames[i].relative(Pose2D(x, y, 0.0));
      if (boxes[i].z() > 0.0) {
        d = std::min(d, std::hypot(l.x, l.y) - boxes[i].z());
      } else {
        const double dx = std::max(0.0, std::abs(l.x) - boxes[i].x()), dy = std::max(0.0, std::abs(l.y) - boxes[i].y());
        d = std::min(d, std::hypot(dx, dy));
      }
    }
    return d;
  }
  void add(const ObstacleShape& shape, double x, double y, double z, double yaw, double hx, double hy, double r) {
    parts.emplace_back(shape, ObstaclePose::fromXyzRpy(x, y, z, 0, 0, yaw));
    boxes.emplace_back(hx, hy, r);
    frames.emplace_back(x, y, yaw);
  }
};

/// A crate, a wall, a corner of two walls or a pillar at the origin, turned at random.
NearObstacle nearObstacle(int kind, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  NearObstacle o;
  const double yaw = M_PI * (2.0 * u(*rng) - 1.0);
  switch (kind % 4) {
    case 0: {
      const double sx = 0.3 + 0.5 * u(*rng), sy = 0.3 + 0.5 * u(*rng), h = 0.3 + 0.9 * u(*rng);
      o.add(ObstacleShape::box(sx, sy, h), 0.0, 0.0, 0.5 * h, yaw, 0.5 * sx, 0.5 * sy, 0.0);
      break;
    }
    case 1:
      o.add(ObstacleShape::box(3.0, 0.1, 2.0), 0.0, 0.0, 1.0, yaw, 1.5, 0.05, 0.0);
      break;
    case 2: {
      const double c = std::cos(yaw), s = std::sin(yaw);
      o.add(ObstacleShape::box(2.0, 0.1, 2.0), 1.0 * c, 1.0 * s, 1.0, yaw, 1.0, 0.05, 0.0);
      o.add(ObstacleShape::box(0.1, 2.0, 2.0), -1.0 * s, 1.0 * c, 1.0, yaw, 0.05, 1.0, 0.0);
      break;
    }
    default: {
      const double r = 0.05 + 0.15 * u(*rng), h = 0.5 + 1.5 * u(*rng);
      o.add(ObstacleShape::cylinder(r, h), 0.0, 0.0, 0.5 * h, 0.0, 0.0, 0.0, r);
      break;
    }
  }
  return o;
}

/// Steps from stances whose feet centre lies 0.2 to 0.6 m from one obstacle: walks of two random actions from a
/// stance drawn at that distance with a random heading; each step whose stance centre lies in the band is counted.
void measureNearObstacles(const WalkingPatternGenerator& generator, const std::shared_ptr<const SweptVolumeSet>& set,
                          const std::shared_ptr<const RobotBodies>& bodies, const Clearance& clearance,
                          double double_support, int stand, int target_steps, int repeats, std::mt19937* rng,
                          StepStats* st, int* walks_refused) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const ActionSet& actions = set->actions();
  for (int trial = 0; st->steps < target_steps; ++trial) {
    const NearObstacle o = nearObstacle(trial, rng);
    Pose2D centre;
    do {
      centre = Pose2D(4.0 * u(*rng) - 2.0, 4.0 * u(*rng) - 2.0, M_PI * (2.0 * u(*rng) - 1.0));
    } while (o.distance(centre.x, centre.y) < 0.2 || o.distance(centre.x, centre.y) > 0.6);
    OccupancyMap map;
    for (size_t k = 0; k < o.parts.size(); ++k)
      map.setObstacle("near" + std::to_string(k), o.parts[k].first, o.parts[k].second);
    const SweptVolumeChecker checker(set, map.fclTree());
    SweptVolumeChecker coarse(set, map.fclTree());
    coarse.setRefine(false);
    const SampledMotionChecker sampled(bodies, map.fclTree());
    Walk w;
    if (!randomWalk(generator, actions, centre, 2, rng, &w)) {
      ++*walks_refused;
      continue;
    }
    for (size_t i = 0; i < w.ids.size() && st->steps < target_steps; ++i) {
      const Pose2D& s = w.supports[i];
      const Pose2D other =
          i == 0 ? generator.standingState(centre).feet[static_cast<int>(otherSide(w.sides[i]))] : w.supports[i - 1];
      const double d = o.distance(0.5 * (s.x + other.x), 0.5 * (s.y + other.y));
      if (d < 0.2 || d > 0.6) continue;
      measureStep(checker, coarse, sampled, *bodies, clearance, map.fclTree(), double_support, stand, w, i, repeats,
                  st);
    }
  }
}

}  // namespace

struct MovingCheckStats {
  std::vector<double> static_us, untimed_us, timed_us;  ///< per check
  int steps = 0, met_untimed = 0, met_timed = 0;
};

/// Three 0.5 m crates within 1.5 m of the support, each crossing at 0.5 to 1.5 m/s in a random direction.
std::shared_ptr<MovingObstacles> crossingCrates(const Pose2D& near, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<MovingObstacle> crates(3);
  for (size_t i = 0; i < crates.size(); ++i) {
    MovingObstacle& o = crates[i];
    o.id = "crate_" + std::to_string(i);
    o.half_extents = Eigen::Vector3d(0.25, 0.25, 0.3);
    const double r = 0.5 + 1.0 * u(*rng), a = 2.0 * M_PI * u(*rng), heading = 2.0 * M_PI * u(*rng);
    const double speed = 0.5 + u(*rng);
    o.motion.position = Eigen::Vector3d(near.x + r * std::cos(a), near.y + r * std::sin(a), 0.3);
    o.motion.velocity = Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    o.motion.still = false;
  }
  auto moving = std::make_shared<MovingObstacles>();
  moving->set(std::move(crates));
  return moving;
}

/// The planner's step check (EnvironmentStepChecker) on steps the room leaves free, with and without crossing crates:
/// untimed (anywhere over a 2 s planning window, as for the planner's new steps) and timed (each piece over its own
/// instants after a lift-off within that window, as the replanner revalidates). Each figure is the mean of `repeats`.
MovingCheckStats measureMovingChecks(const std::shared_ptr<const SweptVolumeSet>& set, const RobotConfig& config,
                                     int stand, int steps, int repeats, std::mt19937* rng) {
  auto map = std::make_shared<OccupancyMap>();
  buildRoom(map.get(), rng);
  EnvironmentStepChecker checker(set, map, std::make_shared<FloorZones>(), config,
                                 Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0)));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n_actions = static_cast<int>(set->actions().size());
  MovingCheckStats st;
  auto timed = [&](auto&& check) {
    const auto t0 = Clock::now();
    bool met = false;
    for (int r = 0; r < repeats; ++r) met = check().status == StepStatus::kMovingObstacle;
    return std::make_pair(micros(t0, Clock::now()) / repeats, met);
  };
  for (int tries = 0; st.steps < steps && tries < 100 * steps; ++tries) {
    Footstep support;
    support.side = u(*rng) < 0.5 ? Side::kLeft : Side::kRight;
    support.pose = Pose2D(1.0 + 8.0 * u(*rng), 1.0 + 8.0 * u(*rng), M_PI * (2.0 * u(*rng) - 1.0));
    const int a = std::min(n_actions - 1, static_cast<int>(u(*rng) * n_actions));
    checker.setMovingObstacles(nullptr, 0.0, 0.0);
    if (!checker.checkStep(support, stand, a).valid()) continue;  // the moving check runs on statically free steps
    st.static_us.push_back(timed([&] { return checker.checkStep(support, stand, a); }).first);
    checker.setMovingObstacles(crossingCrates(support.pose, rng), 0.0, 2.0);
    const auto untimed = timed([&] { return checker.checkStep(support, stand, a); });
    const double lift_off = 2.0 * u(*rng);
    const auto at = timed([&] { return checker.checkStepAt(support, stand, a, lift_off); });
    st.untimed_us.push_back(untimed.first);
    st.timed_us.push_back(at.first);
    st.met_untimed += untimed.second;
    st.met_timed += at.second;
    ++st.steps;
  }
  return st;
}

int main(int argc, char** argv) {
  std::string robot_name = "hrp2c", cache = defaultSweptVolumeCacheDir();
  int target_steps = 2000, repeats = 20;
  unsigned seed = 1;
  SweptVolumeParameters params;
  CommandLine cl("bench_swept_volume", "Times the swept-volume checks; prints JSON.");
  cl.option("--robot", &robot_name, "NAME", "robot name")
      .option("--cache", &cache, "DIR", "swept-volume cache folder")
      .option("--steps", &target_steps, "N", "steps checked")
      .option("--seed", &seed, "S", "RNG seed")
      .option("--upper-body-margin", &params.upper_body_margin, "M", "the set's upper-body margin (m)")
      .option("--fine-piece-travel", &params.fine_piece_travel, "M",
              "the set's fine volumes' piece travel (m; 0: none)");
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
                              params, cache, nullptr, set.get(), &report, &error) != SweptVolumeStatus::kOk) {
    std::fprintf(stderr, "swept volumes: %s\n", error.c_str());
    return 1;
  }
  const double load_or_build_s = micros(tb, Clock::now()) * 1e-6;

  std::string clearance_why;
  const Clearance clearance(*bodies, &clearance_why);
  std::mt19937 rng(seed);
  OccupancyMap map;
  buildRoom(&map, &rng);
  SweptVolumeChecker checker(set, map.fclTree());
  SweptVolumeChecker coarse(set, map.fclTree());
  coarse.setRefine(false);
  SampledMotionChecker sampled(bodies, map.fclTree());
  const ActionSet& actions = set->actions();
  const int stand = actions.standingAction(robot->config.feet_separation);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  StepStats room;
  int refused = 0;
  while (room.steps < target_steps) {
    // A random walk of 10 steps from a random stance in the room.
    const Pose2D centre(1.0 + 8.0 * u(rng), 1.0 + 8.0 * u(rng), M_PI * (2.0 * u(rng) - 1.0));
    Walk w;
    if (!randomWalk(*generator, actions, centre, 10, &rng, &w)) {
      ++refused;
      continue;
    }
    for (size_t i = 0; i < w.ids.size() && room.steps < target_steps; ++i)
      measureStep(checker, coarse, sampled, *bodies, clearance, map.fclTree(), gait.double_support, stand, w, i,
                  repeats, &room);
  }
  std::mt19937 near_rng(seed + 1000);
  StepStats near;
  int near_refused = 0;
  measureNearObstacles(*generator, set, bodies, clearance, gait.double_support, stand, std::max(1, target_steps / 2),
                       repeats, &near_rng, &near, &near_refused);

  std::mt19937 moving_rng(seed + 2000);
  const MovingCheckStats moving =
      measureMovingChecks(set, robot->config, stand, std::max(1, target_steps / 2), repeats, &moving_rng);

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

  const double sv_median = percentile(room.sv_us, 0.5), base_median = percentile(room.base_us, 0.5);
  std::printf("{\n  \"benchmark\": \"swept_volume\", \"robot\": \"%s\", \"seed\": %u,\n", robot->config.name.c_str(),
              seed);
  std::printf("  \"free_step_clearance\": \"%s\",\n",
              clearance.measured() ? "the exact 1 ms check with the shapes grown by 0.5 to 16 cm; '< m': free, and hit "
                                     "grown by m"
                                   : ("not measured: " + clearance_why).c_str());
  std::printf(
      "  \"room\": {\"size_m\": [10, 10], \"resolution_m\": %.3f, \"obstacles\": %zu, \"occupied_cells\": %zu,"
      " \"map_memory_mb\": %.2f},\n",
      map.resolution(), map.obstacleIds().size(), map.numOccupiedCells(), map.memoryUsage() / 1e6);
  std::printf(
      "  \"swept_volumes\": {\"actions\": %zu, \"landing_poses\": %zu, \"pieces\": %zu, \"memory_mb\": %.2f,"
      " \"load_or_build_s\": %.2f, \"built\": %s, \"build_threads\": %d, \"margin_m\": %.3f,"
      " \"upper_body_margin_m\": %.3f},\n",
      actions.size(), actions.poses().size(), set->pieces().size(), set->memoryUsage() / 1e6, load_or_build_s,
      report.gait_runs > 0 ? "true" : "false", report.threads, set->parameters().margin,
      set->parameters().upper_body_margin);
  std::printf("  \"steps\": %d, \"walks_refused_by_gait\": %d, \"exact_collisions\": %d,\n", room.steps, refused,
              room.exact_hits);
  printCheck("swept_volume_check", room, ",");
  std::printf("  \"near_obstacle_walks_refused_by_gait\": %d,\n", near_refused);
  printCheck("near_obstacle_check", near, ",");
  std::printf(
      "  \"sampled_15ms_check\": {\"median_us\": %.2f, \"p95_us\": %.2f, \"collisions\": %d, \"false_free\": %d,"
      " \"false_collision\": %d},\n",
      base_median, percentile(room.base_us, 0.95), room.base_hits, room.base_false_free, room.base_false_collision);
  std::printf("  \"exact_1ms_check\": {\"median_us\": %.2f, \"p95_us\": %.2f},\n", percentile(room.exact_us, 0.5),
              percentile(room.exact_us, 0.95));
  std::printf("  \"speedup_vs_15ms_median\": %.1f,\n", base_median / std::max(1e-9, sv_median));
  std::printf(
      "  \"moving_obstacle_check\": {\"steps\": %d, \"crates\": 3, \"static_median_us\": %.2f,"
      " \"untimed_median_us\": %.2f, \"timed_median_us\": %.2f, \"untimed_p95_us\": %.2f, \"timed_p95_us\": %.2f,"
      " \"met_untimed\": %d, \"met_timed\": %d},\n",
      moving.steps, percentile(moving.static_us, 0.5), percentile(moving.untimed_us, 0.5),
      percentile(moving.timed_us, 0.5), percentile(moving.untimed_us, 0.95), percentile(moving.timed_us, 0.95),
      moving.met_untimed, moving.met_timed);
  std::printf(
      "  \"move_tracked_box_0_5m\": {\"step_m\": 0.02, \"median_us\": %.1f, \"p95_us\": %.1f, \"max_us\": %.1f,"
      " \"cells\": %zu, \"mean_cells_cleared\": %.0f, \"jump_1m_median_us\": %.1f}\n}\n",
      percentile(move_us, 0.5), percentile(move_us, 0.95), percentile(move_us, 1.0),
      map.obstacleCells("tracked")->size(), cleared / 200.0, percentile(jump_us, 0.5));
  return 0;
}
