#include "replan_core/gait/walking_pattern_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>

#include "replan_core/common/logger.h"
#include "replan_core/gait/interpolation.h"
#include "replan_core/gait/leg_ik.h"
#include "replan_core/gait/multibody_zmp.h"
#include "replan_core/gait/preview_control.h"
#include "replan_core/gait/support_polygon.h"
#include "replan_core/gait/swing_trajectory.h"
#include "replan_core/gait/walk_timeline.h"

namespace replan {

const char* toString(GaitStatus s) {
  switch (s) {
    case GaitStatus::kOk:
      return "ok";
    case GaitStatus::kEmptySequence:
      return "empty footstep sequence";
    case GaitStatus::kNonFinite:
      return "non-finite input";
    case GaitStatus::kUnreachableStep:
      return "unreachable step";
    case GaitStatus::kIkFailed:
      return "inverse kinematics failed";
    case GaitStatus::kJointLimits:
      return "joint limits violated";
    case GaitStatus::kBadSpliceIndex:
      return "bad splice index";
    case GaitStatus::kBadParameters:
      return "bad parameters";
  }
  return "?";
}

namespace {

constexpr double kGravity = 9.81;
// Soles closer than twice this are overlapping: the feet need a gap to pass each other.
constexpr double kSoleClearance = 0.005;
// Fixed shape of the final double support (s): the ZMP moves to the feet centre, then the CoM is blended onto
// exact rest and held. final_settle >= 0.8 s leaves the preview at least 0.3 s to settle before the blend.
constexpr double kFinalZmpShift = 0.30;
constexpr double kRestBlend = 0.20;
constexpr double kRestHold = 0.10;

const Logger& log() {
  static const Logger logger("replan.gait");
  return logger;
}

int64_t cycles(double seconds, double dt) { return static_cast<int64_t>(std::llround(seconds / dt)); }

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

// Heading halfway between two yaws, along the shorter arc.
double meanYaw(double a, double b) { return wrapAngle(a + 0.5 * wrapAngle(b - a)); }

double yawOf(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

Eigen::Isometry3d basePose(const Eigen::Vector2d& com_xy, double yaw, const Eigen::Vector2d& offset, double height) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  const Eigen::Vector2d xy = com_xy - r * offset;
  b.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.translation() = Eigen::Vector3d(xy.x(), xy.y(), height);
  return b;
}

SwingShape swingShape(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start, double apex) {
  return liftsTraversesLowers(d, stance, swing_start, apex) ? SwingShape::kLiftTraverseLower : SwingShape::kBump;
}

bool sameIsometry(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return a.matrix() == b.matrix(); }

// A stretched swing is stretched by the joint's excess speed times this: the base's own motion does not slow down
// with the swing, so the exact factor would often leave the joint a little too fast.
constexpr double kSlowdownMargin = 1.02;
// Rounds of stretching: the joint speeds fall about as the swing lengthens, so one or two rounds settle it.
constexpr int kMaxSlowdownRounds = 4;

}  // namespace

/// How fast the joints moved in each step's swing, for stretching the swings that were too fast.
struct SwingSpeeds {
  std::vector<double> ratio;  ///< per timeline step: largest joint speed / its URDF limit during the swing
  int kept_steps = 0;         ///< timeline steps before the first new one
  /// The walk failed on joint speeds alone, each violation in the swing of a new step: stretching can help.
  bool speed_only = false;
};

struct WalkingPatternGenerator::Impl {
  std::string error;
  double com_height = 0.0;
  double waist_height = 0.0;
  PreviewController preview;
  LegIk ik[2];
  LinkMasses masses;
  Vector6d standing_q[2];
  Eigen::Vector2d standing_offset = Eigen::Vector2d::Zero();  ///< whole-body CoM − base (x, y), base frame
  TimelineDurations durations;

  /// Samples of `tl`, from the CoM pass, the rest blend, then feet, waist and IK. `copy` (splice) is the first
  /// sample, taken as is; otherwise the walk starts from `initial`.
  GaitStatus synthesize(const Robot& robot, const GaitParameters& params, const WalkTimeline& tl,
                        const WalkState* initial, const LowerBodyTrajectory* current, LowerBodyTrajectory* out,
                        std::string* error, SwingSpeeds* speeds) const;
  /// Schedules and synthesizes a walk with the new steps' swings stretched by a factor each.
  using Attempt = std::function<GaitStatus(const std::vector<double>& swing_scale, LowerBodyTrajectory* out,
                                           std::string* error, SwingSpeeds* speeds)>;
  /// Runs `attempt`, and again with the swings stretched where a joint moved faster than its limit, by up to
  /// max_swing_slowdown; the checks of the result say how much.
  GaitStatus slowingSwingsDown(const GaitParameters& params, const Attempt& attempt, LowerBodyTrajectory* out,
                               std::string* error) const;
  /// Static checks of new steps from `feet` on: finite, apex in range, sides, overlap, and reach of the legs in
  /// the double support after each landing. Resolves apex 0 to the default.
  GaitStatus validateSteps(const Robot& robot, const GaitParameters& params, const Pose2D feet_in[2],
                           std::vector<Footstep>* steps, int first_index, std::string* error) const;
  /// IK of both legs for feet poses (world) with the base placed so that the whole-body CoM is at com_xy.
  bool standStill(const Pose2D feet[2], Vector6d q[2], std::string* why) const;

