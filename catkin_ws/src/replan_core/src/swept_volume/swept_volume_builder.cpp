#include "replan_core/swept_volume/swept_volume_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "replan_core/common/logger.h"
#include "replan_core/crossing/crossing_contexts.h"
#include "replan_core/swept_volume/volume_contexts.h"

namespace replan {

namespace {

const Logger kLog("replan.swept_volume");

/// Longest window of a crossing action's volumes, in phase (a half-step spans 1): at least 10 pieces per half.
constexpr double kCrossingWindowPhase = 0.1;

// ---- content hash (FNV-1a 64) ----
struct Hasher {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  void number(double v) { bytes(&v, sizeof(v)); }
  void text(const std::string& s) {
    number(static_cast<double>(s.size()));
    bytes(s.data(), s.size());
  }
  void file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    text(path.empty() ? std::string() : ss.str());
  }
};

// ---- accumulation of one half-step volume over the context walks ----
struct PieceAccum {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< box axes in the support frame
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  double max_step = 0.0;  ///< largest travel of a point between two fine samples in this window
  /// The window, as a phase of the half-step (HalfSamples::phases): context walks of other durations (obstacle
  /// steps and their neighbours last longer) map into it by phase, so that none of their instants is left out.
  double phase_begin = 0.0, phase_end = 0.0;
  float t_begin = 0.0f, t_end = 0.0f;
};

struct VolumeAccum {
  bool initialized = false;
  std::vector<std::vector<PieceAccum>> bodies;  ///< per (canonical) body: its windows
};

/// One half-step over the context walks at both levels: the coarse volume and the fine one (the second level).
struct HalfAccum {
  VolumeAccum coarse, fine;
};

/// Corner positions of every body at every fine instant of one half, in the canonical support frame.
struct HalfSamples {
  int instants = 0;
  std::vector<std::vector<Eigen::Vector3d>> points;  ///< [instant][slot-major corners]: body b at offset[b]
  std::vector<Eigen::Matrix3d> rotations;            ///< [instant * nbodies + slot]
  std::vector<double> times;
  /// Non-decreasing phase of each instant: [0, 1] over [t0, t_break] and [1, 2] over [t_break, t1] (the swing
  /// and the double support after it have their own scales), or [0, 1] over [t0, t1] without a break.
  std::vector<double> phases;
};

class HalfSampler {
 public:
  explicit HalfSampler(const RobotBodies& bodies) : bodies_(bodies) {
    size_t off = 0;
    for (const auto& b : bodies.bodies()) {
      offsets_.push_back(off);
      off += b.corners.size();
    }
  }
  /// Samples [t0, t1] of `traj`; points are put in `support`'s frame, mirrored when `mirror` (then body b is
  /// stored in the slot of its mirror body). `t_ref` is subtracted from the stored times. `t_break` in (t0, t1)
  /// splits the phase scale (see HalfSamples::phases); outside it, none.
  void sample(const LowerBodyTrajectory& traj, double t0, double t1, double period, const Eigen::Isometry3d& support,
              bool mirror, double t_ref, double t_break, HalfSamples* out) {
    const auto& bodies = bodies_.bodies();
    const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / period - 1e-9)));
    out->instants = n + 1;
    out->points.assign(static_cast<size_t>(n + 1), {});
    out->rotations.assign(static_cast<size_t>(n + 1) * bodies.size(), Eigen::Matrix3d::Identity());
    out->times.assign(static_cast<size_t>(n + 1), 0.0);
    out->phases.assign(static_cast<size_t>(n + 1), 0.0);
    const bool split = t_break > t0 && t_break < t1;
    const Eigen::Isometry3d inv = support.inverse();
    const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, 1).asDiagonal();
    for (int k = 0; k <= n; ++k) {
      const double t = t0 + (t1 - t0) * k / n;
      out->times[static_cast<size_t>(k)] = t - t_ref;
      out->phases[static_cast<size_t>(k)] = !split         ? (t - t0) / (t1 - t0)
                                            : t <= t_break ? (t - t0) / (t_break - t0)
                                                           : 1.0 + (t - t_break) / (t1 - t_break);
      bodies_.linkPosesAt(traj, t, &poses_, &q_);
      auto& pts = out->points[static_cast<size_t>(k)];
      pts.resize(offsets_.empty() ? 0 : offsets_.back() + bodies.back().corners.size());
      for (size_t b = 0; b < bodies.size(); ++b) {
        const size_t slot = mirror ? static_cast<size_t>(bodies_.mirrorBody(static_cast<int>(b))) : b;
        const Eigen::Isometry3d local = inv * poses_[static_cast<size_t>(bodies[b].link)];
        out->rotations[static_cast<size_t>(k) * bodies.size() + slot] =
            mirror ? Eigen::Matrix3d(m * local.linear() * m) : Eigen::Matrix3d(local.linear());
        // A body and its mirror have the same number of corners on a symmetric robot; a mismatch is clipped.
        const size_t count = std::min(bodies[b].corners.size(), bodies[slot].corners.size());
        for (size_t c = 0; c < count; ++c) {
          Eigen::Vector3d p = local * bodies[b].corners[c];
          if (mirror) p.y() = -p.y();
          pts[offsets_[slot] + c] = p;
        }
      }
    }
  }
  size_t offset(size_t body) const { return offsets_[body]; }

 private:
  const RobotBodies& bodies_;
  std::vector<size_t> offsets_;
  std::vector<Eigen::Isometry3d> poses_;
  Eigen::VectorXd q_;
};

