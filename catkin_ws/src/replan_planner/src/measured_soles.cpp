#include "replan_planner/measured_soles.h"

#include <tf2/exceptions.h>

#include <cmath>
#include <sstream>

#include "replan_planner/cloud_transform.h"

namespace replan {

const char* toString(SoleLookupStatus s) {
  switch (s) {
    case SoleLookupStatus::kOk:
      return "ok";
    case SoleLookupStatus::kNoTransform:
      return "no transform";
    case SoleLookupStatus::kStale:
      return "stale";
    case SoleLookupStatus::kBadTransform:
      return "bad transform";
    case SoleLookupStatus::kInvalidStance:
      return "not standing";
  }
  return "?";
}

SoleLookupStatus measuredStanceFromTf(const tf2::BufferCore& tf, const std::string& map_frame,
                                      const std::string sole_frames[2], const ros::Time& now, double max_age,
                                      const MeasuredStanceParameters& params, Footstep* left, Footstep* right,
                                      std::string* why) {
  Eigen::Isometry3d soles[2];
  for (int s = 0; s < 2; ++s) {
    geometry_msgs::TransformStamped t;
    try {
      // Time 0: the latest time tf holds for the whole chain (the simulator's base, robot_state_publisher's legs).
      t = tf.lookupTransform(map_frame, sole_frames[s], ros::Time(0));
    } catch (const tf2::TransformException& e) {
      *why = "no tf from '" + sole_frames[s] + "' to '" + map_frame + "' (" + e.what() + ")";
      return SoleLookupStatus::kNoTransform;
    }
    const double age = (now - t.header.stamp).toSec();
    if (!(std::abs(age) <= max_age)) {
      std::ostringstream os;
      os << "the latest tf of '" << sole_frames[s] << "' is " << age << " s old (at most " << max_age << ")";
      *why = os.str();
      return SoleLookupStatus::kStale;
    }
    std::string bad;
    if (!isometryFromMsg(t.transform, &soles[s], &bad)) {
      *why = "tf of '" + sole_frames[s] + "': " + bad;
      return SoleLookupStatus::kBadTransform;
    }
  }
  if (stanceFromSoles(soles[0], soles[1], params, left, right, why) != MeasuredStanceStatus::kOk)
    return SoleLookupStatus::kInvalidStance;
  return SoleLookupStatus::kOk;
}

}  // namespace replan
