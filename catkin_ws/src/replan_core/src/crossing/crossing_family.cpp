#include "replan_core/crossing/crossing_family.h"

#include <algorithm>
#include <cmath>

namespace replan {

bool CrossingRule::contains(const Pose2D& p) const {
  return p.x >= from_x_min - 1e-9 && p.x <= from_x_max + 1e-9 && p.y >= y_min - 1e-9 && p.y <= y_max + 1e-9 &&
         std::abs(p.yaw) <= yaw_max + 1e-9;
}

void appendCrossingPoses(const RobotConfig& config, const ActionSetParameters& params, std::vector<Pose2D>* poses,
                         std::vector<ActionKind>* kinds) {
  if (!params.crossing) return;
  for (ActionKind kind : {ActionKind::kCrossingLead, ActionKind::kCrossingTrail}) {
    const bool lead = kind == ActionKind::kCrossingLead;
    for (double x : gridValues(lead ? params.cross_x_min : params.trail_x_min,
                               lead ? params.cross_x_max : params.trail_x_max, params.cross_x_step))
      for (double y : gridValues(params.cross_y_min, params.cross_y_max, params.cross_y_step))
        for (double yaw : gridValues(-params.cross_yaw_max, params.cross_yaw_max, params.cross_yaw_step)) {
          const Pose2D p(x, y, std::abs(yaw) < 1e-12 ? 0.0 : yaw);
          if (!solesClear(p, config.sole_length, config.sole_width, params.sole_clearance)) continue;
          poses->push_back(p);
          kinds->push_back(kind);
        }
  }
  // Preps: parallel beside the support foot, at every crossing width.
  for (double x : gridValues(0.0, params.prep_x_max, params.prep_x_step))
    for (double y : gridValues(params.cross_y_min, params.cross_y_max, params.cross_y_step)) {
      const Pose2D p(x, y, 0.0);
      if (!solesClear(p, config.sole_length, config.sole_width, params.sole_clearance)) continue;
      poses->push_back(p);
      kinds->push_back(ActionKind::kCrossingPrep);
    }
}

bool takesApexLevel(ActionKind kind, int level, const ActionSetParameters& params) {
  if (kind == ActionKind::kRegular) return true;
  if (kind == ActionKind::kCrossingPrep) return level == 0;
  return params.apex_levels[static_cast<size_t>(level)] >= params.cross_apex_min - 1e-9;
}

bool crossingFollows(const ActionSet& set, int previous, int id) {
  const ActionKind k = set.action(id).kind, pk = set.action(previous).kind;
  const CrossingRule& rule = set.crossingRule();
  if (pk == ActionKind::kCrossingPrep) return k == ActionKind::kCrossingLead;
  if (pk == ActionKind::kCrossingLead) return k == ActionKind::kCrossingTrail;
  if (pk == ActionKind::kCrossingTrail)
    return k == ActionKind::kRegular && set.action(id).landing.x >= rule.after_trail_x_min - 1e-9;
  // A lead or trail only after its own predecessor (above).
  if (k == ActionKind::kCrossingLead || k == ActionKind::kCrossingTrail) return false;
  if (k == ActionKind::kCrossingPrep) return pk == ActionKind::kRegular && rule.contains(set.action(previous).landing);
  return true;
}

CrossingRule crossingRuleOf(const ActionSetParameters& p) {
  CrossingRule r;
  if (!p.crossing) return r;  // contains() nothing but the exact origin, and no lead action exists
  r.from_x_min = p.approach_x_min;
  r.from_x_max = p.x_max;
  r.y_min = p.cross_y_min;
  r.y_max = p.cross_y_max;
  r.yaw_max = p.approach_yaw_max;
  r.after_trail_x_min = p.after_trail_x_min;
  return r;
}

void scaleCrossingParameters(double k, double sole_length, ActionSetParameters* p) {
  for (double* v : {&p->cross_x_step, &p->trail_x_min, &p->trail_x_max, &p->cross_y_min, &p->cross_y_max,
                    &p->cross_y_step, &p->approach_x_min, &p->after_trail_x_min, &p->prep_x_max, &p->prep_x_step})
    *v *= k;
  // What passes a bar is the gap a lead leaves between the soles (the lead less a sole length), and the bar is the
  // same for every robot: the lead lands that gap plus the robot's own sole length ahead. Scaling the lead instead
  // left JVRC-1 (0.25 m soles, feet 0.16 m apart) 7.8 cm, less than a 5 cm bar's map cells. A lead the legs cannot
  // walk is dropped by the gait's checks. hrp2c's shift is 0: its set is unchanged to the bit.
  const double lead_shift = sole_length > 0.0 ? sole_length - ActionSetParameters::kReferenceSoleLength : 0.0;
  p->cross_x_min += lead_shift;
  p->cross_x_max += lead_shift;
  p->cross_apex_min *= std::min(1.0, k);
}

bool validateCrossingParameters(const ActionSetParameters& p, std::string* error) {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  const double cross[] = {p.cross_x_min,       p.cross_x_max,    p.cross_x_step,   p.trail_x_min,
                          p.trail_x_max,       p.cross_y_min,    p.cross_y_max,    p.cross_y_step,
                          p.cross_yaw_max,     p.cross_yaw_step, p.approach_x_min, p.approach_yaw_max,
                          p.after_trail_x_min, p.prep_x_max,     p.prep_x_step,    p.cross_apex_min};
  for (double v : cross)
    if (!std::isfinite(v)) return fail("action set: crossing parameters must be finite");
  if (p.cross_x_min > p.cross_x_max || p.trail_x_min > p.trail_x_max || p.cross_y_min > p.cross_y_max)
    return fail("action set: a crossing min exceeds its max");
  if (p.cross_x_step <= 0.0 || p.cross_y_step <= 0.0 || p.cross_yaw_step <= 0.0 || p.cross_yaw_max < 0.0)
    return fail("action set: crossing steps must be > 0 and cross_yaw_max >= 0");
  if (p.cross_x_min <= p.x_max) return fail("action set: cross_x_min must lie beyond x_max (longer than the grid)");
  if (p.cross_y_min <= 0.0 || p.approach_yaw_max < 0.0)
    return fail("action set: cross_y_min > 0, approach_yaw_max >= 0");
  if (!(p.approach_x_min > 0.0 && p.approach_x_min <= p.x_max)) return fail("action set: approach_x_min in (0, x_max]");
  if (!(p.prep_x_max >= 0.0 && p.prep_x_step > 0.0)) return fail("action set: prep_x_max >= 0 and prep_x_step > 0");
  if (!(p.after_trail_x_min >= p.x_min && p.after_trail_x_min <= p.x_max))
    return fail("action set: after_trail_x_min in [x_min, x_max]");
  bool high = false;
  for (double h : p.apex_levels) high = high || h >= p.cross_apex_min;
  if (!high) return fail("action set: no apex level reaches cross_apex_min");
  return true;
}

}  // namespace replan