  struct Synthesis;
};

WalkingPatternGenerator::WalkingPatternGenerator(std::shared_ptr<const Robot> robot, const GaitParameters& params)
    : robot_(std::move(robot)), params_(params) {
  auto impl = std::make_shared<Impl>();
  impl_ = impl;
  Impl& im = *impl;
  if (!robot_) {
    im.error = "walking pattern generator: no robot";
    return;
  }
  if (!params_.validate(&im.error)) return;
  const Robot& r = *robot_;
  for (int s = 0; s < 2; ++s) {
    if (!im.ik[s].build(r.legs[s], &im.error)) return;
    im.ik[s].setAnalyticEnabled(params_.closed_form_ik);
  }
  if (!im.masses.build(r, &im.error)) return;
  im.waist_height = r.config.standing_waist_height;
  const double dt = params_.dt;
  TimelineDurations& d = im.durations;
  d.single_support = cycles(params_.single_support, dt);
  d.slow_swing_apex = params_.slow_swing_apex;
  d.double_support = cycles(params_.double_support, dt);
  d.obstacle_apex = params_.obstacle_apex;
  d.obstacle_single_support = cycles(params_.obstacle_single_support, dt);
  d.obstacle_double_support = cycles(params_.obstacle_double_support, dt);
  d.obstacle_toe_pitch = params_.obstacle_toe_pitch;
  d.initial_double_support = cycles(params_.initial_double_support, dt);
  d.final_settle = cycles(params_.final_settle, dt);
  d.initial_zmp_hold = d.initial_double_support / 2;
  d.final_zmp_shift = cycles(kFinalZmpShift, dt);
  d.rest_blend = cycles(kRestBlend, dt);
  d.rest_hold = std::max<int64_t>(2, cycles(kRestHold, dt));

  // Standing posture: feet at the config's separation, waist at its height above their centre. The CoM offset
  // from the waist follows from the posture, and the posture from where the waist is: a few fixed-point rounds.
  const double half = 0.5 * r.config.feet_separation;
  const Pose2D feet[2] = {Pose2D(0.0, half, 0.0), Pose2D(0.0, -half, 0.0)};
  for (int s = 0; s < 2; ++s) im.standing_q[s] = 0.5 * (r.legs[s].lower() + r.legs[s].upper());
  std::vector<Eigen::Vector3d> coms(im.masses.size());
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int round = 0; round < 6; ++round) {
    const Eigen::Isometry3d base = basePose(Eigen::Vector2d::Zero(), 0.0, im.standing_offset, im.waist_height);
    for (int s = 0; s < 2; ++s) {
      double res = 0.0;
      const Eigen::Isometry3d target = base.inverse() * feet[s].toIsometry();
      const bool ok = round == 0 ? im.ik[s].solveGlobal(target, &im.standing_q[s], &res)
                                 : im.ik[s].solve(target, &im.standing_q[s], &res);
      if (!ok || !r.legs[s].withinLimits(im.standing_q[s])) {
        im.error =
            fmt("walking pattern generator: no standing posture of the %s leg within its limits with the "
                "waist at %.3f m and the feet %.3f m apart (IK residual %.2g)",
                sideName(static_cast<Side>(s)), im.waist_height, r.config.feet_separation, res);
        return;
      }
    }
    im.masses.linkComs(base, im.standing_q[0], im.standing_q[1], coms.data());
    com = im.masses.centerOfMass(coms.data());
    im.standing_offset = (com - base.translation()).head<2>();
  }
  im.com_height = params_.com_height > 0.0 ? params_.com_height : com.z();
  PreviewController::Design pd;
  pd.dt = dt;
  pd.com_height = im.com_height;
  pd.gravity = kGravity;
  pd.horizon = static_cast<int>(cycles(params_.preview_horizon, dt));
  if (!im.preview.design(pd, &im.error)) return;
  log().info(
      "%s: dt %.3f s, single support %.2f s, double support %.2f s (initial %.2f, final settle %.2f), "
      "CoM height %.3f m, preview %d samples (Riccati: %d iterations), IK %s",
      r.config.name.c_str(), dt, params_.single_support, params_.double_support, params_.initial_double_support,
      params_.final_settle, im.com_height, pd.horizon, im.preview.riccatiIterations(),
      im.ik[0].analyticEnabled() ? "closed form + Newton" : "Newton");
}

const std::string& WalkingPatternGenerator::initError() const { return impl_->error; }
double WalkingPatternGenerator::comHeight() const { return impl_->com_height; }
Vector6d WalkingPatternGenerator::standingPosture(Side side) const { return impl_->standing_q[static_cast<int>(side)]; }

WalkState WalkingPatternGenerator::standingState(const Pose2D& centre) const {
  WalkState s;
  const double half = robot_ ? 0.5 * robot_->config.feet_separation : 0.0;
  s.feet[0] = centre.compose(Pose2D(0.0, half, 0.0));
  s.feet[1] = centre.compose(Pose2D(0.0, -half, 0.0));
  s.com = Eigen::Vector3d(centre.x, centre.y, impl_->com_height);
  return s;
}

bool WalkingPatternGenerator::Impl::standStill(const Pose2D feet[2], Vector6d q[2], std::string* why) const {
  const LegChain* legs[2] = {&ik[0].chain(), &ik[1].chain()};
  const double yaw = meanYaw(feet[0].yaw, feet[1].yaw);
  const Eigen::Isometry3d base = basePose(feetCentre(feet[0], feet[1]), yaw, standing_offset, waist_height);
  for (int s = 0; s < 2; ++s) {
    q[s] = standing_q[s];
    double res = 0.0;
    const Eigen::Isometry3d target = base.inverse() * feet[s].toIsometry();
    bool ok = ik[s].solve(target, &q[s], &res) && legs[s]->withinLimits(q[s]);
    if (!ok) ok = ik[s].solveGlobal(target, &q[s], &res) && legs[s]->withinLimits(q[s]);
    if (!ok) {
      if (why)
        *why = fmt("the %s leg cannot reach its sole %s (IK residual %.3g)", sideName(static_cast<Side>(s)),
                   res > ik[s].options().accept ? "at all" : "within its joint limits", res);
      return false;
    }
  }
  return true;
}

