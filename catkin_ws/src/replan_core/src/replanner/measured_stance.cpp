#include "replan_core/replanner/measured_stance.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/planner/footstep_planner.h"

namespace replan {

namespace {
// Orthonormality of a rotation built from a quaternion of norm 1 ± kQuaternionNormTolerance (what the other inputs
// accept): its columns' norms are the quaternion's squared, so off by twice the tolerance at most.
constexpr double kRotationTolerance = 2.0 * kQuaternionNormTolerance;
}  // namespace

const ParameterTable<MeasuredStanceParameters>& MeasuredStanceParameters::parameterTable() {
  using P = MeasuredStanceParameters;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"max_sole_height", &P::max_sole_height, R::closed(1e-3, 1.0), "m",
       "a sole higher above the floor (z = 0) is not standing on it"},
      {"max_sole_tilt", &P::max_sole_tilt, R::closed(1e-3, 1.5), "rad",
       "a sole tilted more than this is not flat on the floor"},
  };
  return table;
}

bool MeasuredStanceParameters::validate(std::string* error) const {
  return validateTable(parameterTable(), *this, "measured stance", error);
}

const char* toString(MeasuredStanceStatus s) {
  switch (s) {
    case MeasuredStanceStatus::kOk:
      return "ok";
    case MeasuredStanceStatus::kNonFinite:
      return "not finite";
    case MeasuredStanceStatus::kNotRotation:
      return "not a rotation";
    case MeasuredStanceStatus::kOffTheFloor:
      return "a sole off the floor";
    case MeasuredStanceStatus::kTilted:
      return "a sole not flat";
    case MeasuredStanceStatus::kFeetSwapped:
      return "feet swapped";
  }
  return "?";
}

MeasuredStanceStatus stanceFromSoles(const Eigen::Isometry3d& left_sole, const Eigen::Isometry3d& right_sole,
                                     const MeasuredStanceParameters& params, Footstep* left, Footstep* right,
                                     std::string* why) {
  const Eigen::Isometry3d* soles[2] = {&left_sole, &right_sole};
  Footstep feet[2];
  for (int s = 0; s < 2; ++s) {
    const Eigen::Isometry3d& p = *soles[s];
    const char* name = sideName(static_cast<Side>(s));
    std::ostringstream os;
    if (!p.matrix().allFinite()) {
      if (why) *why = std::string("the ") + name + " sole's pose is not finite";
      return MeasuredStanceStatus::kNonFinite;
    }
    const Eigen::Matrix3d r = p.linear();
    if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kRotationTolerance)) {
      if (why) *why = std::string("the ") + name + " sole's rotation is not orthonormal";
      return MeasuredStanceStatus::kNotRotation;
    }
    const double z = p.translation().z();
    if (std::abs(z) > params.max_sole_height) {
      os << "the " << name << " sole is " << z << " m off the floor (at most " << params.max_sole_height << ")";
      if (why) *why = os.str();
      return MeasuredStanceStatus::kOffTheFloor;
    }
    const double tilt = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
    if (tilt > params.max_sole_tilt) {
      os << "the " << name << " sole is tilted " << tilt << " rad (at most " << params.max_sole_tilt << ")";
      if (why) *why = os.str();
      return MeasuredStanceStatus::kTilted;
    }
    // The heading of the sole's x axis on the floor: defined, since the sole is nearly flat.
    feet[s].side = static_cast<Side>(s);
    feet[s].pose = Pose2D(p.translation().x(), p.translation().y(), std::atan2(r(1, 0), r(0, 0)));
  }
  if (!(feet[0].pose.relative(feet[1].pose).y < 0.0)) {
    if (why) *why = "the right sole is not on the right of the left one";
    return MeasuredStanceStatus::kFeetSwapped;
  }
  feet[0].apex_height = left->apex_height;
  feet[1].apex_height = right->apex_height;
  *left = feet[0];
  *right = feet[1];
  return MeasuredStanceStatus::kOk;
}

void reanchoredStance(const Footstep& model_left, const Footstep& model_right, const Footstep& measured_left,
                      const Footstep& measured_right, Footstep* left, Footstep* right) {
  const Pose2D model = feetCentre(model_left, model_right);
  const Pose2D measured = feetCentre(measured_left, measured_right);
  *left = model_left;
  *right = model_right;
  left->pose = measured.compose(model.relative(model_left.pose));
  right->pose = measured.compose(model.relative(model_right.pose));
}

StanceOffset stanceOffset(const Footstep& model_left, const Footstep& model_right, const Footstep& measured_left,
                          const Footstep& measured_right) {
  const Pose2D model = feetCentre(model_left, model_right);
  const Pose2D measured = feetCentre(measured_left, measured_right);
  StanceOffset o;
  o.xy = std::hypot(measured.x - model.x, measured.y - model.y);
  o.yaw = std::abs(wrapAngle(measured.yaw - model.yaw));
  Footstep l, r;
  reanchoredStance(model_left, model_right, measured_left, measured_right, &l, &r);
  o.feet_mismatch = std::max((l.pose.position() - measured_left.pose.position()).norm(),
                             (r.pose.position() - measured_right.pose.position()).norm());
  return o;
}

}  // namespace replan
