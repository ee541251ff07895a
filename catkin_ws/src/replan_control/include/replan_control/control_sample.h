/// @file
/// Plain, fixed-size data the 200 Hz loop works on: one buffered φ_lower sample, the command sent to the
/// robot and the measured state fed to a stabilizer. No member allocates, so copies are real-time safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>

namespace replan {
namespace control {

/// Number of leg joints in a φ_lower sample (two six-joint chains, left then right).
constexpr int kLegJoints = 12;
/// Upper bound on the robot's actuated joints; the command is a fixed-size array so the loop never allocates.
constexpr int kMaxJoints = 64;

/// One buffered sample of φ_lower, with the feed-forward joint velocity the buffer derives from it.
struct ControlSample {
  std::array<double, kLegJoints> q{};                       ///< rad, Robot::legJointNames() order
  std::array<double, kLegJoints> v{};                       ///< rad/s, finite differences of the buffer
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  ///< free-flyer, map frame
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();
  uint8_t support = 0;         ///< replan::SupportPhase value (0 double, 1 left, 2 right)
  int32_t step_index = -1;     ///< step in progress, -1 while standing
  uint32_t trajectory_id = 0;  ///< n of the trajectory this sample came from (0: the initial posture)
};

/// The leg joint (index into ControlSample::q) whose position differs most between `a` and `b`, and that difference
/// in rad (`gap`). The continuity rule of a trajectory spliced at k0: the server's validator and the controller's
/// own guard both measure the jump with it, each against its own tolerance. Real-time safe.
inline int largestJointGap(const ControlSample& a, const ControlSample& b, double* gap) {
  int worst = 0;
  *gap = 0.0;
  for (int j = 0; j < kLegJoints; ++j) {
    const double d = std::abs(a.q[static_cast<size_t>(j)] - b.q[static_cast<size_t>(j)]);
    if (d > *gap) {
      *gap = d;
      worst = j;
    }
  }
  return worst;
}

/// q = [x, q_lower, q_upper] of one cycle, for every actuated joint in RobotModel order.
struct JointCommandData {
  int64_t cycle = -1;  ///< k; -1 before the start signal
  /// ns on the loop's clock (CycleClock): the cycle's deadline, the instant the command is meant to act at
  int64_t deadline_ns = 0;
  int num_joints = 0;
  std::array<double, kMaxJoints> position{};
  std::array<double, kMaxJoints> velocity{};
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();
  uint8_t support = 0;
  int32_t step_index = -1;
};

/// What the robot measures (replan_msgs/MeasuredState), for a stabilizer.
struct MeasuredStateData {
  int64_t stamp_ns = 0;  ///< CLOCK_MONOTONIC time of reception
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();
  double left_normal_force = 0.0;   ///< N
  double right_normal_force = 0.0;  ///< N
};

}  // namespace control
}  // namespace replan