GaitStatus WalkingPatternGenerator::Impl::validateSteps(const Robot& robot, const GaitParameters& params,
                                                        const Pose2D feet_in[2], std::vector<Footstep>* steps,
                                                        int first_index, std::string* error) const {
  const double length = robot.config.sole_length, width = robot.config.sole_width;
  Pose2D feet[2] = {feet_in[0], feet_in[1]};
  for (size_t j = 0; j < steps->size(); ++j) {
    Footstep& st = (*steps)[j];
    const int index = first_index + static_cast<int>(j);
    const int side = static_cast<int>(st.side);
    const std::string name = fmt("step %d (%s foot to x %.3f, y %.3f, yaw %.3f)", index, sideName(st.side), st.pose.x,
                                 st.pose.y, st.pose.yaw);
    if (st.side != Side::kLeft && st.side != Side::kRight) {
      *error = fmt("step %d: invalid side", index);
      return GaitStatus::kBadParameters;
    }
    if (!st.pose.isFinite() || !std::isfinite(st.apex_height)) {
      *error = name + ": non-finite pose or apex height";
      return GaitStatus::kNonFinite;
    }
    if (st.apex_height == 0.0) st.apex_height = params.default_apex_height;
    if (st.apex_height < 0.0 || st.apex_height > params.max_apex_height) {
      *error = name + fmt(": apex height %.3f m outside (0, %.3f]", st.apex_height, params.max_apex_height);
      return GaitStatus::kUnreachableStep;
    }
    const Pose2D& stance = feet[1 - side];
    const Pose2D rel = stance.relative(st.pose);
    if (sideSign(st.side) * rel.y <= 0.0) {
      *error = name + fmt(": lands on the wrong side of the stance foot (lateral %.3f m), the legs would cross", rel.y);
      return GaitStatus::kUnreachableStep;
    }
    if (solesOverlap(stance, st.pose, length, width, kSoleClearance)) {
      *error = name + ": the soles would overlap (or pass closer than 1 cm)";
      return GaitStatus::kUnreachableStep;
    }
    // The swing passes the stance foot halfway; its floor projection must not cut through the stance sole.
    if (swingCutsThroughStance(stance, feet[side], st.pose, length, width)) {
      *error = name + ": the swing foot would pass through the stance foot";
      return GaitStatus::kUnreachableStep;
    }
    feet[side] = st.pose;
    Vector6d q[2];
    std::string why;
    if (!standStill(feet, q, &why)) {
      *error = name + ": beyond the reach of the legs in the double support after it: " + why;
      return GaitStatus::kUnreachableStep;
    }
  }
  return GaitStatus::kOk;
}

GaitStatus WalkingPatternGenerator::Impl::slowingSwingsDown(const GaitParameters& params, const Attempt& attempt,
                                                            LowerBodyTrajectory* out, std::string* error) const {
  std::vector<double> scale;
  const std::string error_before = *error;
  for (int round = 0;; ++round) {
    SwingSpeeds speeds;
    const GaitStatus st = attempt(scale, out, error, &speeds);
    const size_t kept = std::min(speeds.ratio.size(), static_cast<size_t>(std::max(0, speeds.kept_steps)));
    const size_t n_new = speeds.ratio.size() - kept;
    scale.resize(n_new, 1.0);
    if (st == GaitStatus::kOk) {
      *error = error_before;  // the refusals of the faster rounds are not this walk's
      for (double f : scale) {
        out->checks.max_swing_slowdown = std::max(out->checks.max_swing_slowdown, f);
        out->checks.slowed_swings += f > 1.0;
      }
      return st;
    }
    if (!speeds.speed_only || round == kMaxSlowdownRounds) return st;
    bool stretched = false;
    for (size_t j = 0; j < n_new; ++j) {
      const double r = speeds.ratio[kept + j];
      if (!(r > 1.0)) continue;
      const double want = std::min(params.max_swing_slowdown, scale[j] * r * kSlowdownMargin);
      if (want > scale[j] + 1e-9) {
        scale[j] = want;
        stretched = true;
      }
    }
    if (!stretched) {
      *error += fmt(" (with its swing slowed down by up to %.2f times, max_swing_slowdown)", params.max_swing_slowdown);
      return st;
    }
  }
}

/// The feet of one sample: the landed ones and the swing foot along its trajectory.
struct SampleFeet {
  Eigen::Isometry3d pose[2];
  double yaw[2] = {0.0, 0.0};
  SupportPhase support = SupportPhase::kDouble;
  int step_index = -1;  ///< footstep being taken (LowerBodyTrajectory layout), -1 once every step has landed
  bool in_swing = false;
  int swing_side = -1;
};

/// One synthesis of a timeline, phase by phase: the ZMP reference, the CoM by preview control, the blend onto
/// rest, the waist drop, then the whole body sample by sample (feet, IK, joint and ZMP checks).
struct WalkingPatternGenerator::Impl::Synthesis {
  Synthesis(const Impl& impl, const Robot& robot, const GaitParameters& params, const WalkTimeline& tl,
            const WalkState* initial, const LowerBodyTrajectory* current, SwingSpeeds* speeds);

  /// ZMP reference over the samples and the preview window beyond them.
  void zmpReference();
  /// CoM (x, y) by preview control from the initial state or the spliced trajectory's first sample.
  void previewCom();
  /// Onto exact rest: the preview only converges asymptotically, so the CoM is blended onto the feet centre
  /// (position, velocity and acceleration consistently) and then held.
  void blendOntoRest();
  /// Waist lowered around lift-traverse-lower steps, and the CoM height with it.
  void lowerWaist();
  /// Feet, waist, IK, whole-body CoM, multibody ZMP and checks, sample by sample.
  GaitStatus wholeBody(std::string* error);
  /// The joint-limit and joint-speed verdict once every sample is in.
  GaitStatus jointVerdict(std::string* error);

  const Impl& im;
  const Robot& robot;
  const GaitParameters& params;
  const WalkTimeline& tl;
  const WalkState* initial;
  const LowerBodyTrajectory* current;  ///< spliced trajectory, or null for a fresh walk
  SwingSpeeds* speeds;
  const double dt;
  const int64_t n;
  const double zc;
  const bool copy_first;
  LowerBodyTrajectory traj;

