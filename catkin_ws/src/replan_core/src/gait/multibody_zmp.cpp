#include "replan_core/gait/multibody_zmp.h"

namespace replan {

bool LinkMasses::build(const Robot& robot, std::string* error) {
  robot_ = &robot;
  mass_.clear();
  segment_.clear();
  com_.clear();
  total_mass_ = 0.0;
  const RobotModel& model = robot.model;
  const int base = model.linkIndex(robot.config.base_link);
  if (base < 0) {
    if (error) *error = "multibody ZMP: no base link '" + robot.config.base_link + "'";
    return false;
  }
  std::vector<int> leg_joint_of(model.joints().size(), -1);
  for (int s = 0; s < 2; ++s) {
    const auto& names = robot.legs[s].jointNames();
    for (int i = 0; i < LegChain::kNumJoints; ++i) leg_joint_of[model.jointIndex(names[i])] = s * 6 + i;
  }
  // Nominal posture: the relative pose of a link in its segment frame does not depend on the leg angles.
  std::vector<Eigen::Isometry3d> poses;
  model.forwardKinematics(Eigen::Isometry3d::Identity(), robot.composeConfiguration(Vector6d::Zero(), Vector6d::Zero()),
                          &poses);
  for (size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    if (!(link.mass > 0.0)) continue;
    int segment = -1, segment_link = base;
    for (int k = static_cast<int>(l); k != model.rootLink();) {
      const int j = model.links()[k].parent_joint;
      if (j < 0) break;
      if (leg_joint_of[j] >= 0) {
        segment = leg_joint_of[j];
        segment_link = model.joints()[j].child_link;
        break;
      }
      k = model.joints()[j].parent_link;
    }
    mass_.push_back(link.mass);
    segment_.push_back(segment);
    com_.push_back(poses[segment_link].inverse() * (poses[l] * link.com));
    total_mass_ += link.mass;
  }
  if (!(total_mass_ > 0.0)) {
    if (error) *error = "multibody ZMP: the model has no mass";
    return false;
  }
  return true;
}

void LinkMasses::linkComs(const Eigen::Isometry3d& base, const Vector6d& q_left, const Vector6d& q_right,
                          Eigen::Vector3d* out) const {
  Eigen::Isometry3d leg[2][LegChain::kNumJoints];
  robot_->legs[0].linkPoses(q_left, leg[0]);
  robot_->legs[1].linkPoses(q_right, leg[1]);
  linkComs(base, leg[0], leg[1], out);
}

void LinkMasses::linkComs(const Eigen::Isometry3d& base, const Eigen::Isometry3d left[LegChain::kNumJoints],
                          const Eigen::Isometry3d right[LegChain::kNumJoints], Eigen::Vector3d* out) const {
  const Eigen::Isometry3d* leg[2] = {left, right};
  for (size_t i = 0; i < mass_.size(); ++i) {
    const int s = segment_[i];
    out[i] = s < 0 ? base * com_[i] : base * (leg[s / 6][s % 6] * com_[i]);
  }
}

Eigen::Vector3d LinkMasses::centerOfMass(const Eigen::Vector3d* link_coms) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < mass_.size(); ++i) sum += mass_[i] * link_coms[i];
  return sum / total_mass_;
}

Eigen::Vector2d multibodyZmp(const std::vector<double>& masses, const Eigen::Vector3d* previous,
                             const Eigen::Vector3d* current, const Eigen::Vector3d* next, double dt, double gravity,
                             double floor_z) {
  const double inv_dt2 = 1.0 / (dt * dt);
  double num_x = 0.0, num_y = 0.0, den = 0.0;
  for (size_t i = 0; i < masses.size(); ++i) {
    const Eigen::Vector3d acc = (next[i] - 2.0 * current[i] + previous[i]) * inv_dt2;
    const double m = masses[i], h = current[i].z() - floor_z, fz = acc.z() + gravity;
    num_x += m * (fz * current[i].x() - h * acc.x());
    num_y += m * (fz * current[i].y() - h * acc.y());
    den += m * fz;
  }
  return {num_x / den, num_y / den};
}

