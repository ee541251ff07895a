// The planner node (thin): parameters, message conversion and validation, and the core's OccupancyMap, floor
// zones, footstep planner and replanner. See replan_bringup/launch/planner.launch for the topics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <replan_msgs/ControllerState.h>
#include <replan_msgs/FloorZones.h>
#include <replan_msgs/Footsteps.h>
#include <replan_msgs/Goal.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/Obstacles3D.h>
#include <replan_msgs/PlannerStatus.h>
#include <replan_msgs/ServerStatus.h>
#include <replan_msgs/StartSignal.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <chrono>
#include <set>

#include "replan_core/common/logger.h"
#include "replan_core/environment/world_update.h"
#include "replan_core/planner/environment_step_checker.h"
#include "replan_core/planner/escape_step.h"
#include "replan_core/planner/planning_setup.h"
#include "replan_core/replanner/replanner.h"
#include "replan_planner/cloud_transform.h"
#include "replan_planner/environment_markers.h"
#include "replan_planner/measured_soles.h"
#include "replan_planner/obstacle_change_watch.h"
#include "replan_planner/obstacle_motion_msgs.h"
#include "replan_planner/planner_conversions.h"
#include "replan_planner/planner_diagnostics.h"
#include "replan_planner/planner_node_parameters.h"
#include "replan_ros/header_checks.h"
#include "replan_ros/obstacle_conversions.h"
#include "replan_ros/parameter_reader.h"
#include "replan_ros/ros_log_sink.h"
#include "replan_ros/steady_timer.h"

namespace replan {
namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// When a message arrived, on the wall clock: roscpp stamps its receipt in ROS time before it waits in the callback
/// queue (behind a planning query, say), and latencies count from there. Under use_sim_time the wait is measured in
/// simulated time, which runs at most at real time.
double receivedWall(const ros::Time& receipt) {
  return wallSeconds() - std::max(0.0, (ros::Time::now() - receipt).toSec());
}

class PlannerNode {
 public:
  bool init() {
    installRosLogSink();
    if (!readParameters()) return false;
    std::string error;
    if (!loadPlanningSetup(robot_name_, cache_dir_, &setup_, &error)) {
      ROS_FATAL("planner: %s", error.c_str());
      return false;
    }
    OccupancyMapParameters mp;
    mp.resolution = node_params_.resolution;
    if (!mp.validate(&error)) {
      ROS_FATAL("planner: %s", error.c_str());
      return false;
    }
    map_ = std::make_shared<OccupancyMap>(mp);
    zones_ = std::make_shared<FloorZones>();
    checker_ = std::make_shared<EnvironmentStepChecker>(setup_.volumes, map_, zones_, setup_.robot->config, floor_);
    replanner_ = std::make_unique<Replanner>(checker_, setup_.generator, planner_params_, replanner_params_);
    // The controller's cycles on ROS time, the clock of the obstacles' motion estimates (their capture stamps).
    replanner_->setCycleClock([this](int64_t k) { return state_time_ + (k - state_cycle_) * state_dt_; });
    // A dead start next to an obstacle: one step checked on its real motion (planner/escape_step.h).
    replanner_->setEscape(std::make_shared<EscapeStepFinder>(checker_, setup_.generator, setup_.bodies, map_));
    Footstep l, r;
    stanceAround(start_, setup_.robot->config.feet_separation, &l, &r);
    replanner_->setStance(l, r);
    joint_names_ = setup_.robot->legJointNames();
    for (int s = 0; s < 2; ++s) sole_frames_[s] = setup_.robot->config.legs[s].sole_frame;
    if (node_params_.measured_stance) {
      ROS_INFO("planner: measuring the stance from tf: '%s' -> '%s', '%s'", frame_id_.c_str(), sole_frames_[0].c_str(),
               sole_frames_[1].c_str());
      ensureTfListener();
    }

    trajectory_pub_ = nh_.advertise<replan_msgs::LowerBodyTrajectory>("planner/trajectory", 2);
    footsteps_pub_ = nh_.advertise<replan_msgs::Footsteps>("footsteps", 1, true);
    status_pub_ = nh_.advertise<replan_msgs::PlannerStatus>("planner/status", 10, true);
    volumes_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("planner/swept_volumes", 1, true);
    cells_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("planner/occupied_cells", 1, true);
    motion_pub_ = nh_.advertise<replan_msgs::ObstacleMotions>("planner/obstacle_motion", 5);
    motion_markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("planner/obstacle_motion_markers", 1, true);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    subs_.push_back(nh_.subscribe("obstacles_3d", 5, &PlannerNode::onObstacles, this));
    subs_.push_back(nh_.subscribe("points", 1, &PlannerNode::onCloud, this));
    subs_.push_back(nh_.subscribe("goal", 5, &PlannerNode::onGoal, this));
    subs_.push_back(ros::NodeHandle().subscribe("/move_base_simple/goal", 5, &PlannerNode::onNavGoal, this));
    subs_.push_back(nh_.subscribe("start", 5, &PlannerNode::onStart, this));
    subs_.push_back(nh_.subscribe("controller/state", 5, &PlannerNode::onControllerState, this));
    subs_.push_back(nh_.subscribe("server/status", 10, &PlannerNode::onServerStatus, this));
    subs_.push_back(nh_.subscribe("floor_zones", 5, &PlannerNode::onFloorZones, this));
    if (node_params_.preempt_searches) watchObstacles();
    timer_ = createSteadyTimer(nh_, 1.0 / node_params_.update_rate, [this] { tick("periodic"); });
    cells_timer_ = createSteadyTimer(nh_, 1.0 / node_params_.marker_rate, [this] { publishCells(); });
    diagnostics_timer_ = createSteadyTimer(nh_, 1.0, [this] { publishDiagnostics(); });
    search_timer_ = createSteadyTimer(
        nh_, 0.001, [this] { tick("searching on after the reaction's stop"); }, /*oneshot=*/true, /*autostart=*/false);
    publishStatus();
    ROS_INFO("planner: ready, %d actions, floor [%.1f, %.1f] x [%.1f, %.1f]", checker_->actionCount(), floor_.min().x(),
             floor_.max().x(), floor_.min().y(), floor_.max().y());
    return true;
  }

