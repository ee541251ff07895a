#include "replan_core/action_set/action_set.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "replan_core/crossing/crossing_family.h"

namespace replan {

namespace {

Pose2D mirror(const Pose2D& p) { return {p.x, -p.y, -p.yaw}; }

// One `action_set` override of a robot config; what cannot apply goes to p->override_error.
void applyOverride(const std::string& name, const std::vector<double>& values, ActionSetParameters* p) {
  using P = ActionSetParameters;
  static const std::pair<const char*, double P::*> kScalars[] = {
      {"x_min", &P::x_min},
      {"x_max", &P::x_max},
      {"x_step", &P::x_step},
      {"y_min", &P::y_min},
      {"y_max", &P::y_max},
      {"y_step", &P::y_step},
      {"yaw_min", &P::yaw_min},
      {"yaw_max", &P::yaw_max},
      {"yaw_step", &P::yaw_step},
      {"sole_clearance", &P::sole_clearance},
      {"cross_x_min", &P::cross_x_min},
      {"cross_x_max", &P::cross_x_max},
      {"cross_x_step", &P::cross_x_step},
      {"trail_x_min", &P::trail_x_min},
      {"trail_x_max", &P::trail_x_max},
      {"cross_y_min", &P::cross_y_min},
      {"cross_y_max", &P::cross_y_max},
      {"cross_y_step", &P::cross_y_step},
      {"cross_yaw_max", &P::cross_yaw_max},
      {"cross_yaw_step", &P::cross_yaw_step},
      {"approach_x_min", &P::approach_x_min},
      {"approach_yaw_max", &P::approach_yaw_max},
      {"after_trail_x_min", &P::after_trail_x_min},
      {"prep_x_max", &P::prep_x_max},
      {"prep_x_step", &P::prep_x_step},
      {"cross_apex_min", &P::cross_apex_min},
  };
  auto fail = [&](const char* why) {
    if (p->override_error.empty()) p->override_error = "robot config action_set." + name + ": " + why;
  };
  if (name == "apex_levels") {
    p->apex_levels = values;
    return;
  }
  if (values.size() != 1) return fail("takes one number");
  if (name == "crossing") {
    if (values[0] != 0.0 && values[0] != 1.0) return fail("is 0 or 1");
    p->crossing = values[0] == 1.0;
    return;
  }
  for (const auto& s : kScalars)
    if (name == s.first) {
      p->*s.second = values[0];
      return;
    }
  fail("unknown parameter");
}

}  // namespace

std::vector<double> gridValues(double lo, double hi, double step) {
  std::vector<double> v;
  const int n = static_cast<int>(std::floor((hi - lo) / step + 1e-9));
  for (int i = 0; i <= n; ++i) v.push_back(lo + i * step);
  return v;
}

const char* toString(ActionKind k) {
  switch (k) {
    case ActionKind::kRegular:
      return "regular";
    case ActionKind::kCrossingLead:
      return "crossing_lead";
    case ActionKind::kCrossingTrail:
      return "crossing_trail";
    case ActionKind::kCrossingPrep:
      return "crossing_prep";
  }
  return "unknown";
}

CrossingRule ActionSetParameters::crossingRule() const { return crossingRuleOf(*this); }

double ActionSetParameters::robotScale(const RobotConfig& config) {
  return config.feet_separation > 0.0 ? config.feet_separation / kReferenceFeetSeparation : 1.0;
}

ActionSetParameters ActionSetParameters::forRobot(const RobotConfig& config) {
  ActionSetParameters p;
  const double k = robotScale(config);
  p.x_min *= k;
  p.x_max *= k;
  p.x_step *= k;
  p.y_min *= k;
  p.y_max *= k;
  p.y_step *= k;
  for (double& h : p.apex_levels) h *= std::min(1.0, k);
  p.sole_clearance *= k;
  scaleCrossingParameters(k, config.sole_length, &p);
  for (const auto& kv : config.action_set) applyOverride(kv.first, kv.second, &p);
  return p;
}

ActionSetParameters ActionSetParameters::pulledIn(int octant, double fraction) const {
  ActionSetParameters p = *this;
  auto pull = [fraction](bool max_end, double* lo, double* hi) {
    const double d = fraction * (*hi - *lo);
    if (max_end)
      *hi -= d;
    else
      *lo += d;
  };
  pull(octant & 1, &p.x_min, &p.x_max);
  pull(octant & 2, &p.y_min, &p.y_max);
  pull(octant & 4, &p.yaw_min, &p.yaw_max);
  return p;
}

std::string ActionSetParameters::rangesText() const {
  char text[128];
  std::snprintf(text, sizeof(text), "x [%.3f, %.3f] m, y [%.3f, %.3f] m, yaw [%.3f, %.3f] rad", x_min, x_max, y_min,
                y_max, yaw_min, yaw_max);
  return text;
}

bool ActionSetParameters::validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!override_error.empty()) {
    if (error) *error = override_error;
    return false;
  }
  const double vals[] = {x_min, x_max, x_step, y_min, y_max, y_step, yaw_min, yaw_max, yaw_step, sole_clearance};
  for (double v : vals)
    if (!std::isfinite(v)) return fail("action set parameters must be finite");
  if (x_min > x_max || y_min > y_max || yaw_min > yaw_max) return fail("action set: a min exceeds its max");
  if (x_step <= 0.0 || y_step <= 0.0 || yaw_step <= 0.0) return fail("action set: steps must be > 0");
  if (y_min <= 0.0) return fail("action set: y_min must be > 0 (the swing foot stays on its own side)");
  if (apex_levels.empty()) return fail("action set: at least one apex level");
  for (double h : apex_levels)
    if (!(h > 0.0 && h <= 0.5)) return fail("action set: apex levels must lie in (0, 0.5] m");
  if (sole_clearance < 0.0) return fail("action set: sole_clearance must be >= 0");
  return !crossing || validateCrossingParameters(*this, error);
}

