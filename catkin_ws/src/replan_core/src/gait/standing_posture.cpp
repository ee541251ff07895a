#include "replan_core/gait/standing_posture.h"

#include <vector>

#include "replan_core/gait/leg_ik.h"

namespace replan {

bool solveStandingPosture(const Robot& robot, const Pose2D& centre, StandingPosture* posture, std::string* error) {
  const RobotConfig& config = robot.config;
  LegIk ik[2];
  Eigen::Isometry3d soles[2];
  for (int s = 0; s < 2; ++s) {
    if (!ik[s].build(robot.legs[s], error)) return false;
    soles[s] =
        centre.compose(Pose2D(0.0, sideSign(static_cast<Side>(s)) * 0.5 * config.feet_separation, 0.0)).toIsometry(0.0);
  }
  StandingPosture out;
  out.base = centre.toIsometry(config.standing_waist_height);
  std::vector<Eigen::Isometry3d> link_poses;
  // The CoM depends on the posture and the posture on where the base is: a few fixed-point rounds converge
  // because moving the base by d moves the CoM by less than d (the feet stay put).
  for (int round = 0; round < 8; ++round) {
    for (int s = 0; s < 2; ++s) {
      double residual = 0.0;
      const Eigen::Isometry3d target = out.base.inverse() * soles[s];
      const bool ok = round == 0 ? ik[s].solveGlobal(target, &out.legs[s], &residual)
                                 : ik[s].solve(target, &out.legs[s], &residual);
      if (!ok) {
        *error = std::string("standing IK of the ") + sideName(static_cast<Side>(s)) + " leg did not converge (" +
                 std::to_string(residual) + ")";
        return false;
      }
    }
    robot.model.forwardKinematics(out.base, robot.composeConfiguration(out.legs[0], out.legs[1]), &link_poses);
    out.com = robot.model.centerOfMass(link_poses);
    const Eigen::Vector2d shift = centre.position() - out.com.head<2>();
    if (shift.norm() < 1e-7) break;
    out.base.translation().head<2>() += shift;
  }
  for (int s = 0; s < 2; ++s) {
    if (!robot.legs[s].withinLimits(out.legs[s], 1e-9)) {
      *error = std::string("standing posture of the ") + sideName(static_cast<Side>(s)) + " leg is out of its limits";
      return false;
    }
  }
  *posture = out;
  return true;
}

}  // namespace replan