double stepLength(const HalfSamples& s, size_t first, size_t count, int k) {
  double d = 0.0;
  for (size_t c = 0; c < count; ++c)
    d = std::max(
        d, (s.points[static_cast<size_t>(k)][first + c] - s.points[static_cast<size_t>(k - 1)][first + c]).norm());
  return d;
}

// The instants [*k_lo, *k_hi] of `s` that window [phase_begin, phase_end] covers: those inside it and the nearest
// one on each side, so that every pair of consecutive instants lies in one window (the sampling allowance then
// covers the motion between them).
void windowInstants(const HalfSamples& s, double phase_begin, double phase_end, int* k_lo, int* k_hi) {
  const auto& ph = s.phases;
  *k_lo = static_cast<int>(std::upper_bound(ph.begin(), ph.end(), phase_begin) - ph.begin()) - 1;
  *k_hi = static_cast<int>(std::lower_bound(ph.begin(), ph.end(), phase_end) - ph.begin());
  *k_lo = std::clamp(*k_lo, 0, s.instants - 1);
  *k_hi = std::clamp(*k_hi, *k_lo, s.instants - 1);
}

// `max_phase` > 0 also cuts a window once it spans that much phase: the first context walk may barely move a body
// that other contexts move far (a step in place first), and its one window would then bound all of their motion.
void accumulate(const RobotBodies& rb, const HalfSampler& sampler, const HalfSamples& s, double piece_travel,
                VolumeAccum* acc, double max_phase = 0.0) {
  const auto& bodies = rb.bodies();
  if (!acc->initialized) {
    // Windows from the first context walk: a new piece whenever a point of the body has travelled piece_travel.
    acc->bodies.assign(bodies.size(), {});
    for (size_t b = 0; b < bodies.size(); ++b) {
      std::vector<int> cuts = {0};
      double travel = 0.0;
      for (int k = 1; k < s.instants; ++k) {
        travel += stepLength(s, sampler.offset(b), bodies[b].corners.size(), k);
        const bool long_window =
            max_phase > 0.0 &&
            s.phases[static_cast<size_t>(k)] - s.phases[static_cast<size_t>(cuts.back())] >= max_phase;
        if ((travel > piece_travel || long_window) && k < s.instants - 1) {
          cuts.push_back(k);
          travel = 0.0;
        }
      }
      cuts.push_back(s.instants - 1);
      for (size_t w = 0; w + 1 < cuts.size(); ++w) {
        PieceAccum p;
        const int mid = (cuts[w] + cuts[w + 1]) / 2;
        p.axes = s.rotations[static_cast<size_t>(mid) * bodies.size() + b];
        // The first and last windows reach past the phase range: every instant of every walk falls in a window.
        p.phase_begin = w == 0 ? -1.0 : s.phases[static_cast<size_t>(cuts[w])];
        p.phase_end = w + 2 == cuts.size() ? 3.0 : s.phases[static_cast<size_t>(cuts[w + 1])];
        p.t_begin = std::numeric_limits<float>::max();
        p.t_end = std::numeric_limits<float>::lowest();
        acc->bodies[b].push_back(p);
      }
    }
    acc->initialized = true;
  }
  for (size_t b = 0; b < bodies.size(); ++b) {
    const size_t first = sampler.offset(b), count = bodies[b].corners.size();
    for (PieceAccum& p : acc->bodies[b]) {
      int k_lo = 0, k_hi = 0;
      windowInstants(s, p.phase_begin, p.phase_end, &k_lo, &k_hi);
      p.t_begin = std::min(p.t_begin, static_cast<float>(s.times[static_cast<size_t>(k_lo)]));
      p.t_end = std::max(p.t_end, static_cast<float>(s.times[static_cast<size_t>(k_hi)]));
      const Eigen::Matrix3d at = p.axes.transpose();
      for (int k = k_lo; k <= k_hi; ++k) {
        for (size_t c = 0; c < count; ++c) {
          const Eigen::Vector3d l = at * s.points[static_cast<size_t>(k)][first + c];
          p.lo = p.lo.cwiseMin(l);
          p.hi = p.hi.cwiseMax(l);
        }
        if (k > k_lo) p.max_step = std::max(p.max_step, stepLength(s, first, count, k));
      }
    }
  }
}

std::vector<VolumePiece> finalize(const RobotBodies& rb, const VolumeAccum& acc, StepPhase phase,
                                  const SweptVolumeParameters& params, double* allowance) {
  std::vector<VolumePiece> out;
  for (size_t b = 0; b < acc.bodies.size(); ++b)
    for (const PieceAccum& p : acc.bodies[b]) {
      if (p.lo.x() > p.hi.x()) continue;
      *allowance = std::max(*allowance, p.max_step);
      // Margin, the sampling allowance, and 10 µm for the float storage.
      const double margin = rb.bodies()[b].lower_body ? params.margin : params.upper_body_margin;
      const Eigen::Vector3d half = 0.5 * (p.hi - p.lo) + Eigen::Vector3d::Constant(margin + p.max_step + 1e-5);
      VolumePiece v;
      v.set(p.axes * (0.5 * (p.lo + p.hi)), Eigen::Quaterniond(p.axes), half);
      v.t_begin = p.t_begin;
      v.t_end = p.t_end;
      v.link = static_cast<int16_t>(rb.bodies()[b].source);
      v.phase = phase;
      out.push_back(v);
    }
  return out;
}