 private:
  /// Each step window's rise, hold and fall of the waist, combined as 1 − Π(1 − w).
  void waistWindows();
  /// A splice fades the difference to the spliced trajectory's waist height (and its rate) at k0 out.
  void fadeSpliceWaist();
  /// Lands every step whose swing has ended by cycle k.
  void landStepsUntil(int64_t k);
  /// The feet at cycle k: the landed ones, and the swing foot along its trajectory.
  SampleFeet feetAt(int64_t k);
  /// The spliced trajectory's own first sample: only what the next samples need.
  void seedFromSplicedSample(const LowerBodySample& s, Eigen::Vector3d* coms);
  /// Places the base, solves both legs and the link CoMs of sample i; wb is the whole-body CoM.
  GaitStatus solveSample(int64_t i, int64_t k, const SampleFeet& f, Eigen::Vector3d* coms, Eigen::Vector3d* wb,
                         std::string* error);
  /// Joint limits and speeds of sample i's joints against the previous sample's.
  void checkJoints(int64_t k, const SampleFeet& f, const LowerBodySample* prev);
  /// ZMP margins of sample i and, one sample behind, the multibody ZMP's.
  void checkZmp(int64_t i, const SampleFeet& f);

  const int horizon;
  const int m;  ///< massive links
  std::vector<double> ref[2];
  std::vector<double> drop, drop_rate, drop_accel;
  std::vector<Eigen::Vector3d> ring;  ///< link CoMs of the last three samples
  Pose2D landed[2];
  int cursor = 0;
  int swing_of = -1;
  SwingTrajectory swing;
  Vector6d q[2];
  Eigen::Vector2d offset;
  int poly_key = -2;
  std::vector<Eigen::Vector2d> polygon, previous_polygon;  // of samples i and, across a phase change, i - 1
  int64_t polygon_changed_at = -1;
  const LegChain* legs[2];
  double velocity_limit[2][LegChain::kNumJoints];  // URDF, rad/s; 0 = none
  std::string first_limit_error;
  bool limit_in_new_step = false;
  bool speed_outside_new_swings = false;
  int64_t prev_valid = -1;
};

WalkingPatternGenerator::Impl::Synthesis::Synthesis(const Impl& impl, const Robot& robot_in,
                                                    const GaitParameters& params_in, const WalkTimeline& tl_in,
                                                    const WalkState* initial_in, const LowerBodyTrajectory* current_in,
                                                    SwingSpeeds* speeds_in)
    : im(impl),
      robot(robot_in),
      params(params_in),
      tl(tl_in),
      initial(initial_in),
      current(current_in),
      speeds(speeds_in),
      dt(params_in.dt),
      n(tl_in.end - tl_in.begin),
      zc(impl.com_height),
      copy_first(current_in != nullptr),
      horizon(impl.preview.horizon()),
      m(impl.masses.size()),
      landed{tl_in.footsteps[0].pose, tl_in.footsteps[1].pose},
      q{impl.standing_q[0], impl.standing_q[1]},
      offset(impl.standing_offset),
      legs{&robot_in.legs[0], &robot_in.legs[1]} {
  traj.start_index = tl.begin;
  traj.dt = dt;
  traj.footsteps = tl.footsteps;
  traj.timing = tl.timing;
  traj.samples.resize(static_cast<size_t>(n));
  speeds->ratio.assign(tl.timing.size(), 0.0);
  speeds->kept_steps = tl.kept_steps;
  speeds->speed_only = false;
  GaitChecks& checks = traj.checks;
  checks.min_zmp_margin = checks.min_cart_table_zmp_margin = checks.min_multibody_zmp_margin = 1e9;
}

void WalkingPatternGenerator::Impl::Synthesis::zmpReference() {
  const int64_t total = n + horizon + 1;
  ref[0].resize(total);
  ref[1].resize(total);
  const int64_t n_copy = copy_first ? std::clamp<int64_t>(tl.zmp_copy_end - tl.begin, 0, total) : 0;
  for (int64_t i = 0; i < n_copy; ++i) {
    const int64_t k = tl.begin + i;
    const Eigen::Vector3d& z = current->contains(k) ? current->at(k).zmp : current->samples.back().zmp;
    ref[0][i] = z.x();
    ref[1][i] = z.y();
  }
  tl.zmp.fill(tl.begin + n_copy, total - n_copy, ref[0].data() + n_copy, ref[1].data() + n_copy);
}

void WalkingPatternGenerator::Impl::Synthesis::previewCom() {
  CartState x[2];
  if (copy_first) {
    const LowerBodySample& s0 = current->at(tl.begin);
    traj.samples[0] = s0;
    for (int a = 0; a < 2; ++a) x[a] = CartState(s0.com[a], s0.com_velocity[a], s0.com_acceleration[a]);
  } else {
    for (int a = 0; a < 2; ++a)
      x[a] = CartState(initial->com[a], initial->com_velocity[a], initial->com_acceleration[a]);
  }
  for (int64_t i = 0; i < n; ++i) {
    LowerBodySample& s = traj.samples[i];
    if (i > 0 || !copy_first) {
      s.com = Eigen::Vector3d(x[0][0], x[1][0], zc);
      s.com_velocity = Eigen::Vector3d(x[0][1], x[1][1], 0.0);
      s.com_acceleration = Eigen::Vector3d(x[0][2], x[1][2], 0.0);
      s.zmp = Eigen::Vector3d(ref[0][i], ref[1][i], 0.0);
    }
    if (i + 1 == n) break;
    for (int a = 0; a < 2; ++a) x[a] = im.preview.advance(x[a], im.preview.jerk(x[a], ref[a].data() + i + 1));
  }
}

