// The trajectory audit node (thin): mirrors the tracked obstacles in an OccupancyMap as the planner does, and runs
// replan_core's TrajectoryAudit on every trajectory the planner emits. For replayed runs and system tests.
//
// Topics (relative, run it in the /replan namespace):
//   in:  obstacles_3d (Obstacles3D), planner/trajectory (LowerBodyTrajectory)
//   out: audit/summary (std_msgs/String, latched): JSON {"checked": n, "obstacles": n, "obstacle_frames_rejected": n,
//        "verdicts": {verdict: count}, "failures": [...]}
// Parameters: ~robot, ~frame_id, ~resolution (m, as the planner's), ~period (s between collision samples),
//   ~splice_joint_tolerance (rad), ~splice_base_tolerance (m), ~rest_base_tolerance (m), ~max_joint_step (rad),
//   ~max_base_step (m).
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/Obstacles3D.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <limits>
#include <sstream>

#include "replan_core/environment/world_update.h"
#include "replan_core/replanner/trajectory_audit.h"
#include "replan_ros/geometry_conversions.h"
#include "replan_ros/header_checks.h"
#include "replan_ros/obstacle_conversions.h"
#include "replan_ros/ros_log_sink.h"

namespace replan {
namespace {

constexpr AuditVerdict kVerdicts[] = {
    AuditVerdict::kOk,           AuditVerdict::kMalformed,          AuditVerdict::kCollides,
    AuditVerdict::kJump,         AuditVerdict::kStepIndexBackwards, AuditVerdict::kRewritesPast,
    AuditVerdict::kDiscontinuous};
constexpr size_t kMaxFailuresListed = 20;
// The audit checks trajectories against the world; it has no use for the planner's teleport warnings.
constexpr double kNoTeleportCheck = std::numeric_limits<double>::infinity();

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += (c == '\n') ? ' ' : c;
  }
  return out + "\"";
}

class TrajectoryAuditNode {
 public:
  bool init() {
    installRosLogSink();
    std::string robot_name, error;
    pnh_.param<std::string>("robot", robot_name, "hrp2c");
    pnh_.param<std::string>("frame_id", frame_id_, "map");
    OccupancyMapParameters mp;
    pnh_.param("resolution", mp.resolution, mp.resolution);
    TrajectoryAuditParameters ap;
    pnh_.param("period", ap.period, ap.period);
    pnh_.param("splice_joint_tolerance", ap.splice_joint_tolerance, ap.splice_joint_tolerance);
    pnh_.param("splice_base_tolerance", ap.splice_base_tolerance, ap.splice_base_tolerance);
    pnh_.param("rest_base_tolerance", ap.rest_base_tolerance, ap.rest_base_tolerance);
    pnh_.param("splice_base_turn_tolerance", ap.splice_base_turn_tolerance, ap.splice_base_turn_tolerance);
    pnh_.param("rest_base_turn_tolerance", ap.rest_base_turn_tolerance, ap.rest_base_turn_tolerance);
    pnh_.param("max_joint_step", ap.max_joint_step, ap.max_joint_step);
    pnh_.param("max_base_step", ap.max_base_step, ap.max_base_step);
    ROS_INFO(
        "trajectory_audit: ~robot = %s, ~frame_id = %s, ~resolution = %.3f m, ~period = %.4f s, "
        "~splice_joint_tolerance = %.3f rad, ~splice_base_tolerance = %.3f m, ~rest_base_tolerance = %.3f m, "
        "~splice_base_turn_tolerance = %.3f rad, ~rest_base_turn_tolerance = %.3f rad, "
        "~max_joint_step = %.3f rad, ~max_base_step = %.3f m",
        robot_name.c_str(), frame_id_.c_str(), mp.resolution, ap.period, ap.splice_joint_tolerance,
        ap.splice_base_tolerance, ap.rest_base_tolerance, ap.splice_base_turn_tolerance, ap.rest_base_turn_tolerance,
        ap.max_joint_step, ap.max_base_step);
    if (!mp.validate(&error) || !ap.validate(&error)) {
      ROS_FATAL("trajectory_audit: %s", error.c_str());
      return false;
    }
    robot_ = loadRobotShared(robot_name, &error);
    auto bodies = std::make_shared<RobotBodies>();
    if (!robot_ || !RobotBodies::fromRobot(robot_, bodies.get(), &error)) {
      ROS_FATAL("trajectory_audit: %s", error.c_str());
      return false;
    }
    joint_names_ = robot_->legJointNames();
    map_ = std::make_unique<OccupancyMap>(mp);
    audit_ = std::make_unique<TrajectoryAudit>(bodies, ap);
    summary_pub_ = nh_.advertise<std_msgs::String>("audit/summary", 1, true);
    obstacles_sub_ = nh_.subscribe("obstacles_3d", 20, &TrajectoryAuditNode::onObstacles, this);
    trajectory_sub_ = nh_.subscribe("planner/trajectory", 20, &TrajectoryAuditNode::onTrajectory, this);
    publishSummary();
    return true;
  }