// ---- the context walks ----
struct Corners {
  std::vector<Pose2D> previous;                 ///< 8 landing poses for the previous step p
  std::vector<std::pair<Pose2D, double>> next;  ///< 16: 8 poses x {lowest, highest apex} for the next step n
  /// Per apex level of x: more previous steps, on both sides of where x's motion switches. The gait lowers the
  /// waist around an obstacle step whose foot starts near the stance foot, not around one that starts far behind:
  /// the motion is then not an interpolation between the corner contexts, so the last pose on each side of the
  /// switch joins them (pairs on the segment from the stance to a corner).
  std::vector<std::vector<Pose2D>> previous_extra;
  CrossingCorners crossing;  ///< the crossing family's (crossing/crossing_contexts.h)
};

struct Walk {
  LowerBodyTrajectory traj;
  std::vector<Pose2D> supports;  ///< the support sole of each step taken
};

/// Walks from the standing stance a sequence of steps given relative to their support sole (left-swing form;
/// mirrored for right swings), the first swing on `first`. Fails when the gait fails or violates joint limits.
bool walkSequence(const MotionSource& motion, Side first, const std::vector<std::pair<Pose2D, double>>& rel, Walk* w,
                  std::string* why) {
  const WalkState start = motion.standing(Pose2D());
  std::vector<Footstep> steps;
  w->supports.clear();
  Pose2D feet[2] = {start.feet[0], start.feet[1]};
  Side swing = first;
  for (const auto& r : rel) {
    const Pose2D support = feet[static_cast<int>(otherSide(swing))];
    Footstep f;
    f.side = swing;
    f.pose = support.compose(swing == Side::kLeft ? r.first : mirrorPose(r.first));
    f.apex_height = r.second;
    steps.push_back(f);
    w->supports.push_back(support);
    feet[static_cast<int>(swing)] = f.pose;
    swing = otherSide(swing);
  }
  std::string detail;
  const GaitStatus st = motion.generate(start, steps, &w->traj, &detail);
  if (st != GaitStatus::kOk) {
    if (why) *why = std::string(toString(st)) + ": " + detail;
    return false;
  }
  if (w->traj.checks.joint_limit_violations > 0 || w->traj.timing.size() != rel.size()) {
    if (why) *why = "joint limits";
    return false;
  }
  return true;
}

/// The steps around x in its context walks: the first step (placing the feet before p), and the apex of p.
struct Lead {
  std::pair<Pose2D, double> first;
  double p_apex = 0.05;
};

/// (first, p, x@h, n, stance): p a right step from the left foot, x a left step from the right foot, n a right step.
bool walk(const MotionSource& motion, const Lead& lead, const Pose2D& p, const Pose2D& x, double h, const Pose2D& n,
          double n_apex, Walk* w, std::string* why) {
  // One more step on each side: the CoM during x and during n's first half then moves as in a walk that goes on
  // (the preview window sees 1.6 s ahead), not as in one that starts from rest or stops right after.
  // The step after n places the feet side by side: the walk goes on without a stretch of its own that the gait
  // could refuse (that would drop x for a reason that is not x's).
  const Pose2D stance = standingStance(motion);
  return walkSequence(motion, Side::kLeft, {lead.first, {p, lead.p_apex}, {x, h}, {n, n_apex}, {stance, 0.05}}, w, why);
}

struct PoseResult {
  bool up_ok = false;
  std::vector<int> kept_actions;                    ///< candidate action ids
  std::vector<std::vector<VolumePiece>> down;       ///< parallel to kept_actions
  std::vector<std::vector<VolumePiece>> fine_down;  ///< likewise; empty without a fine level (crossing poses)
  std::vector<VolumePiece> up, fine_up;
  size_t runs = 0, failures = 0, pulled = 0;
  double allowance = 0.0;
  std::string last_failure;
};

/// The context walk (p, x@h, n); when the gait refuses it, the same with p and n pulled halfway towards the
/// stance, then at the stance. A context the gait cannot walk is one the robot never executes; the pulled one
/// keeps the union as wide as the gait allows. Counts the runs, the failures and the pulled contexts.
bool walkPulled(const MotionSource& motion, const Lead& lead, const Pose2D& p, const Pose2D& x, double h,
                const std::pair<Pose2D, double>& n, const Pose2D& stance, Walk* w, PoseResult* r,
                double next_fallback_apex = -1.0) {
  // Pulled towards the stance: p and n together. With a fallback apex (after a lead): p only, and n at that apex
  // instead of its own, since the trailing foot's stride is the lead's, whatever n's pose.
  struct Try {
    double f;
    bool pull_n;
    double n_apex;
  };
  std::vector<Try> tries = {{1.0, true, n.second}, {0.5, true, n.second}, {0.0, true, n.second}};
  if (next_fallback_apex > 0.0)
    tries = {{1.0, false, n.second},
             {0.0, false, n.second},
             {1.0, false, next_fallback_apex},
             {0.0, false, next_fallback_apex}};
  for (size_t k = 0; k < tries.size(); ++k) {
    const Try& t = tries[k];
    ++r->runs;
    std::string why;
    if (walk(motion, lead, lerpPose(stance, p, t.f), x, h, t.pull_n ? lerpPose(stance, n.first, t.f) : n.first,
             t.n_apex, w, &why)) {
      if (k > 0) ++r->pulled;
      return true;
    }
    ++r->failures;
    r->last_failure = why;
  }
  return false;
}

double seconds(const LowerBodyTrajectory& t, int64_t k) { return static_cast<double>(k - t.start_index) * t.dt; }