void WalkingPatternGenerator::Impl::Synthesis::blendOntoRest() {
  const int64_t bb = std::max(tl.blend_begin, tl.begin + 1), rb = tl.rest_begin;
  const Eigen::Vector2d target = tl.final_centre;
  bool recorded = false;
  for (int64_t k = std::max(bb, tl.begin + (copy_first ? 1 : 0)); k < tl.end; ++k) {
    LowerBodySample& s = traj.samples[k - tl.begin];
    const Eigen::Vector2d d = s.com.head<2>() - target;
    if (k >= rb && !recorded) {
      traj.checks.rest_blend_correction = d.norm();
      recorded = true;
    }
    if (k >= rb) {
      s.com = Eigen::Vector3d(target.x(), target.y(), zc);
      s.com_velocity.setZero();
      s.com_acceleration.setZero();
      continue;
    }
    const double len = static_cast<double>(rb - bb) * dt;
    const double tau = static_cast<double>(k - bb) / static_cast<double>(rb - bb);
    const double w = quinticStep(tau), w1 = quinticStepRate(tau) / len, w2 = quinticStepAccel(tau) / (len * len);
    const Eigen::Vector2d v = s.com_velocity.head<2>(), acc = s.com_acceleration.head<2>();
    s.com.head<2>() = target + (1.0 - w) * d;
    s.com_velocity.head<2>() = (1.0 - w) * v - w1 * d;
    s.com_acceleration.head<2>() = (1.0 - w) * acc - 2.0 * w1 * v - w2 * d;
  }
}

// Each lift-traverse-lower step's window rises over the ramp before lift-off, holds during the swing and falls over
// the ramp after touch-down (quintic, so C2); overlapping windows combine as 1 − Π(1 − w). A splice fades the
// difference to the spliced trajectory's waist height (and its rate) at k0 out over the ramp. The CoM follows the
// waist down; the final rest is the standing posture.
void WalkingPatternGenerator::Impl::Synthesis::lowerWaist() {
  drop.assign(static_cast<size_t>(n), 0.0);
  drop_rate.assign(static_cast<size_t>(n), 0.0);
  drop_accel.assign(static_cast<size_t>(n), 0.0);
  if (params.obstacle_waist_drop > 0.0) {
    waistWindows();
    if (copy_first) fadeSpliceWaist();
  }
  for (int64_t i = (copy_first ? 1 : 0); i < n; ++i) {
    LowerBodySample& s = traj.samples[i];
    s.com.z() = zc - drop[i];
    s.com_velocity.z() = -drop_rate[i];
    s.com_acceleration.z() = -drop_accel[i];
  }
}

void WalkingPatternGenerator::Impl::Synthesis::waistWindows() {
  const double ramp = static_cast<double>(cycles(params.obstacle_waist_ramp, dt)) * dt;
  const double depth = params.obstacle_waist_drop;
  for (int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(tl.begin + i) * dt;
    double p = 1.0, p1 = 0.0, p2 = 0.0;  // Π(1 − w_j) and its first two time derivatives
    for (int j = 0; j < tl.numSteps(); ++j) {
      // Only a lift-traverse-lower step needs the reach; a trailing foot far behind (the bump) would run its
      // ankle pitch into the limit with the knees bent further.
      if (!lowersWaist(im.durations, tl.support[j], tl.swing_start[j], tl.footsteps[j + 2].apex_height)) continue;
      const double sb = static_cast<double>(tl.timing[j].swing_begin) * dt;
      const double se = static_cast<double>(tl.timing[j].swing_end) * dt;
      double w = 1.0, w1 = 0.0, w2 = 0.0;
      if (t < sb) {
        const double u = (t - (sb - ramp)) / ramp;
        w = quinticStep(u), w1 = quinticStepRate(u) / ramp, w2 = quinticStepAccel(u) / (ramp * ramp);
      } else if (t > se) {
        const double u = (se + ramp - t) / ramp;
        w = quinticStep(u), w1 = -quinticStepRate(u) / ramp, w2 = quinticStepAccel(u) / (ramp * ramp);
      }
      const double q = 1.0 - w;
      const double np = p * q, np1 = p1 * q - p * w1, np2 = p2 * q - 2.0 * p1 * w1 - p * w2;
      p = np, p1 = np1, p2 = np2;
    }
    drop[i] = depth * (1.0 - p);
    drop_rate[i] = -depth * p1;
    drop_accel[i] = -depth * p2;
  }
}

void WalkingPatternGenerator::Impl::Synthesis::fadeSpliceWaist() {
  // Continuity at k0 with whatever the spliced trajectory's waist was doing.
  const double ramp = static_cast<double>(cycles(params.obstacle_waist_ramp, dt)) * dt;
  const int64_t k0 = tl.begin;
  const int64_t kp = current->contains(k0 - 1) ? k0 - 1 : k0, kn = current->contains(k0 + 1) ? k0 + 1 : k0;
  const double e0 = (im.waist_height - current->at(k0).base.translation().z()) - drop[0];
  double e1 = 0.0;
  if (kn > kp) {
    const double dz = current->at(kn).base.translation().z() - current->at(kp).base.translation().z();
    e1 = -dz / (static_cast<double>(kn - kp) * dt) - drop_rate[0];
  }
  for (int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (t >= ramp) break;
    const double u = t / ramp;
    const double f = 1.0 - quinticStep(u), f1 = -quinticStepRate(u) / ramp;
    const double f2 = -quinticStepAccel(u) / (ramp * ramp);
    const double g = e0 + e1 * t;
    drop[i] += g * f;
    drop_rate[i] += e1 * f + g * f1;
    drop_accel[i] += 2.0 * e1 * f1 + g * f2;
  }
}

void WalkingPatternGenerator::Impl::Synthesis::landStepsUntil(int64_t k) {
  while (cursor < tl.numSteps() && k >= tl.timing[cursor].swing_end) {
    const Footstep& f = tl.footsteps[cursor + 2];
    landed[static_cast<int>(f.side)] = f.pose;
    ++cursor;
  }
}

SampleFeet WalkingPatternGenerator::Impl::Synthesis::feetAt(int64_t k) {
  SampleFeet f;
  for (int a = 0; a < 2; ++a) {
    f.pose[a] = landed[a].toIsometry();
    f.yaw[a] = landed[a].yaw;
  }
  if (cursor >= tl.numSteps()) return f;
  f.step_index = cursor + 2;
  const StepTiming& t = tl.timing[cursor];
  if (k < t.swing_begin) return f;
  const Footstep& step = tl.footsteps[cursor + 2];
  if (swing_of != cursor) {
    const Pose2D& stance = tl.support[cursor];
    const Pose2D& start = tl.swing_start[cursor];
    swing = SwingTrajectory(start, step.pose, step.apex_height, static_cast<double>(t.swing_end - t.swing_begin) * dt,
                            swingShape(im.durations, stance, start, step.apex_height),
                            toePitch(im.durations, stance, start, step.apex_height), 0.5 * robot.config.sole_length);
    swing_of = cursor;
  }
  f.swing_side = static_cast<int>(step.side);
  f.pose[f.swing_side] = swing.pose(static_cast<double>(k - t.swing_begin) * dt);
  f.yaw[f.swing_side] = yawOf(f.pose[f.swing_side]);
  f.support = step.side == Side::kLeft ? SupportPhase::kRight : SupportPhase::kLeft;
  f.in_swing = true;
  return f;
}

