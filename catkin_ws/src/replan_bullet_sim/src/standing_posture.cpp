#include "replan_bullet_sim/standing_posture.h"

namespace replan {
namespace sim {

bool solveLegIk(const LegChain& leg, const Eigen::Isometry3d& sole_in_base, Vector6d* q, std::string* error) {
  Vector6d x = 0.5 * (leg.lower() + leg.upper());
  Matrix6d jac;
  double residual = 1e9;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Isometry3d t = leg.forward(x, &jac);
    Vector6d e;
    e.head<3>() = sole_in_base.translation() - t.translation();
    const Eigen::AngleAxisd aa(sole_in_base.linear() * t.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    residual = e.cwiseAbs().maxCoeff();
    if (residual < 1e-9) break;
    const double lambda = 1e-4;
    const Vector6d dx = jac.transpose() * (jac * jac.transpose() + lambda * Matrix6d::Identity()).ldlt().solve(e);
    x += dx;
  }
  if (residual > 1e-6) {
    if (error) *error = "leg IK did not converge (residual " + std::to_string(residual) + ")";
    return false;
  }
  if (!leg.withinLimits(x, 1e-9)) {
    if (error) *error = "leg IK solution outside the joint limits";
    return false;
  }
  *q = x;
  return true;
}

bool standingPosture(const Robot& robot, const Pose2D& centre, Eigen::Isometry3d* base, Eigen::VectorXd* q,
                     std::string* error) {
  *base = centre.toIsometry(robot.config.standing_waist_height);
  Vector6d legs[2];
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Pose2D foot = centre.compose(Pose2D(0.0, sideSign(side) * 0.5 * robot.config.feet_separation, 0.0));
    if (!solveLegIk(robot.leg(side), base->inverse() * foot.toIsometry(0.0), &legs[s], error)) {
      if (error) *error = std::string(sideName(side)) + " " + *error;
      return false;
    }
  }
  *q = robot.composeConfiguration(legs[0], legs[1]);
  return true;
}

}  // namespace sim
}  // namespace replan