/// The volumes of one landing pose x: each action's down volume over its contexts, then the pose's up volume.
class PoseBuilder {
 public:
  /// `fine`: the bodies of the fine level; none without one (fine_piece_travel 0, or a crossing pose: its volumes are
  /// fine already).
  PoseBuilder(const RobotBodies& rb, const RobotBodies* fine, const ActionSet& cand, int pose, const FamilyContexts& fc,
              const MotionSource& motion, const SweptVolumeParameters& params, PoseResult* r)
      : rb_(rb),
        fine_rb_(fine),
        cand_(cand),
        fc_(fc),
        motion_(motion),
        params_(params),
        r_(r),
        sampler_(rb),
        fine_sampler_(fine ? *fine : rb),
        next_(*fc.next),
        n_covered_(next_.size(), false),
        x_(cand.poses()[static_cast<size_t>(pose)]),
        // The crossing family passes a bar with a few cm to spare: finer windows.
        crossing_(cand.poseKinds()[static_cast<size_t>(pose)] != ActionKind::kRegular),
        max_phase_(crossing_ ? kCrossingWindowPhase : 0.0),
        travel_(crossing_ ? params.crossing_piece_travel : params.piece_travel),
        stance_(standingStance(motion)) {}

  void build(int pose) {
    const std::vector<int>& ids = cand_.actionsAtPose(pose);
    int surviving_level = -1;
    for (int id : ids) {
      const FootstepAction& a = cand_.action(id);
      HalfAccum down;
      if (!coverContexts(a, &down)) continue;
      coverStops(a, &down);
      if (fc_.from_rest && !coverFromRest(a, &down)) continue;
      surviving_level = id;
      r_->kept_actions.push_back(id);
      r_->down.push_back(finalize(rb_, down.coarse, StepPhase::kDown, params_, &r_->allowance));
      if (fine_rb_) r_->fine_down.push_back(finalize(*fine_rb_, down.fine, StepPhase::kDown, params_, &r_->allowance));
    }
    if (surviving_level < 0) return;
    if (!coverUncoveredNext(cand_.action(surviving_level))) {
      r_->kept_actions.clear();  // the up volume of this pose cannot be certified
      r_->down.clear();
      r_->fine_down.clear();
      return;
    }
    if (cand_.poseKinds()[static_cast<size_t>(pose)] == ActionKind::kRegular) coverStandingStart();
    r_->up = finalize(rb_, up_.coarse, StepPhase::kUp, params_, &r_->allowance);
    if (fine_rb_) r_->fine_up = finalize(*fine_rb_, up_.fine, StepPhase::kUp, params_, &r_->allowance);
    r_->up_ok = true;
  }

 private:
  /// The next step's first half (lift-off to apex) at step `step` of the walk into the up volume.
  void addUp(size_t ni, size_t step) {
    const StepTiming& tn = w_.traj.timing[step];
    const double lift = seconds(w_.traj, tn.swing_begin), mid = 0.5 * (lift + seconds(w_.traj, tn.swing_end));
    addHalf(lift, mid, w_.supports[step].toIsometry(), true, lift, -1.0, &up_);
    if (ni < n_covered_.size()) n_covered_[ni] = true;
  }
  /// x's swing at step `k` of the walk into `down`: from its apex (from lift-off for a whole swing) until `until`.
  void addDown(size_t k, double until, HalfAccum* down) {
    const StepTiming& tx = w_.traj.timing[k];
    const double lift = seconds(w_.traj, tx.swing_begin), touchdown = seconds(w_.traj, tx.swing_end);
    addHalf(fc_.whole_swing ? lift : 0.5 * (lift + touchdown), until, w_.supports[k].toIsometry(), false, lift,
            touchdown, down);
  }
  /// [t0, t1] of the current walk into both levels of `half` (HalfSampler::sample for the arguments).
  void addHalf(double t0, double t1, const Eigen::Isometry3d& support, bool mirror, double t_ref, double t_break,
               HalfAccum* half) {
    sampler_.sample(w_.traj, t0, t1, params_.sample_period, support, mirror, t_ref, t_break, &samples_);
    accumulate(rb_, sampler_, samples_, travel_, &half->coarse, max_phase_);
    if (!fine_rb_) return;
    fine_sampler_.sample(w_.traj, t0, t1, params_.sample_period, support, mirror, t_ref, t_break, &samples_);
    accumulate(*fine_rb_, fine_sampler_, samples_, params_.fine_piece_travel, &half->fine, params_.fine_window_phase);
  }
  double nextLift(size_t k) const { return seconds(w_.traj, w_.traj.timing[k + 1].swing_begin); }
  // A regular x opens its walks with itself at the normal apex; a crossing x cannot (a long step at a low apex, or a
  // trail step without its lead), so they open with a step in place.
  Lead leadFor(size_t pi) const {
    Lead l;
    l.first = fc_.crossing_first ? std::make_pair(stance_, 0.05) : std::make_pair(x_, 0.05);
    if (fc_.previous_apex) l.p_apex = (*fc_.previous_apex)[pi % fc_.previous_apex->size()].second;
    return l;
  }
  std::vector<Pose2D> previousOf(const FootstepAction& a) const {
    std::vector<Pose2D> previous = *fc_.previous;
    const auto& extra = (*fc_.previous_extra)[static_cast<size_t>(a.apex_level)];
    previous.insert(previous.end(), extra.begin(), extra.end());
    return previous;
  }

