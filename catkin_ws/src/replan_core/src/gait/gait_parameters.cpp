#include "replan_core/gait/gait_parameters.h"

#include <cmath>
#include <memory>
#include <sstream>

#include "replan_core/action_set/action_set.h"
#include "replan_core/common/logger.h"
#include "replan_core/gait/multibody_zmp.h"
#include "replan_core/gait/walking_pattern_generator.h"

namespace replan {
namespace {

const Logger& log() {
  static const Logger logger("replan.gait");
  return logger;
}

struct Field {
  const char* name;
  double GaitParameters::*member;
  double lo, hi;
  bool zero_allowed;  ///< 0 means "derive" (com_height)
  bool cycles;        ///< a phase's duration (s): a whole number of dt cycles
};

const Field kFields[] = {
    {"dt", &GaitParameters::dt, 0.001, 0.05, false, false},
    {"single_support", &GaitParameters::single_support, 0.2, 5.0, false, true},
    {"double_support", &GaitParameters::double_support, 0.01, 5.0, false, true},
    {"initial_double_support", &GaitParameters::initial_double_support, 0.1, 10.0, false, true},
    {"final_settle", &GaitParameters::final_settle, 0.8, 10.0, false, true},
    {"preview_horizon", &GaitParameters::preview_horizon, 1.6, 5.0, false, true},
    {"com_height", &GaitParameters::com_height, 0.05, 3.0, true, false},
    {"default_apex_height", &GaitParameters::default_apex_height, 0.005, 1.0, false, false},
    {"max_apex_height", &GaitParameters::max_apex_height, 0.01, 1.0, false, false},
    {"slow_swing_apex", &GaitParameters::slow_swing_apex, 0.01, 1.0, true, false},
    {"obstacle_apex", &GaitParameters::obstacle_apex, 0.01, 1.0, true, false},
    {"obstacle_single_support", &GaitParameters::obstacle_single_support, 0.2, 5.0, false, true},
    {"obstacle_double_support", &GaitParameters::obstacle_double_support, 0.01, 5.0, false, true},
    {"obstacle_waist_drop", &GaitParameters::obstacle_waist_drop, 0.0, 0.3, true, false},
    {"obstacle_waist_ramp", &GaitParameters::obstacle_waist_ramp, 0.1, 5.0, false, true},
    {"obstacle_toe_pitch", &GaitParameters::obstacle_toe_pitch, 0.0, 1.0, true, false},
    {"max_swing_slowdown", &GaitParameters::max_swing_slowdown, 1.0, 3.0, false, false},
    {"max_stance_effort", &GaitParameters::max_stance_effort, 0.05, 1.0, true, false},
    {"max_effort_slowdown", &GaitParameters::max_effort_slowdown, 1.0, 4.0, false, false},
};

constexpr int kNominalSteps = 6;             ///< forward steps of the nominal walk, then one closing beside
constexpr double kSlowdownTolerance = 0.05;  ///< the stretch factor is searched to this

// The stance-leg effort peak of the nominal walk at timing `p`.
bool nominalEffort(const Robot& robot, const GaitParameters& p, const LinkMasses& masses, StanceEffortPeak* peak,
                   std::string* error) {
  // Non-owning: the generator lives only in this call, the robot outlives it.
  const WalkingPatternGenerator gen(std::shared_ptr<const Robot>(&robot, [](const Robot*) {}), p);
  const double step = ActionSetParameters::forRobot(robot.config).x_max;
  std::vector<Footstep> steps;
  Pose2D centre;
  for (int i = 0; i <= kNominalSteps; ++i) {
    Footstep f;
    f.side = i % 2 ? Side::kRight : Side::kLeft;
    centre = centre.compose(Pose2D(i < kNominalSteps ? step : 0.0, 0.0, 0.0));
    f.pose = centre.compose(Pose2D(0.0, sideSign(f.side) * 0.5 * robot.config.feet_separation, 0.0));
    f.apex_height = p.default_apex_height;
    steps.push_back(f);
  }
  LowerBodyTrajectory walk;
  if (gen.generate(gen.standingState(Pose2D()), steps, 0, &walk, error) != GaitStatus::kOk) return false;
  *peak = stanceEffortPeak(masses, robot, walk);
  return true;
}

// `base` with single and double support stretched by `factor`, in whole cycles.
GaitParameters stretched(const GaitParameters& base, double factor) {
  GaitParameters p = base;
  p.single_support = std::round(base.single_support * factor / base.dt) * base.dt;
  p.double_support = std::round(base.double_support * factor / base.dt) * base.dt;
  return p;
}

// Stretches the timing of `p` for max_stance_effort: the least factor (to kSlowdownTolerance) whose nominal walk
// stays within it, by bisection (the planned torques fall as the accelerations do, with the square of the factor).
bool stretchForEffort(const Robot& robot, GaitParameters* p, std::string* error) {
  if (p->max_stance_effort == 0.0) return true;
  LinkMasses masses;
  if (!masses.build(robot, error)) return false;
  StanceEffortPeak at_one, peak;
  if (!nominalEffort(robot, *p, masses, &at_one, error)) return false;
  if (at_one.ratio <= p->max_stance_effort) return true;
  double lo = 1.0, hi = p->max_effort_slowdown;
  if (!nominalEffort(robot, stretched(*p, hi), masses, &peak, error)) return false;
  if (peak.ratio > p->max_stance_effort) {
    log().warn(
        "%s: a nominal walk plans stance-leg torques at %.2f of the URDF effort limit even %.2f times slower "
        "(gait max_stance_effort %.2f): the timing is stretched that much",
        robot.config.name.c_str(), peak.ratio, hi, p->max_stance_effort);
    lo = hi;
  }
  while (hi - lo > kSlowdownTolerance) {
    const double mid = 0.5 * (lo + hi);
    StanceEffortPeak at_mid;
    if (!nominalEffort(robot, stretched(*p, mid), masses, &at_mid, error)) return false;
    if (at_mid.ratio <= p->max_stance_effort) {
      hi = mid;
      peak = at_mid;
    } else {
      lo = mid;
    }
  }
  const GaitParameters s = stretched(*p, hi);
  log().info(
      "%s: single support %.3f -> %.3f s, double support %.3f -> %.3f s: a nominal walk's stance-leg '%s' "
      "plans %.2f of its URDF effort limit, %.2f after (gait max_stance_effort %.2f)",
      robot.config.name.c_str(), p->single_support, s.single_support, p->double_support, s.double_support,
      robot.legs[at_one.side].jointNames()[at_one.joint].c_str(), at_one.ratio, peak.ratio, p->max_stance_effort);
  *p = s;
  return true;
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool GaitParameters::validate(std::string* error) const {
  for (const Field& f : kFields) {
    const double v = this->*f.member;
    if (f.zero_allowed && v == 0.0) continue;
    if (!std::isfinite(v) || v < f.lo || v > f.hi) {
      if (error)
        *error = std::string("gait parameter '") + f.name + "' = " + str(v) + " outside [" + str(f.lo) + ", " +
                 str(f.hi) + "]" + (f.zero_allowed ? " (or 0)" : "");
      return false;
    }
  }
  // Phases are whole numbers of cycles: a duration that is not one would silently be rounded.
  for (const Field& f : kFields) {
    if (!f.cycles) continue;
    const double cycles = (this->*f.member) / dt;
    if (std::abs(cycles - std::round(cycles)) > 1e-6) {
      if (error)
        *error = std::string("gait parameter '") + f.name + "' = " + str(this->*f.member) +
                 " s is not a whole number of dt = " + str(dt) + " s cycles";
      return false;
    }
  }
  if (default_apex_height > max_apex_height) {
    if (error) *error = "gait parameter 'default_apex_height' exceeds 'max_apex_height'";
    return false;
  }
  return true;
}

bool GaitParameters::forRobot(const Robot& robot, GaitParameters* out, std::string* error) {
  GaitParameters p;
  for (const auto& kv : robot.config.gait) {
    bool known = false;
    for (const Field& f : kFields) {
      if (kv.first == f.name) {
        p.*f.member = kv.second;
        known = true;
      }
    }
    if (!known) {
      if (error) *error = robot.config.source_path + ": gait: unknown parameter '" + kv.first + "'";
      return false;
    }
  }
  if (!p.validate(error) || !stretchForEffort(robot, &p, error)) {
    if (error) *error = robot.config.source_path + ": " + *error;
    return false;
  }
  *out = p;
  return true;
}

}  // namespace replan
