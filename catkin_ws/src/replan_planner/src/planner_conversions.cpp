#include "replan_planner/planner_conversions.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>

#include "replan_ros/geometry_conversions.h"

namespace replan {

namespace {
constexpr double kMaxGoalTilt = 0.1;  // rad: a goal orientation must be (nearly) a rotation about z
bool finite(double v) { return std::isfinite(v); }
}  // namespace

bool goalFromPoseMsg(const geometry_msgs::Pose& p, Pose2D* goal, std::string* why) {
  ObstaclePose pose;
  if (!poseFromMsg(p, &pose, why)) {
    *why = "goal: " + *why;
    return false;
  }
  const Eigen::Matrix3d r = pose.isometry().linear();
  const double tilt = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
  if (tilt > kMaxGoalTilt) {
    *why = "goal: orientation tilted " + std::to_string(tilt) + " rad from vertical";
    return false;
  }
  *goal = Pose2D(p.position.x, p.position.y, std::atan2(r(1, 0), r(0, 0)));
  return true;
}

bool goalFromMsg(const replan_msgs::Goal& g, Pose2D* goal, std::string* why) {
  if (!finite(g.x) || !finite(g.y) || !finite(g.yaw) || !finite(g.tolerance_xy) || !finite(g.tolerance_yaw)) {
    *why = "goal: non-finite value";
    return false;
  }
  if (g.tolerance_xy < 0.0 || g.tolerance_yaw < 0.0) {
    *why = "goal: negative tolerance";
    return false;
  }
  *goal = Pose2D(g.x, g.y, wrapAngle(g.yaw));
  return true;
}

bool pointsFromCloud(const sensor_msgs::PointCloud2& c, std::vector<Eigen::Vector3d>* points, std::string* why) {
  points->clear();
  bool has[3] = {false, false, false};
  for (const auto& f : c.fields) {
    for (int i = 0; i < 3; ++i) {
      if (f.name == std::string(1, "xyz"[i])) {
        if (f.datatype != sensor_msgs::PointField::FLOAT32) {
          *why = "cloud field '" + f.name + "' is not float32";
          return false;
        }
        has[i] = true;
      }
    }
  }
  if (!has[0] || !has[1] || !has[2]) {
    *why = "cloud without x, y, z fields";
    return false;
  }
  if (static_cast<size_t>(c.row_step) * c.height > c.data.size() || c.point_step * c.width > c.row_step) {
    *why = "cloud data shorter than its declared size";
    return false;
  }
  points->reserve(static_cast<size_t>(c.width) * c.height);
  for (sensor_msgs::PointCloud2ConstIterator<float> x(c, "x"), y(c, "y"), z(c, "z"); x != x.end(); ++x, ++y, ++z) {
    points->emplace_back(*x, *y, *z);
  }
  return true;
}

void trajectoryToMsg(const LowerBodyTrajectory& t, uint32_t id, const std::vector<std::string>& joint_names,
                     const std::string& frame_id, const ros::Time& stamp, replan_msgs::LowerBodyTrajectory* msg) {
  msg->header.frame_id = frame_id;
  msg->header.stamp = stamp;
  msg->id = id;
  msg->start_index = t.start_index;
  msg->dt = t.dt;
  msg->joint_names = joint_names;
  msg->samples.resize(t.samples.size());
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const LowerBodySample& s = t.samples[i];
    replan_msgs::LowerBodySample& m = msg->samples[i];
    m.leg_positions.assign(s.q.begin(), s.q.end());
    m.base_pose = toPoseMsg(s.base);
    m.com = toPointMsg(s.com);
    m.zmp = toPointMsg(s.zmp);
    m.support = static_cast<uint8_t>(s.support);
    m.step_index = s.step_index;
  }
}

void footstepsToMsg(const LowerBodyTrajectory& t, int from, int first_uncommitted, uint32_t id,
                    const std::string& frame_id, const ros::Time& stamp, replan_msgs::Footsteps* msg,
                    const std::vector<Footstep>& pending) {
  msg->header.frame_id = frame_id;
  msg->header.stamp = stamp;
  msg->plan_id = id;
  msg->steps.clear();
  // The current support foot first: the latest landing before step `from` (or the start stance's).
  Footstep support = t.footsteps[0];
  const Footstep* last[2] = {&t.footsteps[0], &t.footsteps[1]};
  for (int j = 0; j < from && j + 2 < static_cast<int>(t.footsteps.size()); ++j) {
    const Footstep& f = t.footsteps[static_cast<size_t>(j) + 2];
    last[static_cast<int>(f.side)] = &f;
  }
  if (from < static_cast<int>(t.timing.size())) {
    support = *last[static_cast<int>(otherSide(t.footsteps[static_cast<size_t>(from) + 2].side))];
  }
  auto add = [&](const Footstep& f) {
    replan_msgs::Footstep m;
    m.side = f.side == Side::kLeft ? replan_msgs::Footstep::LEFT : replan_msgs::Footstep::RIGHT;
    m.x = f.pose.x;
    m.y = f.pose.y;
    m.yaw = f.pose.yaw;
    m.apex_height = f.apex_height;
    msg->steps.push_back(m);
  };
  add(support);
  for (size_t j = static_cast<size_t>(std::max(0, from)); j + 2 < t.footsteps.size(); ++j) add(t.footsteps[j + 2]);
  for (const Footstep& f : pending) add(f);
  msg->first_uncommitted = first_uncommitted - from + 1;
}

}  // namespace replan