  /// The walks (p, x@h, n) over the previous corners, each with its next corner, and the next steps that only the
  /// down volume covers. False when a context is refused even pulled: the action is dropped.
  bool coverContexts(const FootstepAction& a, HalfAccum* down) {
    const std::vector<Pose2D> previous = previousOf(a);
    for (size_t pi = 0; pi < previous.size(); ++pi) {
      const size_t ni = (static_cast<size_t>(a.apex_level) * fc_.previous->size() + pi) % next_.size();
      if (!walkPulled(motion_, leadFor(pi), previous[pi], x_, a.apex_height, next_[ni], stance_, &w_, r_,
                      fc_.next_fallback_apex))
        return false;
      addDown(2, nextLift(2), down);
      addUp(ni, 3);
    }
    // Next steps that only the down volume covers; a context the gait refuses even pulled is one it never walks.
    if (fc_.extra_next) {
      for (size_t k = 0; k < fc_.extra_next->size(); ++k) {
        const size_t pi = k % fc_.previous->size();
        if (walkPulled(motion_, leadFor(pi), (*fc_.previous)[pi], x_, a.apex_height, (*fc_.extra_next)[k], stance_, &w_,
                       r_))
          addDown(2, nextLift(2), down);
      }
    }
    return true;
  }

  /// x as the last step of a walk, which then ends at rest: the replanner's gait horizon cuts every walk so. The
  /// CoM slowing down to stop moves the legs otherwise than in a walk that goes on (the waist stays back over the
  /// support). After each previous corner, pulled towards the stance like its walk on; a stop the gait refuses even
  /// at the stance never happens (the replanner then cuts the walk later), so it needs no volume.
  void coverStops(const FootstepAction& a, HalfAccum* down) {
    const std::vector<Pose2D> previous = previousOf(a);
    for (size_t pi = 0; pi < previous.size(); ++pi) {
      const Lead l = leadFor(pi);
      for (double f : {1.0, 0.5, 0.0}) {
        ++r_->runs;
        std::string why;
        if (!walkSequence(motion_, Side::kLeft,
                          {l.first, {lerpPose(stance_, previous[pi], f), l.p_apex}, {x_, a.apex_height}}, &w_, &why)) {
          ++r_->failures;
          r_->last_failure = why;
          continue;
        }
        // As far as a check of a walk's last step reaches (stepSpan): one double support after the touch-down.
        addDown(2, seconds(w_.traj, w_.traj.timing[2].swing_end) + motion_.double_support, down);
        break;
      }
    }
  }

  /// x as the first step of a walk, from rest, followed by a next step at the first corner.
  bool coverFromRest(const FootstepAction& a, HalfAccum* down) {
    ++r_->runs;
    std::string why;
    if (walkSequence(motion_, Side::kLeft, {{x_, a.apex_height}, next_[0], {stance_, 0.05}}, &w_, &why)) {
      addDown(0, nextLift(0), down);
      return true;
    }
    ++r_->failures;
    r_->last_failure = why;
    return false;
  }

  /// Next-step corners whose walk failed with another apex of x: walks them with a surviving one.
  bool coverUncoveredNext(const FootstepAction& a) {
    for (size_t ni = 0; ni < next_.size(); ++ni) {
      if (n_covered_[ni]) continue;
      if (!walkPulled(motion_, leadFor(0), (*fc_.previous)[0], x_, a.apex_height, next_[ni], stance_, &w_, r_,
                      fc_.next_fallback_apex))
        return false;
      addUp(ni, 3);
    }
    return true;
  }

  /// The standing stance is also where every walk starts: its up volume covers first steps from rest.
  void coverStandingStart() {
    if (!(std::abs(stance_.x - x_.x) < 1e-6 && std::abs(stance_.y - x_.y) < 1e-6 &&
          std::abs(wrapAngle(stance_.yaw - x_.yaw)) < 1e-6))
      return;
    for (const auto& n : next_) {
      ++r_->runs;
      std::string why;
      if (!walkSequence(motion_, Side::kRight, {n, {x_, 0.05}, n}, &w_, &why)) {
        ++r_->failures;
        r_->last_failure = why;
        continue;  // a first step the gait cannot walk from rest is not a context to cover
      }
      addUp(next_.size(), 0);
    }
  }

  const RobotBodies& rb_;
  const RobotBodies* fine_rb_;
  const ActionSet& cand_;
  const FamilyContexts& fc_;
  const MotionSource& motion_;
  const SweptVolumeParameters& params_;
  PoseResult* r_;
  HalfSampler sampler_, fine_sampler_;
  HalfSamples samples_;
  HalfAccum up_;
  const std::vector<std::pair<Pose2D, double>>& next_;
  std::vector<bool> n_covered_;
  const Pose2D& x_;
  const bool crossing_;
  const double max_phase_;
  const double travel_;  ///< piece travel of the up and down volumes
  const Pose2D stance_;
  Walk w_;
};

void buildPose(const RobotBodies& rb, const RobotBodies* fine, const ActionSet& cand, int pose,
               const FamilyContexts& fc, const MotionSource& motion, const SweptVolumeParameters& params,
               PoseResult* r) {
  PoseBuilder(rb, fine, cand, pose, fc, motion, params, r).build(pose);
}

/// The highest apex level the gait walks a step in place at (the lowest if none): the levels above it are beyond the
/// legs of a smaller robot, and the pose builds drop their actions, so no corner context needs them.
double highestWalkableApex(const ActionSet& cand, const MotionSource& motion, const Pose2D& stance, size_t* runs) {
  const auto& levels = cand.apexLevels();
  for (size_t i = levels.size(); i-- > 1;) {
    Walk w;
    std::string why;
    ++*runs;
    if (walk(motion, Lead{{stance, 0.05}, 0.05}, stance, stance, levels.front(), stance, levels[i], &w, &why))
      return levels[i];
  }
  return levels.front();
}

