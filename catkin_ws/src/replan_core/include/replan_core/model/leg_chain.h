/// @file
/// A leg as a serial chain from the base link to the sole frame, with forward kinematics and the
/// geometric Jacobian. Axes, order and offsets come from the URDF; no model is assumed.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "replan_core/model/robot_model.h"

namespace replan {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class LegChain {
 public:
  static constexpr int kNumJoints = 6;

  LegChain() = default;
  /// Builds the chain base_link → sole_frame. `joint_names` must list exactly the six actuated joints on that path,
  /// in order from the base; returns false with a reason otherwise.
  bool build(const RobotModel& model, const std::string& base_link, const std::string& sole_frame,
             const std::vector<std::string>& joint_names, std::string* error);

  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index of each chain joint in the model's actuated-joint vector.
  const std::vector<int>& qIndices() const { return q_indices_; }
  /// Index into model.links() of the link each chain joint moves, and of the sole frame.
  const std::vector<int>& childLinks() const { return child_links_; }
  int soleLink() const { return sole_link_; }
  const Vector6d& lower() const { return lower_; }
  const Vector6d& upper() const { return upper_; }
  /// Joint axes in their joint frames (unit).
  const Eigen::Vector3d& axis(int i) const { return axes_[i]; }
  bool prismatic(int i) const { return prismatic_[i]; }
  /// Fixed transform from the previous joint's moving frame (the base for i = 0) to joint i's frame.
  const Eigen::Isometry3d& preTransform(int i) const { return pre_[i]; }
  /// Fixed transform from the last joint's moving frame to the sole frame.
  const Eigen::Isometry3d& tipTransform() const { return tip_; }

  /// Sole pose in the base frame. Real-time safe: no allocation.
  Eigen::Isometry3d forward(const Vector6d& q) const;
  /// Sole pose and the 6×6 geometric Jacobian (rows: linear then angular velocity of the sole, base frame).
  /// Real-time safe.
  Eigen::Isometry3d forward(const Vector6d& q, Matrix6d* jacobian) const;
  /// Pose of every chain link (child of joint i) in the base frame, for swept volumes and multibody sums.
  void linkPoses(const Vector6d& q, Eigen::Isometry3d poses[kNumJoints]) const;
  /// True when every q_i lies within [lower_i - tol, upper_i + tol].
  bool withinLimits(const Vector6d& q, double tol = 0.0) const;

 private:
  std::vector<std::string> joint_names_;
  std::vector<int> q_indices_;
  std::vector<int> child_links_;
  int sole_link_ = -1;
  // pre_[i]: fixed transform from the previous joint's moving frame (or base) to joint i's frame.
  Eigen::Isometry3d pre_[kNumJoints];
  Eigen::Vector3d axes_[kNumJoints];
  bool prismatic_[kNumJoints] = {false, false, false, false, false, false};
  Eigen::Isometry3d tip_ = Eigen::Isometry3d::Identity();  ///< last joint's moving frame → sole frame
  Vector6d lower_ = Vector6d::Zero();
  Vector6d upper_ = Vector6d::Zero();
};

}  // namespace replan
