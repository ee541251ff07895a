/// @file
/// φ_lower in the core: the lower-body motion, one sample per controller cycle, with its footsteps
/// and the checks the generator computed. ROS-free; the nodes convert it to replan_msgs.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

/// Which feet bear weight. Values match replan_msgs/LowerBodySample.
enum class SupportPhase : uint8_t { kDouble = 0, kLeft = 1, kRight = 2 };

/// One sample of φ_lower.
struct LowerBodySample {
  std::array<double, 12> q{};  ///< leg joints, left chain then right chain (Robot::legJointNames() order)
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< free-flyer (base_link) in the world
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();  ///< cart-table ZMP reference (z = floor)
  std::array<Eigen::Isometry3d, 2> feet{
      {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}};  ///< sole frames, by Side
  SupportPhase support = SupportPhase::kDouble;
  int step_index = -1;  ///< index into LowerBodyTrajectory::footsteps of the step in progress; -1 standing
};

/// Sample range of one step: the double support before it, then the swing.
struct StepTiming {
  int64_t double_support_begin = 0;  ///< absolute cycle index
  int64_t swing_begin = 0;           ///< lift-off
  int64_t swing_end = 0;             ///< touch-down (first double-support sample after the swing)
};

/// Quality checks returned with every trajectory.
struct GaitChecks {
  double min_zmp_margin = 0.0;               ///< m; smallest distance of the ZMP reference inside the support polygon
  int joint_limit_violations = 0;            ///< samples × joints outside the URDF limits
  int joint_velocity_violations = 0;         ///< samples × joints moving faster than their URDF velocity limit
  double max_joint_speed_ratio = 0.0;        ///< largest joint speed / its URDF velocity limit (1 = at the limit)
  double max_ik_residual = 0.0;              ///< m (position) / rad (orientation), the larger
  double max_multibody_zmp_deviation = 0.0;  ///< m; cart-table ZMP vs. the ZMP of all link masses
  /// m; smallest distance of that multibody ZMP inside the support polygon: what the robot itself would do.
  double min_multibody_zmp_margin = 0.0;
  /// m; smallest distance of the cart-table ZMP (CoM − zc/g·CoM'', what the planned CoM really implies) inside
  /// the support polygon. Smaller than min_zmp_margin by the preview tracking error.
  double min_cart_table_zmp_margin = 0.0;
  /// m; how far the CoM was from exact rest when the final blend onto rest began (the preview's leftover).
  double rest_blend_correction = 0.0;
  /// m; largest distance between the whole-body CoM (all link masses, after IK) and the planned CoM.
  double max_com_tracking_error = 0.0;
  /// Largest factor by which the generator stretched a new step's swing so that no joint moves faster than its URDF
  /// limit (1: none stretched; at most GaitParameters::max_swing_slowdown), and how many swings it stretched.
  double max_swing_slowdown = 1.0;
  int slowed_swings = 0;
};

struct LowerBodyTrajectory {
  int64_t start_index = 0;  ///< k₀: absolute controller cycle of samples[0]
  double dt = 0.005;        ///< s
  std::vector<LowerBodySample> samples;
  /// footsteps[0] and [1] are the initial stance (left, right); footsteps[i+2] is the i-th step taken.
  std::vector<Footstep> footsteps;
  std::vector<StepTiming> timing;  ///< one entry per step taken (footsteps.size() - 2)
  GaitChecks checks;

  int64_t endIndex() const { return start_index + static_cast<int64_t>(samples.size()); }
  bool contains(int64_t k) const { return k >= start_index && k < endIndex(); }
  const LowerBodySample& at(int64_t k) const { return samples[static_cast<size_t>(k - start_index)]; }
};

}  // namespace replan