/// The 8 extreme regular poses of the candidate set (one per octant of their normalized x/y/θ range) that the gait
/// can walk as a single step, the furthest first; and the crossing family's corners.
bool chooseCorners(const ActionSet& cand, const MotionSource& motion, Corners* corners, size_t* runs,
                   int* failed_octant, std::string* error) {
  std::vector<Pose2D> poses;
  for (size_t i = 0; i < cand.poses().size(); ++i)
    if (cand.poseKinds()[i] == ActionKind::kRegular) poses.push_back(cand.poses()[i]);
  if (poses.empty()) {
    if (error) *error = "no regular action in the set";
    return false;
  }
  const double h_lo = cand.apexLevels().front();
  const Pose2D stance = standingStance(motion);
  const double h_hi = highestWalkableApex(cand, motion, stance, runs);
  const auto orders = octantOrder(poses);
  for (int o = 0; o < 8; ++o) {
    const auto& order = orders[static_cast<size_t>(o)];
    bool found = false;
    std::string last_why;  // the gait's reason for the furthest pose, for the error
    for (size_t k = 0; k < order.size() && k < 40 && !found; ++k) {
      const Pose2D& c = poses[static_cast<size_t>(order[k])];
      // The corner must be walkable as previous step and as next step at the lowest apex; as a next step at the
      // highest apex it is pulled towards the stance until the gait walks it (an obstacle step far backwards or
      // wide and turned is beyond the legs: no context needs it).
      Walk w;
      std::string why;
      Pose2D high = c;
      bool walked = false;
      for (double f : {1.0, 0.5, 0.0}) {
        ++*runs;
        high = lerpPose(stance, c, f);
        if ((walked = walk(motion, Lead{{c, 0.05}, 0.05}, c, c, h_lo, high, h_hi, &w, &why))) break;
      }
      if (!walked) {
        if (last_why.empty()) {
          char pose[64];
          std::snprintf(pose, sizeof(pose), "(%.3f, %.3f, %.3f): ", c.x, c.y, c.yaw);
          last_why = pose + why;
        }
        continue;
      }
      found = true;
      corners->previous.push_back(c);
      corners->next.emplace_back(c, h_lo);
      corners->next.emplace_back(high, h_hi);
    }
    if (!found) {
      *failed_octant = o;
      if (error)
        *error = "no walkable corner pose in octant " + std::to_string(o) + " of the action set; furthest " + last_why;
      return false;
    }
  }
  corners->previous_extra = switchPoses(cand, motion, stance, corners->previous);
  return chooseCrossingCorners(cand, motion, poses, stance, &corners->crossing, error);
}

/// Which contexts each pose's family covers, over the chosen corners: the regular family's, or the crossing family's
/// (crossingContexts()).
class ContextTable {
 public:
  ContextTable(const ActionSet& cand, const Corners& corners) : cand_(cand), corners_(corners) {}

  FamilyContexts contextsOf(size_t i) const {
    FamilyContexts fc;
    fc.previous = &corners_.previous;
    fc.previous_extra = &corners_.previous_extra;
    fc.next = &corners_.next;
    return crossingContexts(cand_, cand_.poseKinds()[i], cand_.poses()[i], corners_.crossing, fc);
  }

 private:
  const ActionSet& cand_;
  const Corners& corners_;
};

/// Builds every pose of `cand` on up to params.threads threads (the calling one included), each taking the next
/// pose not yet taken; reports progress after each pose, serialized. Returns the number of threads used.
int buildPoses(const RobotBodies& bodies, const ActionSet& cand, const ContextTable& contexts,
               const MotionSource& motion, const SweptVolumeParameters& params, const BuildProgressCallback& progress,
               std::chrono::steady_clock::time_point t_start, std::vector<PoseResult>* results) {
  const size_t n_poses = cand.poses().size();
  results->assign(n_poses, PoseResult());
  // The crossing family passes a bar with a few cm to spare: its volumes bound the legs cut into segments.
  const RobotBodies segmented = bodies.segmented(params.crossing_segment_length);
  // The regular poses' second level: the legs cut likewise, so that a shank turning about the ankle sweeps a narrow
  // fan near the ankle rather than one box over its whole length.
  const RobotBodies fine = bodies.segmented(params.fine_segment_length);
  std::atomic<size_t> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (size_t i = next++; i < n_poses; i = next++) {
      const bool regular = cand.poseKinds()[i] == ActionKind::kRegular;
      buildPose(regular ? bodies : segmented, regular && params.fine_piece_travel > 0.0 ? &fine : nullptr, cand,
                static_cast<int>(i), contexts.contextsOf(i), motion, params, &(*results)[i]);
      const size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        BuildProgress bp;
        bp.done = d;
        bp.total = n_poses;
        bp.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        progress(bp);
      }
    }
  };
  const int n_threads = std::max(1, std::min<int>(params.threads, static_cast<int>(n_poses)));
  std::vector<std::thread> threads;
  for (int t = 1; t < n_threads; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return n_threads;
}

