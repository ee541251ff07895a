#include "replan_control/standing_posture.h"

#include "replan_core/gait/standing_posture.h"

namespace replan {
namespace control {

bool standingSample(const Robot& robot, const Pose2D& centre, ControlSample* sample, std::string* error) {
  StandingPosture posture;
  if (!solveStandingPosture(robot, centre, &posture, error)) return false;
  ControlSample out;
  for (int i = 0; i < 6; ++i) {
    out.q[i] = posture.legs[0][i];
    out.q[6 + i] = posture.legs[1][i];
  }
  out.base_position = posture.base.translation();
  out.base_orientation = Eigen::Quaterniond(posture.base.linear());
  out.com = posture.com;
  out.zmp = Eigen::Vector3d(posture.com.x(), posture.com.y(), 0.0);
  out.support = 0;
  out.step_index = -1;
  out.trajectory_id = 0;
  *sample = out;
  return true;
}

}  // namespace control
}  // namespace replan
