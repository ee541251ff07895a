#include "replan_ros/header_checks.h"

namespace replan {

bool checkFrame(const std::string& frame, const std::string& frame_id, std::string* why) {
  if (frame == frame_id) return true;
  *why = "frame_id '" + frame + "' is not '" + frame_id + "'";
  return false;
}

bool checkHeader(const std_msgs::Header& h, const std::string& frame_id, const ros::Time* last, std::string* why) {
  return checkFrame(h.frame_id, frame_id, why) && checkStamp(h, last, why);
}

bool checkStamp(const std_msgs::Header& h, const ros::Time* last, std::string* why) {
  if (last && !last->isZero() && h.stamp < *last) {
    *why = "stamp goes backwards (" + std::to_string((*last - h.stamp).toSec()) + " s)";
    return false;
  }
  const ros::Time now = ros::Time::now();
  if (!now.isZero() && h.stamp > now + ros::Duration(kMaxStampFuture)) {
    *why = "stamp " + std::to_string((h.stamp - now).toSec()) + " s in the future";
    return false;
  }
  return true;
}

}  // namespace replan
