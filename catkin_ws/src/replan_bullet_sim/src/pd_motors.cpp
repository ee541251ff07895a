#include "replan_bullet_sim/pd_motors.h"

#include <algorithm>
#include <cmath>

namespace replan {
namespace sim {

const ParameterTable<ServoOptions>& ServoOptions::parameterTable() {
  using P = ServoOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"position_gain", &P::position_gain, R{0.0, 1e6, true, false}, "1/s",
       "position error to velocity command (time constant 1/k); k * time_step <= 0.5"},
      {"max_velocity_scale", &P::max_velocity_scale, R::atLeast(0.0), "",
       "velocity command clamp, x the URDF velocity limit (0: none)"},
      {"extrapolation_horizon", &P::extrapolation_horizon, R::closed(0.0, 0.1), "s",
       "the target moves on with the feed-forward velocity up to this long after a command"},
  };
  return table;
}

bool ServoOptions::validate(double time_step, std::string* error) const {
  if (!validateTable(parameterTable(), *this, "servo", error)) return false;
  // The outer loop is explicit: k·dt must stay well below 1 or it overshoots every step.
  if (!(position_gain * time_step <= 0.5)) {
    if (error) *error = "servo parameter 'position_gain' times time_step must be <= 0.5";
    return false;
  }
  return true;
}

PdMotors::~PdMotors() { release(); }

void PdMotors::release() {
  if (world_) {
    for (auto& m : motors_) {
      if (m) world_->removeMultiBodyConstraint(m.get());
    }
  }
  motors_.clear();
}

void PdMotors::configure(SimulatedHumanoid* humanoid, btMultiBodyDynamicsWorld* world, double time_step,
                         const ServoOptions& options) {
  release();
  humanoid_ = humanoid;
  world_ = world;
  time_step_ = time_step;
  options_ = options;
  const int n = humanoid->numJoints();
  const RobotModel& model = humanoid->robot().model;
  velocity_limit_ = Eigen::VectorXd::Constant(n, 1e9);
  motors_.resize(n);  // a welded joint has none
  for (int i = 0; i < n; ++i) {
    if (humanoid->isWelded(i)) continue;
    motors_[i] = std::make_unique<JointVelocityConstraint>(humanoid->multibody(), humanoid->jointBody(i),
                                                           humanoid->effortLimit(i) * time_step);
    world->addMultiBodyConstraint(motors_[i].get());
    const double v = model.joints()[model.actuatedJoints()[i]].velocity;
    if (v > 0.0 && options.max_velocity_scale > 0.0) velocity_limit_[i] = v * options.max_velocity_scale;
  }
  humanoid->jointPositions(&q_ref_);
  qd_ref_ = Eigen::VectorXd::Zero(n);
  tau_ = Eigen::VectorXd::Zero(n);
  q_ = q_ref_;
  qd_ = qd_ref_;
  saturations_.store(0, std::memory_order_relaxed);
}

bool PdMotors::setTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double age) {
  if (q.size() != q_ref_.size() || qd.size() != q_ref_.size() || !q.allFinite() || !qd.allFinite()) return false;
  if (humanoid_->weldViolation(q, &qd) >= 0) return false;
  if (!std::isfinite(age)) return false;
  q_ref_ = q;
  qd_ref_ = qd;
  since_command_ = std::max(0.0, age);
  return true;
}

void PdMotors::apply() {
  humanoid_->jointPositions(&q_);
  const double lead = std::min(since_command_, options_.extrapolation_horizon);
  since_command_ += time_step_;
  for (int i = 0; i < q_.size(); ++i) {
    if (!motors_[i]) continue;
    const double target = q_ref_[i] + qd_ref_[i] * lead;
    double v = qd_ref_[i] + options_.position_gain * (target - q_[i]);
    v = std::max(-velocity_limit_[i], std::min(velocity_limit_[i], v));
    motors_[i]->setVelocityTarget(v);
  }
}

void PdMotors::readTorques() {
  uint64_t saturated = 0;
  for (int i = 0; i < tau_.size(); ++i) {
    if (!motors_[i]) continue;  // welded: no servo, τ stays 0
    tau_[i] = motors_[i]->getAppliedImpulse(0) / time_step_;
    if (std::abs(tau_[i]) >= humanoid_->effortLimit(i) * (1.0 - 1e-6)) ++saturated;
  }
  if (saturated) saturations_.fetch_add(saturated, std::memory_order_relaxed);
}

}  // namespace sim
}  // namespace replan