 private:
  /// Every parameter once: the node's own, the planner's, the replanner's and the measured stance's (~measured_*),
  /// each read by its struct's ParameterTable (range and default) and logged once; then the structs' relations.
  bool readParameters() {
    ParameterReader p(pnh_);
    robot_name_ = p.text("robot", "hrp2c");
    cache_dir_ = p.text("cache_dir", "");
    frame_id_ = p.text("frame_id", "map");
    std::vector<double> floor = {-10.0, -10.0, 10.0, 10.0}, start = {0.0, 0.0, 0.0};
    pnh_.param("floor_bounds", floor, floor);
    pnh_.param("start", start, start);
    if (floor.size() != 4 || !(floor[0] < floor[2]) || !(floor[1] < floor[3]) || start.size() != 3 ||
        !std::isfinite(start[0]) || !std::isfinite(start[1]) || !std::isfinite(start[2])) {
      ROS_FATAL("planner: ~floor_bounds must be [xmin, ymin, xmax, ymax] with min < max, ~start [x, y, yaw] finite");
      return false;
    }
    floor_ = Eigen::AlignedBox2d(Eigen::Vector2d(floor[0], floor[1]), Eigen::Vector2d(floor[2], floor[3]));
    start_ = Pose2D(start[0], start[1], start[2]);
    ROS_INFO("planner: ~floor_bounds = [%.2f, %.2f, %.2f, %.2f], ~start = [%.2f, %.2f, %.2f]", floor[0], floor[1],
             floor[2], floor[3], start[0], start[1], start[2]);
    p.read(PlannerNodeParameters::parameterTable(), &node_params_);
    p.read(PlannerParameters::parameterTable(), &planner_params_);
    p.read(ReplannerParameters::parameterTable(), &replanner_params_);
    p.read(MeasuredStanceParameters::parameterTable(), &measured_params_, "measured_");
    ObstacleMotionParameters motion_params;
    p.read(ObstacleMotionParameters::parameterTable(), &motion_params, "motion_");
    std::string error;
    if (!p.ok() || !planner_params_.validate(&error) || !replanner_params_.validate(&error) ||
        !measured_params_.validate(&error) || !motion_params.validate(&error)) {
      ROS_FATAL("planner: bad parameters: %s%s", p.errors().c_str(), error.c_str());
      return false;
    }
    motion_ = ObstacleMotionEstimator(motion_params);
    return true;
  }

  void reject(const std::string& topic, const std::string& why) {
    ++rejected_inputs_;
    last_message_ = topic + ": rejected: " + why;
    ROS_WARN_THROTTLE(1.0, "planner: %s (%lu rejected so far)", last_message_.c_str(),
                      static_cast<unsigned long>(rejected_inputs_));
    publishStatus();
  }

  /// The controller's cycle now, extrapolated from its last state.
  int64_t currentCycle() const {
    if (!have_state_) return 0;
    if (state_mode_ == replan_msgs::ControllerState::MODE_IDLE) return state_cycle_;
    // ROS time, not wall time: under use_sim_time the controller follows the simulator's clock.
    return state_cycle_ + static_cast<int64_t>((ros::Time::now().toSec() - state_time_) / state_dt_);
  }

