#include "replan_control/standing_posture.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace replan {
namespace control {

double solveLegIk(const LegChain& leg, const Eigen::Isometry3d& target, Vector6d* q) {
  constexpr int kIterations = 200;
  constexpr double kDamping = 1e-2;
  double residual = 1e9;
  for (int it = 0; it < kIterations; ++it) {
    Matrix6d jacobian;
    const Eigen::Isometry3d sole = leg.forward(*q, &jacobian);
    Vector6d error;
    error.head<3>() = target.translation() - sole.translation();
    const Eigen::AngleAxisd rotation(target.linear() * sole.linear().transpose());
    error.tail<3>() = rotation.angle() * rotation.axis();
    residual = std::max(error.head<3>().norm(), error.tail<3>().norm());
    if (residual < 1e-9) break;
    const Matrix6d jjt = jacobian * jacobian.transpose() + kDamping * kDamping * Matrix6d::Identity();
    *q += jacobian.transpose() * jjt.ldlt().solve(error);
  }
  return residual;
}

bool standingSample(const Robot& robot, const Pose2D& centre, ControlSample* sample, std::string* error) {
  const RobotConfig& config = robot.config;
  Eigen::Isometry3d soles[2];
  for (int s = 0; s < 2; ++s) {
    Pose2D offset(0.0, sideSign(static_cast<Side>(s)) * 0.5 * config.feet_separation, 0.0);
    soles[s] = centre.compose(offset).toIsometry(0.0);
  }
  Eigen::Isometry3d base = centre.toIsometry(config.standing_waist_height);
  // Bent-knee start: every joint halfway to the middle of its range, so IK does not start at a singularity.
  Vector6d q[2];
  for (int s = 0; s < 2; ++s) {
    const LegChain& leg = robot.legs[s];
    for (int i = 0; i < 6; ++i) q[s][i] = std::clamp(0.5 * (leg.lower()[i] + leg.upper()[i]), -0.5, 0.5);
  }
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  std::vector<Eigen::Isometry3d> link_poses;
  for (int pass = 0; pass < 8; ++pass) {
    for (int s = 0; s < 2; ++s) {
      const double residual = solveLegIk(robot.legs[s], base.inverse() * soles[s], &q[s]);
      if (!(residual < 1e-6)) {
        *error = std::string("standing IK of the ") + sideName(static_cast<Side>(s)) + " leg did not converge (" +
                 std::to_string(residual) + ")";
        return false;
      }
    }
    robot.model.forwardKinematics(base, robot.composeConfiguration(q[0], q[1]), &link_poses);
    com = robot.model.centerOfMass(link_poses);
    const Eigen::Vector2d shift = centre.position() - com.head<2>();
    if (shift.norm() < 1e-6) break;
    base.translation().head<2>() += shift;
  }
  for (int s = 0; s < 2; ++s) {
    if (!robot.legs[s].withinLimits(q[s], 1e-9)) {
      *error = std::string("standing posture of the ") + sideName(static_cast<Side>(s)) + " leg is out of its limits";
      return false;
    }
  }
  ControlSample out;
  for (int i = 0; i < 6; ++i) {
    out.q[i] = q[0][i];
    out.q[6 + i] = q[1][i];
  }
  out.base_position = base.translation();
  out.base_orientation = Eigen::Quaterniond(base.linear());
  out.com = com;
  out.zmp = Eigen::Vector3d(com.x(), com.y(), 0.0);
  out.support = 0;
  out.step_index = -1;
  out.trajectory_id = 0;
  *sample = out;
  return true;
}

}  // namespace control
}  // namespace replan