 private:
  /// The planner's rule (applyObstacleFrame): a frame is taken whole or dropped whole, so that the audit and the
  /// planner agree about the world.
  void onObstacles(const replan_msgs::Obstacles3D::ConstPtr& msg) {
    std::string why;
    ObstacleFrame frame;
    if (checkHeader(msg->header, frame_id_, &last_obstacles_stamp_, &why) && obstacleFrameFromMsg(*msg, &frame, &why)) {
      const ObstacleFrameResult r = applyObstacleFrame(frame, kNoTeleportCheck, map_.get());
      if (r.status == MapStatus::kOk) {
        last_obstacles_stamp_ = msg->header.stamp;
        for (const UnplacedObstacle& u : r.unplaced)
          ROS_WARN_THROTTLE(1.0, "trajectory_audit: obstacle '%s' not placed: %s", u.id.c_str(), u.error.c_str());
        return;
      }
      why = r.error;
    }
    ++frames_rejected_;
    ROS_WARN_THROTTLE(1.0, "trajectory_audit: obstacles_3d frame rejected: %s (%lu so far)", why.c_str(),
                      static_cast<unsigned long>(frames_rejected_));
  }

  bool fromMsg(const replan_msgs::LowerBodyTrajectory& msg, LowerBodyTrajectory* t, std::string* why) const {
    if (msg.header.frame_id != frame_id_ || msg.joint_names != joint_names_) {
      *why = "frame or joint names differ from the robot's";
      return false;
    }
    t->start_index = msg.start_index;
    t->dt = msg.dt;
    t->samples.resize(msg.samples.size());
    for (size_t i = 0; i < msg.samples.size(); ++i) {
      const replan_msgs::LowerBodySample& m = msg.samples[i];
      LowerBodySample& s = t->samples[i];
      if (m.leg_positions.size() != s.q.size()) {
        *why = "sample " + std::to_string(i) + " has " + std::to_string(m.leg_positions.size()) + " leg positions";
        return false;
      }
      std::copy(m.leg_positions.begin(), m.leg_positions.end(), s.q.begin());
      ObstaclePose base;
      if (!poseFromMsg(m.base_pose, &base, why)) {
        *why = "sample " + std::to_string(i) + " base: " + *why;
        return false;
      }
      s.base = base.isometry();
      s.com = fromPointMsg(m.com);
      s.zmp = fromPointMsg(m.zmp);
      s.support = static_cast<SupportPhase>(m.support);
      s.step_index = m.step_index;
    }
    return true;
  }

  void onTrajectory(const replan_msgs::LowerBodyTrajectory::ConstPtr& msg) {
    LowerBodyTrajectory t;
    std::string why;
    AuditResult r;
    if (fromMsg(*msg, &t, &why)) {
      r = audit_->check(t, *map_);
    } else {
      r = {AuditVerdict::kMalformed, why};
      ++unreadable_;
    }
    if (r.verdict == AuditVerdict::kOk) {
      ROS_INFO("trajectory_audit: trajectory %u (k0=%ld, %zu samples): ok", msg->id,
               static_cast<long>(msg->start_index), msg->samples.size());
    } else {
      ROS_WARN("trajectory_audit: trajectory %u (k0=%ld): %s: %s", msg->id, static_cast<long>(msg->start_index),
               toString(r.verdict), r.detail.c_str());
      if (failures_.size() < kMaxFailuresListed)
        failures_.push_back("trajectory " + std::to_string(msg->id) + ": " + toString(r.verdict) + ": " + r.detail);
    }
    publishSummary();
  }

  void publishSummary() {
    std::ostringstream os;
    os << "{\"checked\": " << audit_->checked() + unreadable_ << ", \"obstacles\": " << map_->obstacleIds().size()
       << ", \"obstacle_frames_rejected\": " << frames_rejected_ << ", \"verdicts\": {";
    for (size_t i = 0; i < std::size(kVerdicts); ++i) {
      const uint64_t n = audit_->failures(kVerdicts[i]) + (kVerdicts[i] == AuditVerdict::kMalformed ? unreadable_ : 0);
      os << (i ? ", " : "") << jsonString(toString(kVerdicts[i])) << ": " << n;
    }
    os << "}, \"failures\": [";
    for (size_t i = 0; i < failures_.size(); ++i) os << (i ? ", " : "") << jsonString(failures_[i]);
    os << "]}";
    std_msgs::String s;
    s.data = os.str();
    summary_pub_.publish(s);
  }

  ros::NodeHandle nh_, pnh_{"~"};
  std::string frame_id_;
  std::shared_ptr<const Robot> robot_;
  std::vector<std::string> joint_names_;
  std::unique_ptr<OccupancyMap> map_;
  std::unique_ptr<TrajectoryAudit> audit_;
  ros::Publisher summary_pub_;
  ros::Subscriber obstacles_sub_, trajectory_sub_;
  ros::Time last_obstacles_stamp_;
  uint64_t unreadable_ = 0, frames_rejected_ = 0;
  std::vector<std::string> failures_;
};

}  // namespace
}  // namespace replan

int main(int argc, char** argv) {
  ros::init(argc, argv, "trajectory_audit");
  replan::TrajectoryAuditNode node;
  if (!node.init()) return 1;
  ros::spin();
  return 0;
}
