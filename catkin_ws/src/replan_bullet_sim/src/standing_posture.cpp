#include "replan_bullet_sim/standing_posture.h"

#include "replan_core/gait/standing_posture.h"

namespace replan {
namespace sim {

bool standingPosture(const Robot& robot, const Pose2D& centre, Eigen::Isometry3d* base, Eigen::VectorXd* q,
                     std::string* error) {
  StandingPosture posture;
  std::string reason;
  if (!solveStandingPosture(robot, centre, &posture, &reason)) {
    if (error) *error = reason;
    return false;
  }
  *base = posture.base;
  *q = robot.composeConfiguration(posture.legs[0], posture.legs[1]);
  return true;
}

}  // namespace sim
}  // namespace replan