/// The set of the kept actions with their volumes, re-indexing the poses that kept at least one action; sums the
/// poses' gait runs into `report`.
SweptVolumeStatus assembleSet(const RobotBodies& bodies, const ActionSet& cand, const SweptVolumeParameters& params,
                              uint64_t content_hash, std::vector<PoseResult>* results, SweptVolumeSet* out,
                              BuildReport* report, std::string* last_failure, std::string* error) {
  const size_t n_poses = cand.poses().size();
  std::vector<Pose2D> poses;
  std::vector<std::pair<int, int>> acts;
  std::vector<int> pose_of_result(n_poses, -1);
  for (size_t i = 0; i < n_poses; ++i) {
    const PoseResult& r = (*results)[i];
    report->gait_runs += r.runs;
    report->gait_failures += r.failures;
    report->pulled_contexts += r.pulled;
    report->sampling_allowance = std::max(report->sampling_allowance, r.allowance);
    if (!r.last_failure.empty()) *last_failure = r.last_failure;
    if (!r.up_ok || r.kept_actions.empty()) continue;
    pose_of_result[i] = static_cast<int>(poses.size());
    poses.push_back(cand.poses()[i]);
    for (int id : r.kept_actions) acts.emplace_back(pose_of_result[i], cand.action(id).apex_level);
  }
  if (acts.empty()) {
    if (error) *error = "the gait walked no action of the set (last failure: " + *last_failure + ")";
    return SweptVolumeStatus::kGaitFailed;
  }
  std::vector<ActionKind> kinds;
  for (size_t i = 0; i < n_poses; ++i)
    if (pose_of_result[i] >= 0) kinds.push_back(cand.poseKinds()[i]);
  const ActionSet kept = ActionSet::fromPoses(poses, cand.apexLevels(), acts, kinds, cand.crossingRule());
  std::vector<std::string> names;
  for (const auto& b : bodies.bodies()) names.push_back(b.name);
  out->reset(kept, params, content_hash, names);
  int action_id = 0;
  for (size_t i = 0; i < n_poses; ++i) {
    if (pose_of_result[i] < 0) continue;
    PoseResult& r = (*results)[i];
    out->setUpVolume(pose_of_result[i], out->addVolume(std::move(r.up)));
    if (!r.fine_up.empty()) out->setFineUpVolume(pose_of_result[i], out->addVolume(std::move(r.fine_up)));
    for (size_t k = 0; k < r.down.size(); ++k, ++action_id) {
      out->setDownVolume(action_id, out->addVolume(std::move(r.down[k])));
      if (k < r.fine_down.size()) out->setFineDownVolume(action_id, out->addVolume(std::move(r.fine_down[k])));
    }
  }
  out->shrinkToFit();
  report->kept_actions = kept.size();
  report->kept_poses = poses.size();
  return SweptVolumeStatus::kOk;
}

}  // namespace

uint64_t sweptVolumeContentHash(const Robot& robot, const GaitParameters& g, const ActionSetParameters& a,
                                const SweptVolumeParameters& p) {
  Hasher h;
  h.number(SweptVolumeSet::kFormatVersion);
  h.number(static_cast<double>(sizeof(VolumePiece)));
  h.file(robot.config.urdf_path);
  h.file(robot.config.source_path);
  // A mesh robot's link geometry is in its mesh files (none for a robot of primitives: its hash stays the same).
  for (const Link& link : robot.model.links())
    for (const CollisionGeometry& c : link.collisions)
      if (c.type == CollisionGeometry::Type::kMesh) h.file(c.mesh_path);
  for (double v : {g.dt, g.single_support, g.double_support, g.initial_double_support, g.final_settle,
                   g.preview_horizon, g.com_height, g.default_apex_height, g.max_apex_height, g.obstacle_apex,
                   g.obstacle_single_support, g.obstacle_double_support, g.obstacle_waist_drop, g.obstacle_waist_ramp,
                   g.slow_swing_apex, g.obstacle_toe_pitch})
    h.number(v);
  for (double v :
       {a.x_min, a.x_max, a.x_step, a.y_min, a.y_max, a.y_step, a.yaw_min, a.yaw_max, a.yaw_step, a.sole_clearance})
    h.number(v);
  for (double v : a.apex_levels) h.number(v);
  h.number(a.crossing ? 1.0 : 0.0);
  if (a.crossing)
    for (double v : {a.cross_x_min, a.cross_x_max, a.cross_x_step, a.trail_x_min, a.trail_x_max, a.cross_y_min,
                     a.cross_y_max, a.cross_y_step, a.cross_yaw_max, a.cross_yaw_step, a.approach_x_min,
                     a.approach_yaw_max, a.after_trail_x_min, a.prep_x_max, a.prep_x_step, a.cross_apex_min})
      h.number(v);
  h.number(kCrossingWindowPhase);
  // Not the thread count: it does not change the result.
  for (double v : {p.margin, p.upper_body_margin, p.sample_period, p.piece_travel, static_cast<double>(p.leaf_pieces),
                   p.crossing_piece_travel, p.crossing_segment_length})
    h.number(v);
  if (p.fine_piece_travel > 0.0)  // the fine level's other parameters only matter with it
    for (double v : {p.fine_piece_travel, p.fine_segment_length, p.fine_window_phase}) h.number(v);
  return h.h;
}