void WalkingPatternGenerator::Impl::Synthesis::seedFromSplicedSample(const LowerBodySample& s, Eigen::Vector3d* coms) {
  for (int a = 0; a < 2; ++a) q[a] = Eigen::Map<const Vector6d>(s.q.data() + 6 * a);
  im.masses.linkComs(s.base, q[0], q[1], coms);
  const Eigen::Vector3d wb = im.masses.centerOfMass(coms);
  offset = Eigen::Rotation2Dd(-yawOf(s.base)).toRotationMatrix() * (wb - s.base.translation()).head<2>();
}

GaitStatus WalkingPatternGenerator::Impl::Synthesis::solveSample(int64_t i, int64_t k, const SampleFeet& f,
                                                                 Eigen::Vector3d* coms, Eigen::Vector3d* wb,
                                                                 std::string* error) {
  LowerBodySample& s = traj.samples[i];
  GaitChecks& checks = traj.checks;
  const double yaw = meanYaw(f.yaw[0], f.yaw[1]);
  const LowerBodySample* prev = prev_valid >= 0 ? &traj.samples[prev_valid] : nullptr;
  const bool at_rest = k >= tl.rest_begin;
  s.base = basePose(s.com.head<2>(), yaw, offset, im.waist_height - drop[i]);
  if (prev && at_rest && sameIsometry(prev->base, s.base) && sameIsometry(prev->feet[0], f.pose[0]) &&
      sameIsometry(prev->feet[1], f.pose[1])) {
    // Held still: the same inputs give the same joints, bit for bit.
    s.q = prev->q;
    std::copy(&ring[((i - 1) % 3) * m], &ring[((i - 1) % 3) * m] + m, coms);
    *wb = im.masses.centerOfMass(coms);
    return GaitStatus::kOk;
  }
  // The first sample of a fresh walk has no previous offset: iterate the waist placement to a fixed point.
  const int rounds = (i == 0) ? 4 : 1;
  for (int round = 0; round < rounds; ++round) {
    s.base = basePose(s.com.head<2>(), yaw, offset, im.waist_height - drop[i]);
    const Eigen::Isometry3d base_inv = s.base.inverse();
    Eigen::Isometry3d link_poses[2][LegChain::kNumJoints];
    for (int a = 0; a < 2; ++a) {
      double res = 0.0;
      const bool ok = im.ik[a].solve(base_inv * f.pose[a], &q[a], &res, link_poses[a]);
      checks.max_ik_residual = std::max(checks.max_ik_residual, res);
      if (!ok) {
        *error =
            fmt("IK of the %s leg failed at cycle %lld (%s of step %d), residual %.3g: the sole is out of "
                "reach of the leg there",
                sideName(static_cast<Side>(a)), static_cast<long long>(k), f.in_swing ? "swing" : "double support",
                f.step_index - 2, res);
        // Along a new step, the step is out of reach; elsewhere (a kept step, the settle) the IK failed.
        return f.step_index - 2 >= tl.kept_steps ? GaitStatus::kUnreachableStep : GaitStatus::kIkFailed;
      }
    }
    im.masses.linkComs(s.base, link_poses[0], link_poses[1], coms);
    *wb = im.masses.centerOfMass(coms);
    // Lagging by one sample (5 ms) keeps one IK per leg and sample; the error is the offset's change per cycle.
    if (!at_rest) offset = Eigen::Rotation2Dd(-yaw).toRotationMatrix() * (*wb - s.base.translation()).head<2>();
  }
  for (int a = 0; a < 2; ++a) std::copy(q[a].data(), q[a].data() + 6, s.q.data() + 6 * a);
  checkJoints(k, f, prev);
  return GaitStatus::kOk;
}

void WalkingPatternGenerator::Impl::Synthesis::checkJoints(int64_t k, const SampleFeet& f,
                                                           const LowerBodySample* prev) {
  GaitChecks& checks = traj.checks;
  const char* phase = f.in_swing ? "swing" : "double support";
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < LegChain::kNumJoints; ++j) {
      if (q[a][j] < legs[a]->lower()[j] || q[a][j] > legs[a]->upper()[j]) {
        ++checks.joint_limit_violations;
        if (first_limit_error.empty()) {
          limit_in_new_step = f.step_index - 2 >= tl.kept_steps;
          first_limit_error = fmt("joint '%s' = %.4f rad outside [%.4f, %.4f] at cycle %lld (%s of step %d)",
                                  legs[a]->jointNames()[j].c_str(), q[a][j], legs[a]->lower()[j], legs[a]->upper()[j],
                                  static_cast<long long>(k), phase, f.step_index - 2);
        }
      }
      if (!prev || velocity_limit[a][j] <= 0.0) continue;
      const double ratio = std::abs(q[a][j] - prev->q[6 * a + j]) / (dt * velocity_limit[a][j]);
      checks.max_joint_speed_ratio = std::max(checks.max_joint_speed_ratio, ratio);
      if (f.in_swing) speeds->ratio[cursor] = std::max(speeds->ratio[cursor], ratio);
      if (ratio <= 1.0) continue;
      ++checks.joint_velocity_violations;
      if (!f.in_swing || cursor < tl.kept_steps) speed_outside_new_swings = true;
      if (first_limit_error.empty()) {
        limit_in_new_step = f.step_index - 2 >= tl.kept_steps;
        first_limit_error = fmt("joint '%s' moves at %.2f rad/s, above its %.2f rad/s, at cycle %lld (%s of step %d)",
                                legs[a]->jointNames()[j].c_str(), ratio * velocity_limit[a][j], velocity_limit[a][j],
                                static_cast<long long>(k), phase, f.step_index - 2);
      }
    }
  }
}

