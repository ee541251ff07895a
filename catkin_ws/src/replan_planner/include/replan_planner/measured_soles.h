/// @file
/// The stance the robot measures: its soles' poses in the map frame from tf (ROS types: part of replan_planner).
/// Like cloud_transform.h it takes a tf2::BufferCore, so that tests fill one by hand, and never waits.
#pragma once

#include <ros/time.h>
#include <tf2/buffer_core.h>

#include <string>

#include "replan_core/replanner/measured_stance.h"

namespace replan {

enum class SoleLookupStatus {
  kOk = 0,
  kNoTransform,    ///< tf has no path from a sole frame to the map frame (yet)
  kStale,          ///< the latest transform is older than the maximum age (or newer than now by more)
  kBadTransform,   ///< non-finite, or a quaternion that is not a unit one
  kInvalidStance,  ///< the soles do not stand flat on the floor, left of right (stanceFromSoles)
};
const char* toString(SoleLookupStatus s);

/// The latest poses of `sole_frames` (left, right) in `map_frame`, each at most `max_age` s older than `now`, and the
/// stance they measure. On failure returns why and leaves `left`, `right` unchanged.
SoleLookupStatus measuredStanceFromTf(const tf2::BufferCore& tf, const std::string& map_frame,
                                      const std::string sole_frames[2], const ros::Time& now, double max_age,
                                      const MeasuredStanceParameters& params, Footstep* left, Footstep* right,
                                      std::string* why);

}  // namespace replan