  void onObstacles(const ros::MessageEvent<const replan_msgs::Obstacles3D>& event) {
    const replan_msgs::Obstacles3D::ConstPtr msg = event.getConstMessage();
    const double t_received = receivedWall(event.getReceiptTime());
    std::string why;
    if (!checkHeader(msg->header, frame_id_, &last_obstacles_stamp_, &why)) return reject("obstacles_3d", why);
    obstacle_watch_.taken(msg->header.stamp);  // stamps from here on only grow
    // All or nothing (applyObstacleFrame): a frame with one bad entry is dropped whole, with the reason.
    ObstacleFrame frame;
    if (!obstacleFrameFromMsg(*msg, &frame, &why)) return reject("obstacles_3d", why);
    // The motion first: the obstacles estimated moving go to the space-time check, the still ones to the map.
    const bool moving_before = checker_->movingObstacles() && !checker_->movingObstacles()->empty();
    const ObstacleFrame still = updateMotion(frame, msg->header.stamp);
    const bool moving_now = checker_->movingObstacles() && !checker_->movingObstacles()->empty();
    const ObstacleFrameResult r = applyObstacleFrame(still, node_params_.teleport_distance, map_.get());
    if (r.status != MapStatus::kOk) return reject("obstacles_3d", r.error);
    last_obstacles_stamp_ = msg->header.stamp;
    for (const UnplacedObstacle& u : r.unplaced) reject("obstacles_3d", "'" + u.id + "': " + u.error);
    for (const ObstacleJump& j : r.teleported) {
      ++teleports_;
      ROS_WARN_THROTTLE(1.0, "planner: obstacle '%s' jumped %.2f m in one update", j.id.c_str(), j.distance);
    }
    if (r.changed || moving_now || moving_before)
      tick(r.teleported.empty() ? "obstacles moved" : "obstacle teleported", t_received,
           replan_msgs::PlannerStatus::LATENCY_ENVIRONMENT);
  }

  /// The obstacles' motion estimates from the frame's poses at its capture time; published at most at kMotionRate.
  /// Returns the frame's still obstacles (all of them without ~motion_prediction); the moving ones are handed to the
  /// checker with their predictions, over [stamp, stamp + ~motion_horizon] for new steps.
  ObstacleFrame updateMotion(const ObstacleFrame& frame, const ros::Time& stamp) {
    const MotionFrameResult m = motion_.update(frame, stamp.toSec());
    if (m.outliers > 0 || m.refused > 0)
      ROS_WARN_THROTTLE(1.0, "planner: obstacle motion: %d outliers, %d refused in one frame (%lu outliers so far)",
                        m.outliers, m.refused, static_cast<unsigned long>(motion_.outliers()));
    std::set<std::string> listed;
    for (const ObstacleEntry& e : frame) listed.insert(e.id);
    for (const std::string& id : motion_.ids())
      if (!listed.count(id) && !map_->obstacleCells(id)) motion_.remove(id);  // gone: its motion no longer matters
    ObstacleFrame still;
    std::vector<MovingObstacle> moving;
    for (const ObstacleEntry& e : frame) {
      MovingObstacle o;
      if (!node_params_.motion_prediction || !motion_.at(e.id, stamp.toSec(), &o.motion) || o.motion.still) {
        still.push_back(e);
        continue;
      }
      o.id = e.id;
      o.half_extents = e.shape.localHalfExtents();
      moving.push_back(std::move(o));
    }
    auto set = std::make_shared<MovingObstacles>();
    set->set(std::move(moving));
    checker_->setMovingObstacles(set, stamp.toSec(), stamp.toSec() + node_params_.motion_horizon);
    publishMotion(stamp);
    return still;
  }

  void publishMotion(const ros::Time& stamp) {
    if ((stamp - last_motion_published_).toSec() < 1.0 / kMotionRate) return;
    last_motion_published_ = stamp;
    replan_msgs::ObstacleMotions msg;
    obstacleMotionsToMsg(motion_, stamp.toSec(), frame_id_, stamp, &msg);
    motion_pub_.publish(msg);
    visualization_msgs::MarkerArray arrows;
    obstacleMotionMarkers(msg, &arrows);
    motion_markers_pub_.publish(arrows);
  }

  /// Clouds in a sensor frame go to the map frame through tf. The node subscribes to tf only once such a cloud
  /// comes (a stack without one pays nothing for tf's traffic, which across a slow link is not nothing); for
  /// kTfWarmUp after that, a frame tf does not know yet is waited for rather than rejected. The listener spins its own
  /// thread, so tf keeps arriving while a planning query holds this one. A cloud whose transform has not arrived yet
  /// waits in the message filter (its callback then runs on this thread) rather than blocking replanning in a lookup.
  void ensureTfListener() {
    if (tf_listener_) return;
    tf_listening_since_ = wallSeconds();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh_, true);
  }