bool solesClear(const Pose2D& rel, double length, double width, double clearance) {
  const double hl = 0.5 * (length + clearance), hw = 0.5 * (width + clearance);
  const Eigen::Vector2d c(rel.x, rel.y);
  const double co = std::cos(rel.yaw), si = std::sin(rel.yaw);
  const Eigen::Vector2d axes[4] = {{1, 0}, {0, 1}, {co, si}, {-si, co}};
  for (const auto& a : axes) {
    // Projection radius of a rectangle on axis a: hl |a·u| + hw |a·v|.
    const double r_support = hl * std::abs(a.x()) + hw * std::abs(a.y());
    const double r_swing = hl * std::abs(a.dot(axes[2])) + hw * std::abs(a.dot(axes[3]));
    if (std::abs(a.dot(c)) > r_support + r_swing) return true;
  }
  return false;
}

ActionSet ActionSet::enumerate(const RobotConfig& config, const ActionSetParameters& params) {
  std::vector<Pose2D> poses;
  for (double x : gridValues(params.x_min, params.x_max, params.x_step))
    for (double y : gridValues(params.y_min, params.y_max, params.y_step))
      for (double yaw : gridValues(params.yaw_min, params.yaw_max, params.yaw_step)) {
        const Pose2D p(x, y, std::abs(yaw) < 1e-12 ? 0.0 : yaw);
        if (solesClear(p, config.sole_length, config.sole_width, params.sole_clearance)) poses.push_back(p);
      }
  std::vector<ActionKind> kinds(poses.size(), ActionKind::kRegular);
  appendCrossingPoses(config, params, &poses, &kinds);
  std::vector<std::pair<int, int>> actions;
  for (int i = 0; i < static_cast<int>(poses.size()); ++i)
    for (int h = 0; h < static_cast<int>(params.apex_levels.size()); ++h)
      if (takesApexLevel(kinds[static_cast<size_t>(i)], h, params)) actions.emplace_back(i, h);
  return fromPoses(poses, params.apex_levels, actions, kinds, params.crossingRule());
}

ActionSet ActionSet::fromPoses(const std::vector<Pose2D>& poses, const std::vector<double>& apex_levels,
                               const std::vector<std::pair<int, int>>& actions,
                               const std::vector<ActionKind>& pose_kinds, const CrossingRule& rule) {
  ActionSet s;
  s.poses_ = poses;
  s.apex_levels_ = apex_levels;
  s.pose_kinds_ = pose_kinds;
  s.pose_kinds_.resize(poses.size(), ActionKind::kRegular);
  s.rule_ = rule;
  for (const auto& a : actions) {
    FootstepAction fa;
    fa.pose_index = a.first;
    fa.apex_level = a.second;
    fa.landing = poses[static_cast<size_t>(a.first)];
    fa.apex_height = apex_levels[static_cast<size_t>(a.second)];
    fa.kind = s.pose_kinds_[static_cast<size_t>(a.first)];
    s.actions_.push_back(fa);
  }
  s.index();
  return s;
}

void ActionSet::index() {
  by_pose_.assign(poses_.size(), {});
  for (int i = 0; i < static_cast<int>(actions_.size()); ++i)
    by_pose_[static_cast<size_t>(actions_[static_cast<size_t>(i)].pose_index)].push_back(i);
}

Pose2D ActionSet::relativeLanding(Side support_side, int id) const {
  const Pose2D& p = action(id).landing;
  return support_side == Side::kRight ? p : mirror(p);
}

Footstep ActionSet::apply(const Pose2D& support, Side support_side, int id) const {
  Footstep f;
  f.side = otherSide(support_side);
  f.pose = support.compose(relativeLanding(support_side, id));
  f.apex_height = action(id).apex_height;
  return f;
}

int ActionSet::nearest(const Pose2D& rel, double apex) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(actions_.size()); ++i) {
    const FootstepAction& a = actions_[static_cast<size_t>(i)];
    if (a.kind != ActionKind::kRegular) continue;
    const double dyaw = 0.2 * wrapAngle(a.landing.yaw - rel.yaw);
    const double d =
        std::hypot(a.landing.x - rel.x, a.landing.y - rel.y) + std::abs(dyaw) + 1e-3 * std::abs(a.apex_height - apex);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

bool ActionSet::canFollow(int previous, int id) const { return crossingFollows(*this, previous, id); }

int ActionSet::standingAction(double feet_separation) const { return nearest({0.0, feet_separation, 0.0}, 0.0); }

}  // namespace replan
