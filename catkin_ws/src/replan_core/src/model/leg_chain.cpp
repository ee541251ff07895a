#include "replan_core/model/leg_chain.h"

namespace replan {

bool LegChain::build(const RobotModel& model, const std::string& base_link, const std::string& sole_frame,
                     const std::vector<std::string>& joint_names, std::string* error) {
  const int base = model.linkIndex(base_link);
  const int sole = model.linkIndex(sole_frame);
  if (base < 0 || sole < 0) {
    if (error) *error = "link '" + std::string(base < 0 ? base_link : sole_frame) + "' is not in the URDF";
    return false;
  }
  const std::vector<int> path = model.jointPath(base, sole);
  if (path.empty()) {
    if (error) *error = "'" + sole_frame + "' is not below '" + base_link + "' in the URDF";
    return false;
  }
  if (joint_names.size() != kNumJoints) {
    if (error) *error = "a leg needs exactly 6 joints, the config lists " + std::to_string(joint_names.size());
    return false;
  }
  joint_names_.clear();
  q_indices_.clear();
  child_links_.clear();
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  int n = 0;
  for (int ji : path) {
    const Joint& j = model.joints()[ji];
    acc = acc * j.origin;
    if (!j.actuated()) continue;
    if (n >= kNumJoints || j.name != joint_names[n]) {
      if (error)
        *error = "leg " + base_link + " -> " + sole_frame + ": URDF joint '" + j.name + "' at position " +
                 std::to_string(n) + " does not match the config's '" +
                 (n < kNumJoints ? joint_names[n] : std::string("(none)")) + "'";
      return false;
    }
    pre_[n] = acc;
    acc = Eigen::Isometry3d::Identity();
    axes_[n] = j.axis;
    prismatic_[n] = j.type == Joint::Type::kPrismatic;
    lower_[n] = j.lower;
    upper_[n] = j.upper;
    joint_names_.push_back(j.name);
    q_indices_.push_back(j.q_index);
    child_links_.push_back(j.child_link);
    ++n;
  }
  if (n != kNumJoints) {
    if (error)
      *error = "leg " + base_link + " -> " + sole_frame + " has " + std::to_string(n) + " actuated joints, not 6";
    return false;
  }
  tip_ = acc;
  sole_link_ = sole;
  return true;
}

Eigen::Isometry3d LegChain::forward(const Vector6d& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kNumJoints; ++i) {
    t = t * pre_[i];
    if (prismatic_[i]) {
      t.translation() += t.linear() * (axes_[i] * q[i]);
    } else {
      t.linear() = t.linear() * Eigen::AngleAxisd(q[i], axes_[i]).toRotationMatrix();
    }
  }
  return t * tip_;
}

Eigen::Isometry3d LegChain::forward(const Vector6d& q, Matrix6d* jacobian) const {
  Eigen::Vector3d origins[kNumJoints];
  Eigen::Vector3d axes_base[kNumJoints];
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kNumJoints; ++i) {
    t = t * pre_[i];
    origins[i] = t.translation();
    axes_base[i] = t.linear() * axes_[i];
    if (prismatic_[i]) {
      t.translation() += axes_base[i] * q[i];
    } else {
      t.linear() = t.linear() * Eigen::AngleAxisd(q[i], axes_[i]).toRotationMatrix();
    }
  }
  const Eigen::Isometry3d tip = t * tip_;
  for (int i = 0; i < kNumJoints; ++i) {
    if (prismatic_[i]) {
      jacobian->block<3, 1>(0, i) = axes_base[i];
      jacobian->block<3, 1>(3, i).setZero();
    } else {
      jacobian->block<3, 1>(0, i) = axes_base[i].cross(tip.translation() - origins[i]);
      jacobian->block<3, 1>(3, i) = axes_base[i];
    }
  }
  return tip;
}

void LegChain::linkPoses(const Vector6d& q, Eigen::Isometry3d poses[kNumJoints]) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kNumJoints; ++i) {
    t = t * pre_[i];
    if (prismatic_[i]) {
      t.translation() += t.linear() * (axes_[i] * q[i]);
    } else {
      t.linear() = t.linear() * Eigen::AngleAxisd(q[i], axes_[i]).toRotationMatrix();
    }
    poses[i] = t;
  }
}

bool LegChain::withinLimits(const Vector6d& q, double tol) const {
  for (int i = 0; i < kNumJoints; ++i)
    if (!(q[i] >= lower_[i] - tol && q[i] <= upper_[i] + tol)) return false;
  return true;
}

}  // namespace replan