  void listenToTf() {
    if (cloud_filter_) return;
    ROS_INFO("planner: a cloud in a sensor frame: listening to tf");
    ensureTfListener();
    cloud_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>>(tf_buffer_, frame_id_,
                                                                                       kCloudsWaitingForTf, nh_);
    cloud_filter_->registerCallback(&PlannerNode::onCloudTransformable, this);
    cloud_filter_->registerFailureCallback(
        [this](const sensor_msgs::PointCloud2::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason r) {
          onCloudTransformFailed(msg, r);
        });
  }

  void onCloud(const ros::MessageEvent<const sensor_msgs::PointCloud2>& event) {
    const sensor_msgs::PointCloud2::ConstPtr msg = event.getConstMessage();
    const double t_received = receivedWall(event.getReceiptTime());
    std::string why;
    if (!checkStamp(msg->header, &last_cloud_stamp_, &why)) return reject("points", why);
    // A flood of clouds must not starve planning: integrate at most max_cloud_rate per second.
    if (t_received - last_cloud_wall_ < 1.0 / node_params_.max_cloud_rate) {
      ++clouds_dropped_;
      return;
    }
    last_cloud_wall_ = t_received;
    if (!inMapFrame(msg->header)) listenToTf();
    Eigen::Isometry3d map_from_sensor;
    CloudFrameStatus f = lookupSensorPose(tf_buffer_, frame_id_, msg->header, &map_from_sensor, &why);
    if (f == CloudFrameStatus::kUnknownFrame && t_received - tf_listening_since_ < kTfWarmUp)
      f = CloudFrameStatus::kWait;
    if (f == CloudFrameStatus::kWait) {
      ++clouds_waited_;
      waiting_since_[msg.get()] = t_received;
      cloud_filter_->add(msg);
      return;
    }
    if (f != CloudFrameStatus::kOk) return reject("points", std::string(toString(f)) + ": " + why);
    integrateCloud(*msg, map_from_sensor, t_received);
  }

  bool inMapFrame(const std_msgs::Header& h) const { return h.frame_id == frame_id_ || h.frame_id == "/" + frame_id_; }

  /// When a cloud that waited for tf arrived (its latency counts from then), and forgets it.
  double waitedSince(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    const double now = wallSeconds();
    auto it = waiting_since_.find(msg.get());
    if (it == waiting_since_.end()) return now;
    const double t = it->second;
    waiting_since_.erase(it);
    max_tf_wait_ms_ = std::max(max_tf_wait_ms_, 1e3 * (now - t));
    return t;
  }

  void onCloudTransformable(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    const double t_received = waitedSince(msg);
    std::string why;
    Eigen::Isometry3d map_from_sensor;
    const CloudFrameStatus f = lookupSensorPose(tf_buffer_, frame_id_, msg->header, &map_from_sensor, &why);
    if (f != CloudFrameStatus::kOk) return reject("points", std::string(toString(f)) + ": " + why);
    integrateCloud(*msg, map_from_sensor, t_received);
  }

  void onCloudTransformFailed(const sensor_msgs::PointCloud2::ConstPtr& msg,
                              tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
    waitedSince(msg);
    // Pushed out of the wait by newer clouds (tf lags, or this thread was busy): newer data supersedes it, as with
    // the rate limit. A drop, not bad input: a frame tf never knows is rejected on arrival (lookupSensorPose).
    if (reason == tf2_ros::filter_failure_reasons::Unknown) {
      ++clouds_replaced_;
      return;
    }
    const std::string frame =
        "'" + msg->header.frame_id + "' to '" + frame_id_ + "' at " + std::to_string(msg->header.stamp.toSec()) + " s";
    reject("points", reason == tf2_ros::filter_failure_reasons::OutTheBack
                         ? "no transform from " + frame + ": older than tf's buffer"
                         : "no transform from " + frame + ": empty frame_id");
  }