SweptVolumeStatus buildSweptVolumes(std::shared_ptr<const RobotBodies> bodies, const ActionSet& cand,
                                    const MotionSource& motion, const SweptVolumeParameters& params,
                                    uint64_t content_hash, const BuildProgressCallback& progress, SweptVolumeSet* out,
                                    BuildReport* report, std::string* error) {
  const auto t_start = std::chrono::steady_clock::now();
  BuildReport local;
  if (!report) report = &local;
  *report = BuildReport();
  if (!params.validate(error)) return SweptVolumeStatus::kBadParameters;
  if (cand.size() == 0) {
    if (error) *error = "no candidate action";
    return SweptVolumeStatus::kEmptyActionSet;
  }
  report->candidate_actions = cand.size();
  Corners corners;
  if (!chooseCorners(cand, motion, &corners, &report->gait_runs, &report->failed_octant, error))
    return SweptVolumeStatus::kGaitFailed;
  const ContextTable contexts(cand, corners);
  std::vector<PoseResult> results;
  report->threads = buildPoses(*bodies, cand, contexts, motion, params, progress, t_start, &results);
  std::string last_failure;
  const SweptVolumeStatus st =
      assembleSet(*bodies, cand, params, content_hash, &results, out, report, &last_failure, error);
  if (st != SweptVolumeStatus::kOk) return st;
  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (report->gait_failures > 0)
    kLog.info(
        "%zu of %zu context walks refused by the gait (last: %s); %zu contexts pulled towards the stance, %zu of "
        "%zu actions dropped",
        report->gait_failures, report->gait_runs, last_failure.c_str(), report->pulled_contexts,
        report->candidate_actions - report->kept_actions, report->candidate_actions);
  return SweptVolumeStatus::kOk;
}

namespace {

/// buildSweptVolumes over the candidates of `action_params`, pulled in at the ends of each octant the gait walks no
/// corner of, until it builds (or the ranges have shrunk to half, kGaitFailed then). A failed round stops at the
/// corners, before any volume is built, so it costs a few hundred walks.
SweptVolumeStatus buildFittedToReach(std::shared_ptr<const RobotBodies> bodies,
                                     const ActionSetParameters& action_params, const MotionSource& motion,
                                     const SweptVolumeParameters& params, uint64_t content_hash,
                                     const BuildProgressCallback& progress, SweptVolumeSet* out, BuildReport* report,
                                     std::string* error) {
  constexpr double kPull = 0.1;  // of a range's width per round
  constexpr int kMaxRounds = 10;
  const Robot& robot = bodies->robot();
  ActionSetParameters fitted = action_params;
  std::string first_error;
  size_t runs = 0;
  for (int round = 0;; ++round) {
    const ActionSet cand = ActionSet::enumerate(robot.config, fitted);
    const SweptVolumeStatus st =
        buildSweptVolumes(bodies, cand, motion, params, content_hash, progress, out, report, error);
    runs += report->gait_runs;
    if (st != SweptVolumeStatus::kGaitFailed || report->failed_octant < 0 || round == kMaxRounds) {
      report->gait_runs = runs;
      if (round > 0 && st == SweptVolumeStatus::kOk) {
        report->range_fit = action_params.rangesText() + " -> " + fitted.rangesText() + " (" + first_error + ")";
        kLog.warn("swept volumes: the action set's ranges pulled in to the legs' reach: %s", report->range_fit.c_str());
      }
      return st;
    }
    if (first_error.empty() && error) first_error = *error;
    fitted = fitted.pulledIn(report->failed_octant, kPull);
    kLog.info("swept volumes: %s; pulling the ranges in at that octant: %s", error ? error->c_str() : "",
              fitted.rangesText().c_str());
  }
}

}  // namespace

std::string defaultSweptVolumeCacheDir() {
  if (const char* d = std::getenv("REPLAN_CACHE_DIR"); d && *d) return d;
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/replan";
  return "/tmp/replan_cache";
}

SweptVolumeStatus loadOrBuildSweptVolumes(std::shared_ptr<const RobotBodies> bodies, const GaitParameters& gait,
                                          const ActionSetParameters& action_params, const MotionSource& motion,
                                          const SweptVolumeParameters& params, const std::string& cache_dir,
                                          const BuildProgressCallback& progress, SweptVolumeSet* out,
                                          BuildReport* report, std::string* error) {
  const Robot& robot = bodies->robot();
  if (!action_params.validate(error) || !params.validate(error)) return SweptVolumeStatus::kBadParameters;
  const uint64_t hash = sweptVolumeContentHash(robot, gait, action_params, params);
  char name[64];
  std::snprintf(name, sizeof(name), "swept_volumes_%016llx.bin", static_cast<unsigned long long>(hash));
  const std::string path = cache_dir + "/" + robot.config.name + "_" + name;
  std::string why;
  const SweptVolumeStatus st = SweptVolumeSet::load(path, hash, out, &why);
  if (st == SweptVolumeStatus::kOk) {
    kLog.info("swept volumes loaded from %s: %zu actions, %.1f MB", path.c_str(), out->actions().size(),
              out->memoryUsage() / 1e6);
    return st;
  }
  kLog.info("swept volumes: %s; precomputing with %d threads", why.c_str(), params.threads);
  int last_pct = -1;
  auto log_progress = [&](const BuildProgress& p) {
    const int pct = static_cast<int>(100 * p.done / std::max<size_t>(1, p.total));
    if (pct / 5 != last_pct / 5) {
      last_pct = pct;
      kLog.info("swept volumes: %3d %% (%zu/%zu landing poses, %.1f s)", pct, p.done, p.total, p.elapsed_s);
    }
    if (progress) progress(p);
  };
  const SweptVolumeStatus b =
      buildFittedToReach(bodies, action_params, motion, params, hash, log_progress, out, report, error);
  if (b != SweptVolumeStatus::kOk) return b;
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  const SweptVolumeStatus s = out->save(path, error);
  if (s != SweptVolumeStatus::kOk) {
    kLog.warn("swept volumes computed but not cached: %s", error ? error->c_str() : "");
  } else {
    kLog.info("swept volumes cached in %s: %zu actions, %.1f MB", path.c_str(), out->actions().size(),
              out->memoryUsage() / 1e6);
  }
  return SweptVolumeStatus::kOk;
}

}  // namespace replan
