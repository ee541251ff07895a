// The server node: the hub between the planner (irregular rate) and the 200 Hz controller. It validates
// trajectories (replan_server::TrajectoryGate) against the controller's timeline (from controller/state, which
// the planner reads itself), relays obstacles and the start signal and draws the visualization flows.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <replan_msgs/ControllerState.h>
#include <replan_msgs/FloorZones.h>
#include <replan_msgs/Footsteps.h>
#include <replan_msgs/Goal.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/Obstacles3D.h>
#include <replan_msgs/ServerStatus.h>
#include <replan_msgs/StartSignal.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <map>

#include "replan_control/ros/conversions.h"
#include "replan_ros/diagnostic_values.h"
#include "replan_ros/parameter_reader.h"
#include "replan_ros/ros_log_sink.h"
#include "replan_ros/steady_timer.h"
#include "replan_server/server_node_parameters.h"
#include "replan_server/trajectory_gate.h"

using namespace replan;
using namespace replan::server;

namespace {

// s: a rejected input is logged at most once per period and call site, with the running count, so that a flood of
// garbage does not flood the log; every rejection is counted (server status, diagnostics).
constexpr double kRejectionLogPeriod = 5.0;

bool finite(const geometry_msgs::Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool unitQuaternion(const geometry_msgs::Quaternion& q) {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-3;
}

class ServerNode {
 public:
  bool init() {
    installRosLogSink();
    ParameterReader p(pnh_);
    const std::string robot_name = p.text("robot", "hrp2c");
    ValidatorConfig c;
    c.frame_id = p.text("frame_id", c.frame_id);
    p.read(ValidatorConfig::parameterTable(), &c);
    ServerNodeParameters np;
    p.read(ServerNodeParameters::parameterTable(), &np);
    c.max_samples = static_cast<size_t>(np.buffer_duration / c.dt + 0.5) + 1;
    footstep_marker_height_ = np.footstep_marker_height;
    std::string error;
    if (!p.ok() || !c.validate(&error)) {
      ROS_FATAL("server: bad parameters: %s%s", p.errors().c_str(), error.c_str());
      return false;
    }
    robot_ = loadRobotShared(robot_name, &error);
    if (!robot_) {
      ROS_FATAL("server: cannot load robot '%s': %s", robot_name.c_str(), error.c_str());
      return false;
    }
    gate_ = std::make_unique<TrajectoryGate>(*robot_, c);
    frame_id_ = c.frame_id;

    trajectory_pub_ = nh_.advertise<replan_msgs::LowerBodyTrajectory>("trajectory", 10);
    status_pub_ = nh_.advertise<replan_msgs::ServerStatus>("server/status", 10, true);
    obstacles_pub_ = nh_.advertise<replan_msgs::Obstacles3D>("obstacles_3d", 10);
    start_pub_ = nh_.advertise<replan_msgs::StartSignal>("start", 10, true);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("server/markers", 10, true);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    subs_.push_back(nh_.subscribe("planner/trajectory", 10, &ServerNode::onTrajectory, this));
    subs_.push_back(nh_.subscribe("controller/state", 10, &ServerNode::onControllerState, this));
    subs_.push_back(nh_.subscribe("mocap/obstacles_3d", 10, &ServerNode::onObstacles, this));
    subs_.push_back(nh_.subscribe("start_request", 10, &ServerNode::onStartRequest, this));
    subs_.push_back(nh_.subscribe("floor_zones", 10, &ServerNode::onFloorZones, this));
    subs_.push_back(nh_.subscribe("goal", 10, &ServerNode::onGoal, this));
    subs_.push_back(nh_.subscribe("footsteps", 10, &ServerNode::onFootsteps, this));
    diagnostics_timer_ = createSteadyTimer(nh_, 1.0, [this] { publishDiagnostics(); });
    ROS_INFO("server: validating trajectories for %s (start margin %d cycles, continuity %.3f rad)", robot_name.c_str(),
             c.start_margin_cycles, c.continuity_tolerance);
    return true;
  }

 private:
  /// The controller's k now, extrapolated from its last (low-rate) state.
  int64_t estimatedCycle() const {
    const ControllerTimeline& t = gate_->timeline();
    if (!gate_->timelineKnown() || t.mode == replan_msgs::ControllerState::MODE_IDLE) return 0;
    const double elapsed = std::max(0.0, (ros::Time::now() - state_stamp_).toSec());
    return t.cycle + static_cast<int64_t>(std::floor(elapsed / gate_->validator().config().dt));
  }

  void onTrajectory(const replan_msgs::LowerBodyTrajectory::ConstPtr& msg) {
    const int64_t now = estimatedCycle();
    TrajectoryCandidate t;
    t.id = msg->id;
    t.start_index = msg->start_index;
    t.dt = msg->dt;
    t.frame_id = msg->header.frame_id;
    t.joint_names = msg->joint_names;
    std::string error;
    ValidationResult r;
    if (!control::fromMessage(*msg, &t.samples, &error)) {
      r = gate_->reject(Verdict::kMalformed, error);
    } else {
      r = gate_->offer(t, now);
    }
    if (r.accepted()) {
      trajectory_pub_.publish(msg);
      ROS_INFO("server: trajectory %u accepted (%zu samples from cycle %ld, controller at ~%ld)%s%s", msg->id,
               msg->samples.size(), static_cast<long>(msg->start_index), static_cast<long>(now),
               r.reason.empty() ? "" : ": ", r.reason.c_str());
    } else {
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "server: trajectory %u rejected (%s): %s (%lu rejected so far)", msg->id,
                        toString(r.verdict), r.reason.c_str(), static_cast<unsigned long>(gate_->rejected()));
    }
    replan_msgs::ServerStatus status;
    status.header.stamp = ros::Time::now();
    status.header.frame_id = frame_id_;
    status.trajectory_id = msg->id;
    status.verdict = static_cast<uint8_t>(r.verdict);
    status.reason = r.reason;  // accepted: empty, or how a walk from rest was re-anchored
    status.controller_cycle = now;
    status.accepted = gate_->accepted();
    status.rejected = gate_->rejected();
    status.rejected_by_verdict.assign(gate_->counts().begin(), gate_->counts().end());
    status.rejected_by_verdict[0] = 0;
    status_pub_.publish(status);
  }

  void onControllerState(const replan_msgs::ControllerState::ConstPtr& msg) {
    ControllerTimeline t;
    t.mode = msg->mode;
    t.cycle = msg->cycle;
    t.buffer_end = msg->buffer_end;
    t.active_trajectory_id = msg->active_trajectory_id;
    std::string error;
    const auto& q = msg->last_sample.base_pose.orientation;
    if (msg->mode > replan_msgs::ControllerState::MODE_STOPPING || msg->cycle < 0 || msg->buffer_end < 0 ||
        !control::fromMessage(msg->last_sample, &t.held, &error) || !unitQuaternion(q)) {
      ++rejected_inputs_["controller/state"];
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "server: rejected a controller state (%s; %lu so far)",
                        error.empty() ? "bad field" : error.c_str(),
                        static_cast<unsigned long>(rejected_inputs_["controller/state"]));
      return;
    }
    for (double v : t.held.q)
      if (!std::isfinite(v)) {
        ++rejected_inputs_["controller/state"];
        return;
      }
    // Stamps from another host may be skewed; never extrapolate from a stamp in the future.
    state_stamp_ = std::min(msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp, ros::Time::now());
    gate_->updateTimeline(t);
  }