  void integrateCloud(const sensor_msgs::PointCloud2& msg, const Eigen::Isometry3d& map_from_sensor,
                      double t_received) {
    std::string why;
    // A cloud that waited for tf may be overtaken by one in the map frame: never integrate the past over the present.
    if (!last_cloud_stamp_.isZero() && msg.header.stamp < last_cloud_stamp_) {
      return reject("points", "stamp older than the last integrated cloud");
    }
    std::vector<Eigen::Vector3d> points;
    size_t non_finite = 0;
    if (!cloudPointsInMap(msg, map_from_sensor, &points, &non_finite, &why)) return reject("points", why);
    last_cloud_stamp_ = msg.header.stamp;
    // Rays start at the sensor. A cloud given in the map frame carries no sensor origin: its rays start above the
    // robot's start.
    const Eigen::Vector3d origin =
        inMapFrame(msg.header) ? Eigen::Vector3d(start_.x, start_.y, 1.5) : map_from_sensor.translation();
    CloudInsertion ins;
    if (map_->insertPointCloud(points, origin, &ins, &why) != MapStatus::kOk) return reject("points", why);
    ++clouds_integrated_;
    cloud_points_used_ += ins.points_used;
    cloud_points_non_finite_ += non_finite;
    ROS_INFO_THROTTLE(10.0,
                      "planner: clouds: %lu integrated (last: %zu points, %zu used, %zu non-finite dropped, %zu cells "
                      "changed; %lu points used in all, %lu non-finite dropped), %lu waited for tf (at most %.1f ms), "
                      "%lu over ~max_cloud_rate dropped, %lu replaced by newer ones while waiting for tf",
                      static_cast<unsigned long>(clouds_integrated_), ins.points_in + non_finite, ins.points_used,
                      non_finite, ins.cells_changed, static_cast<unsigned long>(cloud_points_used_),
                      static_cast<unsigned long>(cloud_points_non_finite_), static_cast<unsigned long>(clouds_waited_),
                      max_tf_wait_ms_, static_cast<unsigned long>(clouds_dropped_),
                      static_cast<unsigned long>(clouds_replaced_));
    if (ins.cells_changed > 0) tick("point cloud", t_received, replan_msgs::PlannerStatus::LATENCY_ENVIRONMENT);
  }

  void setGoal(const Pose2D& goal, double tol_xy, double tol_yaw) {
    // The replanner plans inside the tolerance by ~goal_allowance_xy/yaw, so that tracking error on the last steps
    // does not carry a stance planned at the tolerance's edge outside it.
    replanner_->setGoal(goal, tol_xy > 0.0 ? tol_xy : node_params_.goal_tolerance_xy,
                        tol_yaw > 0.0 ? tol_yaw : node_params_.goal_tolerance_yaw);
    ROS_INFO("planner: new goal (%.2f, %.2f, %.2f)", goal.x, goal.y, goal.yaw);
    tick("goal changed", wallSeconds(), replan_msgs::PlannerStatus::LATENCY_GOAL);
  }

  void onGoal(const replan_msgs::Goal::ConstPtr& msg) {
    std::string why;
    Pose2D goal;
    if (!checkHeader(msg->header, frame_id_, &last_goal_stamp_, &why) || !goalFromMsg(*msg, &goal, &why)) {
      return reject("goal", why);
    }
    last_goal_stamp_ = msg->header.stamp;
    setGoal(goal, msg->tolerance_xy, msg->tolerance_yaw);
  }