void WalkingPatternGenerator::Impl::Synthesis::checkZmp(int64_t i, const SampleFeet& f) {
  GaitChecks& checks = traj.checks;
  const LowerBodySample& s = traj.samples[i];
  const double zc_g = zc / kGravity;
  // Support polygon of this phase: the stance sole, or the hull of both.
  const int key = f.in_swing ? 2 * cursor + 1 : 2 * cursor;
  if (key != poly_key) {
    const double l = robot.config.sole_length, w = robot.config.sole_width;
    previous_polygon.swap(polygon);
    polygon_changed_at = i;
    polygon = f.in_swing ? supportPolygon(landed[1 - f.swing_side], l, w) : supportPolygon(landed[0], landed[1], l, w);
    poly_key = key;
  }
  checks.min_zmp_margin = std::min(checks.min_zmp_margin, polygonMargin(polygon, s.zmp.head<2>()));
  const Eigen::Vector2d cart = s.com.head<2>() - zc_g * s.com_acceleration.head<2>();
  checks.min_cart_table_zmp_margin = std::min(checks.min_cart_table_zmp_margin, polygonMargin(polygon, cart));
  if (i < 2) return;
  const int64_t c = i - 1;
  const Eigen::Vector2d mb = multibodyZmp(im.masses.masses(), &ring[((c - 1) % 3) * m], &ring[(c % 3) * m],
                                          &ring[((c + 1) % 3) * m], dt, kGravity);
  const LowerBodySample& sc = traj.samples[c];
  const Eigen::Vector2d ct = sc.com.head<2>() - zc_g * sc.com_acceleration.head<2>();
  checks.max_multibody_zmp_deviation = std::max(checks.max_multibody_zmp_deviation, (mb - ct).norm());
  const std::vector<Eigen::Vector2d>& poly_c = polygon_changed_at == i ? previous_polygon : polygon;
  checks.min_multibody_zmp_margin = std::min(checks.min_multibody_zmp_margin, polygonMargin(poly_c, mb));
}

GaitStatus WalkingPatternGenerator::Impl::Synthesis::wholeBody(std::string* error) {
  ring.resize(3 * static_cast<size_t>(m));
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < LegChain::kNumJoints; ++j)
      velocity_limit[a][j] = robot.model.joints()[robot.model.jointIndex(legs[a]->jointNames()[j])].velocity;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t k = tl.begin + i;
    landStepsUntil(k);
    const SampleFeet f = feetAt(k);
    LowerBodySample& s = traj.samples[i];
    Eigen::Vector3d* coms = &ring[(i % 3) * m];
    if (copy_first && i == 0) {
      seedFromSplicedSample(s, coms);
      prev_valid = i;
      continue;
    }
    s.feet[0] = f.pose[0];
    s.feet[1] = f.pose[1];
    s.support = f.support;
    s.step_index = f.step_index;
    Eigen::Vector3d wb;
    const GaitStatus status = solveSample(i, k, f, coms, &wb, error);
    if (status != GaitStatus::kOk) return status;
    traj.checks.max_com_tracking_error = std::max(traj.checks.max_com_tracking_error, (wb - s.com).head<2>().norm());
    prev_valid = i;
    checkZmp(i, f);
  }
  return GaitStatus::kOk;
}

GaitStatus WalkingPatternGenerator::Impl::Synthesis::jointVerdict(std::string* error) {
  const GaitChecks& checks = traj.checks;
  if (checks.joint_limit_violations == 0 && checks.joint_velocity_violations == 0) return GaitStatus::kOk;
  *error = fmt("%d joint-limit and %d joint-velocity violations; the first: ", checks.joint_limit_violations,
               checks.joint_velocity_violations) +
           first_limit_error;
  speeds->speed_only = checks.joint_limit_violations == 0 && !speed_outside_new_swings;
  return limit_in_new_step ? GaitStatus::kUnreachableStep : GaitStatus::kJointLimits;
}

GaitStatus WalkingPatternGenerator::Impl::synthesize(const Robot& robot, const GaitParameters& params,
                                                     const WalkTimeline& tl, const WalkState* initial,
                                                     const LowerBodyTrajectory* current, LowerBodyTrajectory* out,
                                                     std::string* error, SwingSpeeds* speeds) const {
  if (tl.end - tl.begin < 1) {
    *error = "internal: empty timeline";
    return GaitStatus::kBadParameters;
  }
  Synthesis pass(*this, robot, params, tl, initial, current, speeds);
  pass.zmpReference();
  pass.previewCom();
  pass.blendOntoRest();
  pass.lowerWaist();
  GaitStatus status = pass.wholeBody(error);
  if (status == GaitStatus::kOk) status = pass.jointVerdict(error);
  if (status != GaitStatus::kOk) {
    out->checks = pass.traj.checks;
    out->samples.clear();
    return status;
  }
  *out = std::move(pass.traj);
  return GaitStatus::kOk;
}

