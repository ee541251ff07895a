/// @file
/// The ZMP of the whole multibody model, to measure how far the cart-table model is from the robot it plans for.
///
/// Every link with a mass is a point mass at its CoM. The links are grouped by the rigid segment that carries
/// them (the base with the fixed upper body, or the child of one leg joint), so that one leg FK per sample
/// places them all. The ZMP follows from central differences of the link CoMs:
///   p = Σ mᵢ ((z̈ᵢ + g) xᵢ − (zᵢ − z_floor) ẍᵢ) / Σ mᵢ (z̈ᵢ + g),
/// which leaves out the rotational inertia of the links about their own CoMs.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "replan_core/gait/lower_body_trajectory.h"
#include "replan_core/model/robot_config.h"

namespace replan {

class LinkMasses {
 public:
  /// Groups the massive links of `robot` by segment, with the upper body at its nominal posture.
  bool build(const Robot& robot, std::string* error);

  int size() const { return static_cast<int>(mass_.size()); }
  double totalMass() const { return total_mass_; }
  const std::vector<double>& masses() const { return mass_; }
  /// The segment that carries each massive link: -1 the base, else side * 6 + leg joint index (the link moves with
  /// that joint's child).
  const std::vector<int>& segments() const { return segment_; }

  /// World CoM of every massive link (out[0 .. size()-1]) for a base pose and leg joints. Real-time safe.
  void linkComs(const Eigen::Isometry3d& base, const Vector6d& q_left, const Vector6d& q_right,
                Eigen::Vector3d* out) const;
  /// Same, from the leg link poses in the base frame (LegChain::linkPoses of each leg). Real-time safe.
  void linkComs(const Eigen::Isometry3d& base, const Eigen::Isometry3d left[LegChain::kNumJoints],
                const Eigen::Isometry3d right[LegChain::kNumJoints], Eigen::Vector3d* out) const;
  /// Whole-body CoM from the output of linkComs(). Real-time safe.
  Eigen::Vector3d centerOfMass(const Eigen::Vector3d* link_coms) const;

 private:
  const Robot* robot_ = nullptr;
  std::vector<double> mass_;
  std::vector<int> segment_;          ///< -1 base, else side * 6 + leg joint index
  std::vector<Eigen::Vector3d> com_;  ///< link CoM in its segment frame
  double total_mass_ = 0.0;
};

/// Multibody ZMP on the floor plane z = floor_z from three consecutive samples (dt apart) of the link CoMs.
/// Real-time safe.
Eigen::Vector2d multibodyZmp(const std::vector<double>& masses, const Eigen::Vector3d* previous,
                             const Eigen::Vector3d* current, const Eigen::Vector3d* next, double dt,
                             double gravity = 9.81, double floor_z = 0.0);

/// Multibody ZMP of every sample of a trajectory; the first and last samples take their neighbour's value.
std::vector<Eigen::Vector2d> multibodyZmp(const LinkMasses& masses, const LowerBodyTrajectory& trajectory,
                                          double gravity = 9.81);

/// The largest stance-leg joint torque of a trajectory against the joint's URDF effort limit.
struct StanceEffortPeak {
  double ratio = 0.0;   ///< |τ| / effort limit (0: no single support, or no joint with a limit)
  double torque = 0.0;  ///< N m, |τ| there
  int64_t cycle = -1;   ///< absolute cycle of that sample
  int side = -1;        ///< the stance leg (Side)
  int joint = -1;       ///< chain index of the joint (0 .. 5)
};

/// Stance-leg joint torques of every single-support sample by point-mass inverse dynamics: each joint holds the
/// links on its far side from the stance foot against gravity and their accelerations (central differences of the
/// link CoMs), τⱼ = aⱼ · Σ (cᵢ − pⱼ) × mᵢ (c̈ᵢ + g ẑ), without the links' rotational inertia. Double support is left
/// out: how the two feet share the load is not determined by the motion. The first and last samples are skipped.
StanceEffortPeak stanceEffortPeak(const LinkMasses& masses, const Robot& robot, const LowerBodyTrajectory& trajectory,
                                  double gravity = 9.81);

}  // namespace replan