std::vector<Eigen::Vector2d> multibodyZmp(const LinkMasses& masses, const LowerBodyTrajectory& trajectory,
                                          double gravity) {
  const size_t n = trajectory.samples.size();
  std::vector<Eigen::Vector2d> zmp(n, Eigen::Vector2d::Zero());
  if (n < 3) return zmp;
  const int m = masses.size();
  std::vector<Eigen::Vector3d> coms(3 * m);
  auto fill = [&](size_t k, Eigen::Vector3d* out) {
    const LowerBodySample& s = trajectory.samples[k];
    masses.linkComs(s.base, Eigen::Map<const Vector6d>(s.q.data()), Eigen::Map<const Vector6d>(s.q.data() + 6), out);
  };
  fill(0, &coms[0]);
  fill(1, &coms[m]);
  for (size_t k = 1; k + 1 < n; ++k) {
    Eigen::Vector3d* prev = &coms[((k - 1) % 3) * m];
    Eigen::Vector3d* cur = &coms[(k % 3) * m];
    Eigen::Vector3d* next = &coms[((k + 1) % 3) * m];
    fill(k + 1, next);
    zmp[k] = multibodyZmp(masses.masses(), prev, cur, next, trajectory.dt, gravity);
  }
  zmp[0] = zmp[1];
  zmp[n - 1] = zmp[n - 2];
  return zmp;
}

StanceEffortPeak stanceEffortPeak(const LinkMasses& masses, const Robot& robot, const LowerBodyTrajectory& trajectory,
                                  double gravity) {
  StanceEffortPeak peak;
  const size_t n = trajectory.samples.size();
  const int m = masses.size();
  if (n < 3) return peak;
  double effort[2][LegChain::kNumJoints];
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < LegChain::kNumJoints; ++j)
      effort[a][j] = robot.model.joints()[robot.model.jointIndex(robot.legs[a].jointNames()[j])].effort;
  }
  std::vector<Eigen::Vector3d> coms(3 * m), weight(m);
  auto fill = [&](size_t k) {
    const LowerBodySample& s = trajectory.samples[k];
    masses.linkComs(s.base, Eigen::Map<const Vector6d>(s.q.data()), Eigen::Map<const Vector6d>(s.q.data() + 6),
                    &coms[(k % 3) * m]);
  };
  fill(0);
  fill(1);
  const double inv_dt2 = 1.0 / (trajectory.dt * trajectory.dt);
  for (size_t k = 1; k + 1 < n; ++k) {
    fill(k + 1);
    const LowerBodySample& s = trajectory.samples[k];
    if (s.support == SupportPhase::kDouble) continue;
    const int st = s.support == SupportPhase::kLeft ? 0 : 1;
    const Eigen::Vector3d* prev = &coms[((k - 1) % 3) * m];
    const Eigen::Vector3d* cur = &coms[(k % 3) * m];
    const Eigen::Vector3d* next = &coms[((k + 1) % 3) * m];
    for (int i = 0; i < m; ++i)
      weight[i] = masses.masses()[i] * ((next[i] - 2.0 * cur[i] + prev[i]) * inv_dt2 + Eigen::Vector3d(0, 0, gravity));
    Eigen::Isometry3d poses[LegChain::kNumJoints];
    robot.legs[st].linkPoses(Eigen::Map<const Vector6d>(s.q.data() + 6 * st), poses);
    for (int j = 0; j < LegChain::kNumJoints; ++j) {
      if (!(effort[st][j] > 0.0)) continue;
      const Eigen::Vector3d p = s.base * poses[j].translation();
      const Eigen::Vector3d axis = s.base.linear() * (poses[j].linear() * robot.legs[st].axis(j));
      Eigen::Vector3d moment = Eigen::Vector3d::Zero();
      for (int i = 0; i < m; ++i) {
        // The links between joint j and the stance foot (segments st·6 + j .. st·6 + 5) are on the foot's side.
        const int seg = masses.segments()[i];
        if (seg >= 6 * st + j && seg < 6 * st + LegChain::kNumJoints) continue;
        moment += (cur[i] - p).cross(weight[i]);
      }
      const double tau = std::abs(axis.dot(moment));
      if (tau / effort[st][j] <= peak.ratio) continue;
      peak = {tau / effort[st][j], tau, trajectory.start_index + static_cast<int64_t>(k), st, j};
    }
  }
  return peak;
}

}  // namespace replan