  void onObstacles(const replan_msgs::Obstacles3D::ConstPtr& msg) {
    const char* why = nullptr;
    if (msg->header.frame_id.empty()) why = "empty frame_id";
    for (const auto& o : msg->obstacles) {
      if (why) break;
      const size_t expected = o.shape == o.BOX ? 3 : o.shape == o.CYLINDER ? 2 : o.shape == o.SPHERE ? 1 : 0;
      if (o.shape > o.MESH)
        why = "unknown shape";
      else if (o.shape != o.MESH && o.size.size() != expected)
        why = "size does not match the shape";
      else if (!finite(o.pose.position) || !unitQuaternion(o.pose.orientation))
        why = "non-finite pose or bad quaternion";
      for (double s : o.size)
        if (!(std::isfinite(s) && s >= 0.0)) why = "negative or non-finite size";
      if (o.shape == o.MESH && o.mesh_resource.empty()) why = "mesh without resource";
    }
    if (why) {
      ++rejected_inputs_["obstacles_3d"];
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "server: rejected obstacles_3d: %s (%lu so far)", why,
                        static_cast<unsigned long>(rejected_inputs_["obstacles_3d"]));
      return;
    }
    obstacles_pub_.publish(msg);
  }

  void onStartRequest(const replan_msgs::StartSignal::ConstPtr& msg) {
    if (msg->command != msg->START && msg->command != msg->STOP) {
      ++rejected_inputs_["start_request"];
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "server: rejected a start signal with unknown command %u (%lu so far)",
                        msg->command, static_cast<unsigned long>(rejected_inputs_["start_request"]));
      return;
    }
    gate_->startSignal(msg->command == msg->START);
    ROS_INFO("server: relaying %s", msg->command == msg->START ? "START" : "STOP");
    replan_msgs::StartSignal out = *msg;
    if (out.header.stamp.isZero()) out.header.stamp = ros::Time::now();
    start_pub_.publish(out);
  }

  visualization_msgs::Marker marker(const std::string& ns, int id, int type) const {
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id_;
    m.header.stamp = ros::Time::now();
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    m.color.a = 1.0;
    return m;
  }

  /// Publishes `markers` for namespace `ns` and deletes that namespace's markers left from a longer list.
  void publishMarkers(const std::string& ns, std::vector<visualization_msgs::Marker> markers) {
    visualization_msgs::MarkerArray array;
    array.markers = std::move(markers);
    int& previous = marker_counts_[ns];
    const int now = static_cast<int>(array.markers.size());
    for (int id = now; id < previous; ++id) {
      visualization_msgs::Marker m = marker(ns, id, visualization_msgs::Marker::CUBE);
      m.action = visualization_msgs::Marker::DELETE;
      array.markers.push_back(m);
    }
    previous = now;
    markers_pub_.publish(array);
  }

  void onFloorZones(const replan_msgs::FloorZones::ConstPtr& msg) {
    std::vector<visualization_msgs::Marker> out;
    for (const auto& zone : msg->zones) {
      bool ok = zone.polygon.points.size() >= 3;
      for (const auto& p : zone.polygon.points) ok = ok && std::isfinite(p.x) && std::isfinite(p.y);
      if (!ok) {
        ++rejected_inputs_["floor_zones"];
        ROS_WARN_THROTTLE(kRejectionLogPeriod,
                          "server: rejected floor zones: zone '%s' is not a finite polygon (%lu so far)",
                          zone.id.c_str(), static_cast<unsigned long>(rejected_inputs_["floor_zones"]));
        return;
      }
      visualization_msgs::Marker m =
          marker("floor_zones", static_cast<int>(out.size()), visualization_msgs::Marker::LINE_STRIP);
      m.scale.x = 0.02;
      m.color.r = 1.0;
      m.color.g = 0.5;
      for (size_t i = 0; i <= zone.polygon.points.size(); ++i) {
        const auto& p = zone.polygon.points[i % zone.polygon.points.size()];
        geometry_msgs::Point q;
        q.x = p.x;
        q.y = p.y;
        q.z = 0.002;
        m.points.push_back(q);
      }
      out.push_back(m);
    }
    publishMarkers("floor_zones", out);
  }

  void onGoal(const replan_msgs::Goal::ConstPtr& msg) {
    if (!std::isfinite(msg->x) || !std::isfinite(msg->y) || !std::isfinite(msg->yaw)) {
      ++rejected_inputs_["goal"];
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "server: rejected a non-finite goal (%lu so far)",
                        static_cast<unsigned long>(rejected_inputs_["goal"]));
      return;
    }
    visualization_msgs::Marker m = marker("goal", 0, visualization_msgs::Marker::ARROW);
    m.pose.position.x = msg->x;
    m.pose.position.y = msg->y;
    m.pose.position.z = 0.01;
    m.pose.orientation.z = std::sin(0.5 * msg->yaw);
    m.pose.orientation.w = std::cos(0.5 * msg->yaw);
    m.scale.x = 0.4;
    m.scale.y = 0.05;
    m.scale.z = 0.05;
    m.color.r = 1.0;
    m.color.g = 0.84;
    m.color.b = 0.0;
    publishMarkers("goal", {m});
  }

  void onFootsteps(const replan_msgs::Footsteps::ConstPtr& msg) {
    std::vector<visualization_msgs::Marker> soles, labels;
    for (size_t i = 0; i < msg->steps.size(); ++i) {
      const auto& s = msg->steps[i];
      if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.yaw) || s.side > s.RIGHT) {
        ++rejected_inputs_["footsteps"];
        ROS_WARN_THROTTLE(kRejectionLogPeriod,
                          "server: rejected footsteps: step %zu is not finite or has no side (%lu so far)", i,
                          static_cast<unsigned long>(rejected_inputs_["footsteps"]));
        return;
      }
      visualization_msgs::Marker m = marker("footsteps", static_cast<int>(i), visualization_msgs::Marker::CUBE);
      m.pose.position.x = s.x;
      m.pose.position.y = s.y;
      m.pose.position.z = 0.5 * footstep_marker_height_;
      m.pose.orientation.z = std::sin(0.5 * s.yaw);
      m.pose.orientation.w = std::cos(0.5 * s.yaw);
      m.scale.x = robot_->config.sole_length;
      m.scale.y = robot_->config.sole_width;
      m.scale.z = footstep_marker_height_;
      const bool left = s.side == s.LEFT;
      const bool committed = static_cast<int>(i) < msg->first_uncommitted;
      m.color.r = left ? 0.1f : 0.9f;
      m.color.g = left ? 0.8f : 0.2f;
      m.color.b = 0.2f;
      m.color.a = committed ? 1.0f : 0.6f;
      soles.push_back(m);
      visualization_msgs::Marker t =
          marker("footstep_index", static_cast<int>(i), visualization_msgs::Marker::TEXT_VIEW_FACING);
      t.pose.position = m.pose.position;
      t.pose.position.z += 0.05;
      t.scale.z = 0.06;
      t.color.r = t.color.g = t.color.b = 1.0;
      t.text = std::to_string(i);
      labels.push_back(t);
    }
    publishMarkers("footsteps", soles);
    publishMarkers("footstep_index", labels);
  }

  void publishDiagnostics() {
    diagnostic_msgs::DiagnosticArray diag;
    diag.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus d;
    d.name = "replan_server: trajectory gate";
    d.hardware_id = robot_->config.name;
    d.level = gate_->timelineKnown() ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    d.message = gate_->timelineKnown() ? "controller timeline known" : "no controller state received";
    auto add = [&d](const std::string& key, const std::string& value) { addDiagnosticValue(&d, key, value); };
    add("accepted", std::to_string(gate_->accepted()));
    add("accepted walks from rest re-anchored", std::to_string(gate_->reanchored()));
    for (int v = 1; v < kNumVerdicts; ++v)
      add(std::string("rejected: ") + toString(static_cast<Verdict>(v)),
          std::to_string(gate_->counts()[static_cast<size_t>(v)]));
    for (const auto& kv : rejected_inputs_) add("rejected input: " + kv.first, std::to_string(kv.second));
    add("controller cycle (estimated)", std::to_string(estimatedCycle()));
    add("mirror buffer end", std::to_string(gate_->mirror().endIndex()));
    diag.status.push_back(d);
    diagnostics_pub_.publish(diag);
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::shared_ptr<const Robot> robot_;
  std::unique_ptr<TrajectoryGate> gate_;
  std::string frame_id_;
  double footstep_marker_height_ = 0.01;
  ros::Time state_stamp_;
  std::map<std::string, uint64_t> rejected_inputs_;
  std::map<std::string, int> marker_counts_;
  ros::Publisher trajectory_pub_, status_pub_, obstacles_pub_, start_pub_, markers_pub_, diagnostics_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::SteadyTimer diagnostics_timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "server");
  ServerNode node;
  if (!node.init()) return 1;
  ros::spin();
  return 0;
}