  void onNavGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::string why;
    Pose2D goal;
    if (!checkHeader(msg->header, frame_id_, nullptr, &why) || !goalFromPoseMsg(msg->pose, &goal, &why)) {
      return reject("move_base_simple/goal", why);
    }
    setGoal(goal, 0.0, 0.0);
  }

  void onStart(const replan_msgs::StartSignal::ConstPtr& msg) {
    if (msg->command == replan_msgs::StartSignal::START) {
      // Planning starts when the controller reports that it runs (onControllerState): before that the server
      // rejects every trajectory ("the controller has not started") and each rejection would trigger a replan.
      ROS_INFO("planner: start signal; planning once the controller runs");
      publishStatus();
    } else if (msg->command == replan_msgs::StartSignal::STOP) {
      replanner_->clearGoal();
      publishStatus();
    } else {
      reject("start", "unknown command " + std::to_string(msg->command));
    }
  }

  void onControllerState(const replan_msgs::ControllerState::ConstPtr& msg) {
    if (!(msg->dt > 0.0) || !std::isfinite(msg->dt) || msg->cycle < 0 || (have_state_ && msg->cycle < state_cycle_)) {
      return reject("controller/state", "bad dt or cycle going backwards");
    }
    have_state_ = true;
    state_cycle_ = msg->cycle;
    state_dt_ = msg->dt;
    state_mode_ = msg->mode;
    // Age the state by its stamp, not by when this callback ran: while a planning query holds the node's only
    // thread, states queue up, and dating them at processing time would put k_now behind the controller.
    const double age = msg->header.stamp.isZero() ? 0.0 : (ros::Time::now() - msg->header.stamp).toSec();
    state_time_ = ros::Time::now().toSec() - std::min(std::max(age, 0.0), 2.0);
    if (!started_ && msg->mode != replan_msgs::ControllerState::MODE_IDLE) {
      started_ = true;
      tick("start", wallSeconds(), replan_msgs::PlannerStatus::LATENCY_GOAL);
    }
  }

  void onServerStatus(const replan_msgs::ServerStatus::ConstPtr& msg) {
    if (msg->verdict == replan_msgs::ServerStatus::ACCEPTED) {
      replanner_->accepted(msg->trajectory_id);
      return;
    }
    if (msg->trajectory_id != replanner_->trajectoryId()) return;
    ++server_rejections_;
    last_message_ = "server rejected trajectory " + std::to_string(msg->trajectory_id) + ": " + msg->reason;
    ROS_WARN("planner: %s", last_message_.c_str());
    replanner_->rejected(msg->trajectory_id);
    tick("server rejected the last trajectory", wallSeconds(), replan_msgs::PlannerStatus::LATENCY_GOAL);
  }

  void onFloorZones(const ros::MessageEvent<const replan_msgs::FloorZones>& event) {
    const replan_msgs::FloorZones::ConstPtr msg = event.getConstMessage();
    const double t_received = receivedWall(event.getReceiptTime());
    std::string why;
    std::vector<FloorZone> zones;
    if (!checkHeader(msg->header, frame_id_, &last_zones_stamp_, &why) || !floorZonesFromMsg(*msg, &zones, &why) ||
        applyFloorZones(zones, zones_.get(), &why) != MapStatus::kOk) {
      return reject("floor_zones", why);
    }
    last_zones_stamp_ = msg->header.stamp;
    tick("floor zones changed", t_received, replan_msgs::PlannerStatus::LATENCY_ENVIRONMENT);
  }

  /// The soles' poses from tf (recent, finite, flat on the floor) for the replanner, which plans from rest from
  /// them when they disagree with its model; without them it plans from the model. While walking a sole is in the
  /// air at every step: each status is logged the first time only, and counted.
  void updateMeasuredStance() {
    if (!node_params_.measured_stance) return;
    Footstep l, r;
    std::string why;
    const SoleLookupStatus st =
        measuredStanceFromTf(tf_buffer_, frame_id_, sole_frames_, ros::Time::now(),
                             node_params_.measured_stance_max_age, measured_params_, &l, &r, &why);
    const uint64_t n = ++measured_counts_[static_cast<size_t>(st)];
    if (st == SoleLookupStatus::kOk) {
      replanner_->setMeasuredStance(l, r);
      if (n == 1)
        ROS_INFO("planner: measured stance available (%s, %s)", sole_frames_[0].c_str(), sole_frames_[1].c_str());
    } else {
      replanner_->clearMeasuredStance();
      if (n == 1)
        ROS_WARN(
            "planner: no measured stance (%s: %s): until there is one, planning from rest starts from the model's "
            "feet (logged once)",
            toString(st), why.c_str());
    }
  }

  /// A second subscription to obstacles_3d, on a thread of its own, sees a frame that changes something while this
  /// thread is in a planning query; the replanner's optional searches (a shorter plan, searching on after a stop)
  /// then end, and the frame's reaction does not wait for their budget.
  void watchObstacles() {
    ros::SubscribeOptions so = ros::SubscribeOptions::create<replan_msgs::Obstacles3D>(
        "obstacles_3d", 5,
        [this](const replan_msgs::Obstacles3D::ConstPtr& m) { obstacle_watch_.observe(*m, wallSeconds()); },
        ros::VoidPtr(), &watch_queue_);
    watch_sub_ = nh_.subscribe(so);
    watch_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &watch_queue_);
    watch_spinner_->start();
    replanner_->setPreemption([this] { return obstacle_watch_.waiting(wallSeconds()); });
  }

  /// Revalidates and replans; publishes what the replanner emits. `t_received`: when the update that triggers it
  /// arrived (wall clock), `source`: what it was (PlannerStatus::LATENCY_*), for the latency of what it emits.
  void tick(const std::string& trigger, double t_received = -1.0,
            uint8_t source = replan_msgs::PlannerStatus::LATENCY_NONE) {
    if (!started_) {
      publishStatus();
      return;
    }
    updateMeasuredStance();
    const ReplanOutcome o = replanner_->update(currentCycle(), trigger);
    if (o.replanned || o.reanchored) {
      if (o.replanned) last_planning_ms_ = o.planning_ms;
      if (!o.reason.empty()) last_reason_ = o.reason;
    }
    if (o.reanchored) ROS_INFO("planner: %s", o.reason.c_str());
    if (!o.message.empty()) last_message_ = o.message;
    if (std::isfinite(o.warning_time_s)) last_warning_time_s_ = o.warning_time_s;
    static_assert(
        static_cast<uint8_t>(StepChange::kStepBack) == replan_msgs::PlannerStatus::CHANGE_STEP_BACK &&
            static_cast<uint8_t>(StepChange::kShorterLanding) == replan_msgs::PlannerStatus::CHANGE_SHORTER_LANDING,
        "StepChange matches PlannerStatus CHANGE_*");
    if (o.committed_lost) last_lost_ = o.message;
    if (o.changed_step >= 0) {
      last_change_step_ = o.changed_step;
      last_change_ = static_cast<uint8_t>(o.change);
      last_change_refused_ = o.refused;
    }
    if (o.emitted) {
      replan_msgs::LowerBodyTrajectory msg;
      const ros::Time stamp = ros::Time::now();
      trajectoryToMsg(replanner_->trajectory(), o.id, joint_names_, frame_id_, stamp, &msg);
      trajectory_pub_.publish(msg);
      // A trajectory from a periodic tick (revalidation, shorter plan) answers no update: report no latency rather
      // than the previous one again, which the run statistics would count once per replan. Nor does one from an
      // environment update that left every step valid: it carries the periodic work that update ran (a shorter
      // plan, or searching on after a stop, whose stop was the reaction and was counted). A committed step changed
      // in time is a step that update invalidated.
      const bool answered = t_received > 0.0 && (source != replan_msgs::PlannerStatus::LATENCY_ENVIRONMENT ||
                                                 o.invalid_step >= 0 || o.committed_saved);
      last_latency_ms_ = answered ? 1e3 * (wallSeconds() - t_received) : 0.0;
      last_latency_source_ = answered ? source : static_cast<uint8_t>(replan_msgs::PlannerStatus::LATENCY_NONE);
      publishFootsteps();
      publishVolumes();
    }
    publishStatus();
    // The reaction sent a stop: search on with the whole budget right after the callbacks waiting now (an obstacle
    // update among them is taken into account first), not at the next periodic tick.
    if (o.search_pending) {
      search_timer_.stop();  // re-arms the one-shot timer, also from its own callback
      search_timer_.start();
    }
  }

  void publishFootsteps() {
    if (!replanner_->hasTrajectory()) return;
    replan_msgs::Footsteps msg;
    const int64_t k = currentCycle();
    std::vector<Footstep> pending;
    for (const PlannedStep& p : replanner_->pending()) pending.push_back(p.foot);
    footstepsToMsg(replanner_->trajectory(), replanner_->stepInProgress(k), replanner_->firstUncommitted(k),
                   replanner_->trajectoryId(), frame_id_, ros::Time::now(), &msg, pending);
    footsteps_pub_.publish(msg);
  }

  void publishVolumes() {
    if (!replanner_->hasTrajectory() || volumes_pub_.getNumSubscribers() == 0) return;
    const LowerBodyTrajectory& t = replanner_->trajectory();
    const auto& actions = replanner_->actions();
    const int from = replanner_->stepInProgress(currentCycle());
    std::vector<std::vector<PieceHit>> steps;
    Footstep last[2] = {t.footsteps[0], t.footsteps[1]};
    int previous = -1;
    for (size_t j = 0; j < t.timing.size(); ++j) {
      const Footstep& f = t.footsteps[j + 2];
      const Footstep& support = last[static_cast<int>(otherSide(f.side))];
      if (static_cast<int>(j) >= from && static_cast<int>(j) < from + kVolumeMarkers) {
        const int prev = previous >= 0 ? previous : checker_->stanceAction(support, last[static_cast<int>(f.side)]);
        steps.emplace_back();
        checker_->volumeChecker().stepPieces(support.pose, support.side, prev, actions[j], &steps.back());
      }
      last[static_cast<int>(f.side)] = f;
      previous = actions[j];
    }
    volumes_pub_.publish(sweptVolumeMarkers(steps, kVolumeMarkers, frame_id_, ros::Time::now(), "swept_volumes"));
  }

  void publishCells() {
    if (cells_pub_.getNumSubscribers() == 0 || map_->revision() == cells_revision_) return;
    cells_revision_ = map_->revision();
    cells_pub_.publish(occupiedCellMarkers(map_->octree(), frame_id_, ros::Time::now()));
  }

  void publishStatus() { status_pub_.publish(status()); }

  void publishDiagnostics() {
    diagnostic_msgs::DiagnosticArray diag;
    diag.header.stamp = ros::Time::now();
    diag.status.push_back(plannerDiagnostic(status(), robot_name_, last_lost_));
    diagnostics_pub_.publish(diag);
  }

  replan_msgs::PlannerStatus status() {
    replan_msgs::PlannerStatus s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = frame_id_;
    s.state = started_ ? static_cast<uint8_t>(replanner_->state())
                       : static_cast<uint8_t>(replan_msgs::PlannerStatus::STATE_IDLE);
    s.plan_id = replanner_->trajectoryId();
    s.replan_reason = last_reason_;
    s.message = last_message_;
    s.planning_time_ms = last_planning_ms_;
    s.replan_latency_ms = last_latency_ms_;
    s.latency_source = last_latency_source_;
    s.replans = static_cast<uint32_t>(replanner_->replans());
    s.failures = static_cast<uint32_t>(replanner_->failures());
    s.reanchors = static_cast<uint32_t>(replanner_->reanchors());
    s.preemptions = static_cast<uint32_t>(replanner_->preemptions());
    s.committed_saved = static_cast<uint32_t>(replanner_->committedSaved());
    s.committed_lost = static_cast<uint32_t>(replanner_->committedLost());
    s.escapes = static_cast<uint32_t>(replanner_->escapes());
    s.warning_time_s = last_warning_time_s_;
    s.change_step = last_change_step_;
    s.change = last_change_;
    s.change_refused = last_change_refused_;
    s.warning_time_samples = static_cast<uint32_t>(replanner_->warningTimeSamples());
    s.rejected_inputs = rejected_inputs_;
    s.steps_remaining = replanner_->hasTrajectory() ? static_cast<int32_t>(replanner_->trajectory().timing.size()) -
                                                          replanner_->stepInProgress(currentCycle())
                                                    : 0;
    return s;
  }

  // Swept volumes shown: the step in progress and the next. A step's volume is about 180 boxes; more steps drew a
  // blue tangle over the robot, standing or walking slowly.
  static constexpr int kVolumeMarkers = 2;
  // Clouds waiting for their transform: the newest matter, an older one is dropped (and counted) when a third comes.
  static constexpr uint32_t kCloudsWaitingForTf = 2;
  static constexpr double kTfWarmUp = 1.0;  // s after subscribing to tf: /tf_static and the first /tf arrive

  ros::NodeHandle nh_, pnh_{"~"};
  std::vector<ros::Subscriber> subs_;
  ros::Publisher trajectory_pub_, footsteps_pub_, status_pub_, volumes_pub_, cells_pub_, motion_pub_,
      motion_markers_pub_, diagnostics_pub_;
  static constexpr double kMotionRate = 20.0;  // Hz, obstacle motion estimates published at most
  ObstacleMotionEstimator motion_;
  ros::Time last_motion_published_;
  ros::SteadyTimer timer_, cells_timer_, search_timer_, diagnostics_timer_;
  tf2_ros::Buffer tf_buffer_;
  PlannerNodeParameters node_params_;
  MeasuredStanceParameters measured_params_;
  std::string sole_frames_[2];
  std::array<uint64_t, 5> measured_counts_{};  // by SoleLookupStatus
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> cloud_filter_;
  std::string robot_name_, cache_dir_, frame_id_;
  Eigen::AlignedBox2d floor_;
  Pose2D start_;
  PlannerParameters planner_params_;
  ReplannerParameters replanner_params_;
  PlanningSetup setup_;
  std::shared_ptr<OccupancyMap> map_;
  std::shared_ptr<FloorZones> zones_;
  std::shared_ptr<EnvironmentStepChecker> checker_;
  std::unique_ptr<Replanner> replanner_;
  std::vector<std::string> joint_names_;
  ros::Time last_obstacles_stamp_, last_cloud_stamp_, last_goal_stamp_, last_zones_stamp_;
  double last_cloud_wall_ = -1e9;
  bool started_ = false, have_state_ = false;
  int64_t state_cycle_ = 0;
  double state_dt_ = 0.005, state_time_ = 0.0;  // ROS time (s) at which the last controller state was current
  uint8_t state_mode_ = 0;
  uint64_t rejected_inputs_ = 0, teleports_ = 0, clouds_dropped_ = 0, server_rejections_ = 0, cells_revision_ = ~0ULL;
  uint64_t clouds_integrated_ = 0, clouds_waited_ = 0, clouds_replaced_ = 0, cloud_points_used_ = 0,
           cloud_points_non_finite_ = 0;
  std::map<const sensor_msgs::PointCloud2*, double> waiting_since_;  // wall time each cloud waiting for tf arrived
  double max_tf_wait_ms_ = 0.0, tf_listening_since_ = 0.0;
  std::string last_reason_, last_message_;
  double last_planning_ms_ = 0.0, last_latency_ms_ = 0.0, last_warning_time_s_ = 0.0;
  uint8_t last_latency_source_ = replan_msgs::PlannerStatus::LATENCY_NONE;
  // The last reaction to an invalid step (PlannerStatus change_*).
  int32_t last_change_step_ = -1;
  uint8_t last_change_ = replan_msgs::PlannerStatus::CHANGE_NONE;
  std::string last_change_refused_;
  std::string last_lost_;  // why the last committed step was lost (the diagnostics' message)
  ObstacleChangeWatch obstacle_watch_;
  ros::CallbackQueue watch_queue_;
  ros::Subscriber watch_sub_;
  std::unique_ptr<ros::AsyncSpinner> watch_spinner_;
};

}  // namespace
}  // namespace replan

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner");
  replan::PlannerNode node;
  if (!node.init()) return 1;
  ros::spin();
  return 0;
}