GaitStatus WalkingPatternGenerator::generate(const WalkState& initial, const std::vector<Footstep>& steps_in,
                                             int64_t start_index, LowerBodyTrajectory* out, std::string* error) const {
  std::string local;
  if (!error) error = &local;
  LowerBodyTrajectory empty;
  *out = empty;
  const Impl& im = *impl_;
  if (!im.error.empty()) {
    *error = im.error;
    return GaitStatus::kBadParameters;
  }
  if (steps_in.empty()) {
    *error = "no footstep to walk: the sequence is empty";
    return GaitStatus::kEmptySequence;
  }
  if (!initial.feet[0].isFinite() || !initial.feet[1].isFinite() || !initial.com.allFinite() ||
      !initial.com_velocity.allFinite() || !initial.com_acceleration.allFinite()) {
    *error = "the initial state has a non-finite foot pose or CoM state";
    return GaitStatus::kNonFinite;
  }
  if (std::abs(initial.com.z() - im.com_height) > 0.02) {
    *error = fmt("the initial CoM height %.3f m is not the cart-table height %.3f m", initial.com.z(), im.com_height);
    return GaitStatus::kBadParameters;
  }
  const Robot& robot = *robot_;
  if (solesOverlap(initial.feet[0], initial.feet[1], robot.config.sole_length, robot.config.sole_width, 0.0)) {
    *error = "the initial feet overlap";
    return GaitStatus::kUnreachableStep;
  }
  std::vector<Footstep> steps = steps_in;
  const GaitStatus valid = im.validateSteps(robot, params_, initial.feet, &steps, 0, error);
  if (valid != GaitStatus::kOk) return valid;
  const Eigen::Vector2d zmp0 = initial.com.head<2>() - im.com_height / kGravity * initial.com_acceleration.head<2>();
  return im.slowingSwingsDown(
      params_,
      [&](const std::vector<double>& scale, LowerBodyTrajectory* o, std::string* e, SwingSpeeds* speeds) {
        WalkTimeline tl;
        scheduleWalk(initial.feet, zmp0, steps, start_index, im.durations, scale, &tl);
        return im.synthesize(robot, params_, tl, &initial, nullptr, o, e, speeds);
      },
      out, error);
}

GaitStatus WalkingPatternGenerator::splice(const LowerBodyTrajectory& current, int64_t k0,
                                           const std::vector<Footstep>& new_steps_in, LowerBodyTrajectory* out,
                                           std::string* error) const {
  std::string local;
  if (!error) error = &local;
  const Impl& im = *impl_;
  LowerBodyTrajectory result;
  // Everything goes to `result`, so that `out` may alias `current`.
  auto run = [&]() -> GaitStatus {
    if (!im.error.empty()) {
      *error = im.error;
      return GaitStatus::kBadParameters;
    }
    if (std::abs(current.dt - params_.dt) > 1e-12) {
      *error = fmt("splice: the trajectory's dt %.4f s is not the generator's %.4f s", current.dt, params_.dt);
      return GaitStatus::kBadParameters;
    }
    std::vector<Footstep> new_steps = new_steps_in;
    for (size_t j = 0; j < new_steps.size(); ++j) {
      if (!new_steps[j].pose.isFinite() || !std::isfinite(new_steps[j].apex_height)) {
        *error = fmt("splice: new step %zu has a non-finite pose or apex height", j);
        return GaitStatus::kNonFinite;
      }
    }
    WalkTimeline probe;
    if (!scheduleSplice(current, k0, {}, im.durations, robot_->config.feet_separation, params_.default_apex_height, {},
                        &probe, error))
      return GaitStatus::kBadSpliceIndex;
    const GaitStatus valid =
        im.validateSteps(*robot_, params_, probe.feet_before_new, &new_steps, probe.kept_steps, error);
    if (valid != GaitStatus::kOk) return valid;
    if (new_steps.empty() && probe.closing_step) {
      std::vector<Footstep> closing(probe.footsteps.begin() + 2 + probe.kept_steps, probe.footsteps.end());
      const GaitStatus ok =
          im.validateSteps(*robot_, params_, probe.feet_before_new, &closing, probe.kept_steps, error);
      if (ok != GaitStatus::kOk) {
        *error = "splice: the closing step that brings the feet together fails: " + *error;
        return ok;
      }
    }
    return im.slowingSwingsDown(
        params_,
        [&](const std::vector<double>& scale, LowerBodyTrajectory* o, std::string* e, SwingSpeeds* speeds) {
          WalkTimeline tl;
          if (!scheduleSplice(current, k0, new_steps, im.durations, robot_->config.feet_separation,
                              params_.default_apex_height, scale, &tl, e))
            return GaitStatus::kBadSpliceIndex;
          return im.synthesize(*robot_, params_, tl, nullptr, &current, o, e, speeds);
        },
        &result, error);
  };
  const GaitStatus status = run();
  if (status == GaitStatus::kOk || out != &current) *out = std::move(result);
  return status;
}

GaitStatus WalkingPatternGenerator::checkStep(Side swing, const Pose2D& swing_start_in_stance,
                                              const Pose2D& landing_in_stance, double apex_height,
                                              std::string* error) const {
  WalkState s;
  s.feet[static_cast<int>(otherSide(swing))] = Pose2D(0.0, 0.0, 0.0);
  s.feet[static_cast<int>(swing)] = swing_start_in_stance;
  const Eigen::Vector2d c = feetCentre(s.feet[0], s.feet[1]);
  s.com = Eigen::Vector3d(c.x(), c.y(), impl_->com_height);
  LowerBodyTrajectory t;
  return generate(s, {Footstep{swing, landing_in_stance, apex_height}}, 0, &t, error);
}

GaitStatus WalkingPatternGenerator::checkStep(Side swing, const Pose2D& landing_in_stance, double apex_height,
                                              std::string* error) const {
  const double sep = robot_ ? robot_->config.feet_separation : 0.0;
  return checkStep(swing, Pose2D(0.0, sideSign(swing) * sep, 0.0), landing_in_stance, apex_height, error);
}

bool WalkingPatternGenerator::isStepReachable(Side swing, const Pose2D& landing_in_stance, double apex_height) const {
  return checkStep(swing, landing_in_stance, apex_height, nullptr) == GaitStatus::kOk;
}

std::shared_ptr<const WalkingPatternGenerator> loadWalkingPatternGenerator(const std::string& robot_name,
                                                                           std::string* error) {
  std::shared_ptr<const Robot> robot = loadRobotShared(robot_name, error);
  if (!robot) return nullptr;
  GaitParameters params;
  if (!GaitParameters::forRobot(*robot, &params, error)) return nullptr;
  auto generator = std::make_shared<const WalkingPatternGenerator>(robot, params);
  if (!generator->initError().empty()) {
    if (error) *error = generator->initError();
    return nullptr;
  }
  return generator;
}

}  // namespace replan
