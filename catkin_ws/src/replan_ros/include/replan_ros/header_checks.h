/// @file
/// The checks of a message header where it enters a node: frame_id, and a stamp that neither goes backwards nor
/// lies far in the future. One rule for every node; each says why it rejects.
#pragma once

#include <ros/time.h>
#include <std_msgs/Header.h>

#include <string>

namespace replan {

/// s: a stamp further ahead than this is garbage (it would make every later message "go backwards").
constexpr double kMaxStampFuture = 5.0;

/// The frame must be `frame_id`, and the stamp pass checkStamp. `last` is not updated: the caller stores the stamp
/// once the whole message is valid, so that a rejected message cannot make later valid ones look old.
bool checkHeader(const std_msgs::Header& h, const std::string& frame_id, const ros::Time* last, std::string* why);
/// The stamp must not go backwards from `last` (null or zero: no previous stamp) nor lie more than kMaxStampFuture
/// ahead of now. For messages whose frame is resolved through tf (point clouds).
bool checkStamp(const std_msgs::Header& h, const ros::Time* last, std::string* why);
/// The frame check of checkHeader alone: `frame` must be `frame_id`. An empty frame is refused like any other: a
/// message that names no frame cannot be told from garbage.
bool checkFrame(const std::string& frame, const std::string& frame_id, std::string* why);

}  // namespace replan
