// The simulator node: a thin ROS shell around replan_bullet_sim's ROS-free world.
//
// Everything is loaded and validated before the first topic is advertised: a bad scenario or parameter makes the node
// exit non-zero with the reason, never run half-way.
#include <geometry_msgs/TransformStamped.h>
#include <replan_msgs/Contacts.h>
#include <replan_msgs/ControllerState.h>
#include <replan_msgs/FloorZones.h>
#include <replan_msgs/Goal.h>
#include <replan_msgs/JointCommand.h>
#include <replan_msgs/MeasuredState.h>
#include <replan_msgs/Obstacles3D.h>
#include <replan_msgs/PlannerStatus.h>
#include <replan_msgs/ServerStatus.h>
#include <replan_msgs/StartSignal.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <future>
#include <memory>
#include <unordered_map>

#include "obstacle_message.h"
#include "replan_bullet_sim/depth_camera.h"
#include "replan_bullet_sim/mocap_emulator.h"
#include "replan_bullet_sim/obstacle_overrides.h"
#include "replan_bullet_sim/process_cpu.h"
#include "replan_bullet_sim/run_monitor.h"
#include "replan_bullet_sim/scene_loader.h"
#include "replan_bullet_sim/standing_posture.h"
#include "replan_bullet_sim/step_pacer.h"
#include "replan_core/common/logger.h"
#include "replan_core/common/realtime_setup.h"
#include "replan_ros/geometry_conversions.h"
#include "replan_ros/parameter_reader.h"
#include "replan_ros/ros_log_sink.h"
#include "ros_controller_link.h"
#include "sim_node_parameters.h"
#include "stack_processes.h"

namespace replan {
namespace sim {
namespace {

// Reads a private parameter, logging the resolved value once.
template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  T value;
  pnh.param<T>(name, value, fallback);
  std::ostringstream os;
  os << value;
  ROS_INFO("bullet_sim: %s = %s", name.c_str(), os.str().c_str());
  return value;
}

Eigen::Isometry3d xyzRpy(const std::vector<double>& v) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (v.size() != 6) return t;
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  t.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

class BulletSimNode {
 public:
  BulletSimNode() : nh_(), pnh_("~") {}

  bool init(std::string* error);
  void run();

 private:
  /// What init() reads besides the members it sets directly; consumed by the set-up phases.
  struct SetupParameters {
    std::string scenario_path;
    std::string robot_override;
    WorldOptions world;
    MocapOptions mocap;
    int camera_enabled = -1;  ///< -1: as the scenario says; 0, 1: the launch argument's
    DepthCameraOptions camera;
    std::string camera_link;
    std::vector<double> camera_offset;
    double fall_min_waist_height_ratio = 0.6;  ///< of the robot's standing waist height
    double fall_max_tilt = RunMonitorOptions().fall.max_tilt;
  };
  // init()'s phases, in order: everything that can fail comes before the first topic.
  bool readParameters(std::string* error);
  bool loadSceneAndRobot(std::string* error);
  bool buildWorld(std::string* error);
  bool makeSensors(std::string* error);
  bool makeCamera(std::string* error);
  bool makeMonitors(std::string* error);
  void advertise();
  void publishStatics();
  // run()'s phases.
  void startRun();
  /// The CPU budget of the stack's nodes, from the start signal to the end of the run.
  void openCpuWindow();
  std::string closeCpuWindow();
  void awaitCommand();
  void moveObstacles(double run_time);
  void applyGoalChanges(double run_time);
  void publishFlows(int64_t step);
  bool endRun(RunState state, double* end_at, std::string* end_reason);

  void onCommand(const replan_msgs::JointCommand::ConstPtr& msg);
  void onStart(const replan_msgs::StartSignal::ConstPtr& msg);
  void onPlanner(const replan_msgs::PlannerStatus::ConstPtr& msg);
  void onServer(const replan_msgs::ServerStatus::ConstPtr& msg);
  void onController(const replan_msgs::ControllerState::ConstPtr& msg);
  void onOverride(const replan_msgs::Obstacles3D::ConstPtr& msg);
  ros::Time stamp() const { return lockstep_ ? ros::Time(kClockOffset + world_.time()) : ros::Time::now(); }
  double runTime() const { return start_time_ < 0.0 ? -1.0 : world_.time() - start_time_; }
  void publishGoal(const Pose2D& goal);
  void publishMeasuredState();
  void publishJointStatesAndTf();
  void publishContacts();
  void publishMocap();
  void publishMarkers();
  /// /clock now; with `display_too`, /clock_display as well.
  void publishClock(bool display_too = true);
  /// The current boundary: its measured state (a lockstep controller's tick), then in lockstep /clock and
  /// /clock_display.
  void publishBoundary();
  void publishCamera();
  void finish(const std::string& reason);

  static constexpr double kClockOffset = 1.0;  // ros::Time(0) means "unset"; the sim clock starts at 1 s

  ros::NodeHandle nh_, pnh_;
  SetupParameters setup_;
  SimScene scene_;
  std::shared_ptr<const Robot> robot_;
  SimulatedWorld world_;
  std::unique_ptr<RunMonitor> monitor_;
  std::unique_ptr<MocapEmulator> mocap_;
  std::unique_ptr<ObstacleOverrides> overrides_;
  std::unique_ptr<DepthCamera> camera_;
  int camera_link_ = -1;
  Eigen::Isometry3d camera_offset_ = Eigen::Isometry3d::Identity();
  double camera_period_ = 0.1, next_camera_ = 0.0;

  bool lockstep_ = false;
  double lockstep_timeout_ = 1.0;
  double lockstep_startup_timeout_ = 30.0;  // wall s for a connected controller's first command
  double lockstep_speed_ = 1.0;             // at most this times real time; 0 = as fast as the controller answers
  int realtime_priority_ = 70;              // SCHED_FIFO for the physics thread on the wall clock
  LagStatistics command_age_;               // accepted commands: physics time of arrival - stamp
  RealtimeSetup realtime_;
  bool wait_for_start_ = true;
  bool publish_goal_ = true;
  bool publish_floor_zones_ = true;
  bool shutdown_on_end_ = true;
  bool publish_sole_tf_ = false;
  std::string result_path_;
  double start_time_ = -1.0;
  std::future<std::unique_ptr<CpuBudget>> cpu_window_;
  size_t next_goal_change_ = 0;
  bool finished_ = false;
  ros::WallTime wall_start_;
  MonotonicPacingClock pacing_clock_;
  std::unique_ptr<StepPacer> pacer_;
  std::unique_ptr<RosControllerLink> link_;
  // Physics steps per control boundary (5 ms), joint state (~joint_state_rate), contacts (20 ms) and markers (0.5 s).
  int control_steps_ = 1, publish_steps_ = 1, contact_steps_ = 1, marker_steps_ = 1, clock_steps_ = 1,
      display_clock_steps_ = 1;
  double clock_rate_ = 200.0, display_clock_rate_ = 20.0, joint_state_rate_ = 50.0;

  std::unordered_map<std::string, int> joint_index_;
  Eigen::VectorXd cmd_q_, cmd_qd_, q_, qd_, state_q_, state_qd_;
  int64_t last_cycle_ = -1;
  uint64_t rejected_commands_ = 0, rejected_states_ = 0;

  RunResult status_;  // the fields read from the planner, server and controller
  uint32_t last_plan_id_ = 0;
  uint32_t last_warning_time_samples_ = 0;  // of the last planner status

  ros::Subscriber command_sub_, start_sub_, planner_sub_, server_sub_, controller_sub_, override_sub_;
  ros::Publisher zones_pub_, joint_state_pub_, measured_pub_, contacts_pub_, mocap_pub_, goal_pub_, markers_pub_,
      camera_pub_, clock_pub_, display_clock_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;
};

bool BulletSimNode::init(std::string* error) {
  // ---- Everything that can fail, before any topic exists. ----
  if (!readParameters(error) || !loadSceneAndRobot(error) || !buildWorld(error) || !makeSensors(error) ||
      !makeMonitors(error))
    return false;
  // ---- Topics. ----
  advertise();
  publishStatics();
  return true;
}

bool BulletSimNode::readParameters(std::string* error) {
  SetupParameters& p = setup_;
  p.scenario_path = param<std::string>(pnh_, "scenario", "");
  // The scenario names its robot; ~robot overrides it (and names the robot when there is no scenario).
  p.robot_override = param<std::string>(pnh_, "robot", "");

  // The tables' parameters: each read with its struct's default and range, logged once.
  ParameterReader reader(pnh_);
  for (const char* moved : {"robot_friction", "collision_margin", "self_collision"}) {
    if (pnh_.hasParam(moved)) {
      *error = std::string("~") + moved + " is now ~humanoid/" +
               (std::string(moved) == "robot_friction" ? "friction" : moved) + " (docs/PARAMETERS.md)";
      return false;
    }
  }
  reader.read(WorldOptions::parameterTable(), &p.world);
  reader.read(HumanoidOptions::parameterTable(), &p.world.humanoid, "humanoid/");
  reader.read(ServoOptions::parameterTable(), &p.world.servo, "servo/");
  reader.read(MocapOptions::parameterTable(), &p.mocap, "mocap/");

  // The camera: the scenario may ask for it; the launch argument (a string "", "true" or "false") overrides.
  // Given on the command line (_camera/enabled:=true) it arrives as a bool, from the launch file as a string.
  XmlRpc::XmlRpcValue camera_arg;
  if (pnh_.getParam("camera/enabled", camera_arg)) {
    if (camera_arg.getType() == XmlRpc::XmlRpcValue::TypeBoolean) {
      p.camera_enabled = static_cast<bool>(camera_arg) ? 1 : 0;
    } else if (camera_arg.getType() == XmlRpc::XmlRpcValue::TypeString &&
               (static_cast<std::string>(camera_arg) == "true" || static_cast<std::string>(camera_arg) == "false")) {
      p.camera_enabled = static_cast<std::string>(camera_arg) == "true" ? 1 : 0;
    } else if (!(camera_arg.getType() == XmlRpc::XmlRpcValue::TypeString &&
                 static_cast<std::string>(camera_arg).empty())) {
      *error = "~camera/enabled must be true, false or \"\" (as the scenario says)";
      return false;
    }
  }
  reader.read(DepthCameraOptions::parameterTable(), &p.camera, "camera/");
  p.camera_link = param<std::string>(pnh_, "camera/link", "head_link");
  pnh_.param("camera/offset", p.camera_offset, std::vector<double>{0.1, 0.0, 0.1, 0.0, 0.35, 0.0});

  SimNodeParameters np;
  np.fall_min_waist_height_ratio = p.fall_min_waist_height_ratio;
  np.fall_max_tilt = p.fall_max_tilt;
  reader.read(SimNodeParameters::parameterTable(), &np);
  if (!reader.ok()) {
    *error = "bad parameters: " + reader.errors();
    return false;
  }
  p.fall_min_waist_height_ratio = np.fall_min_waist_height_ratio;
  p.fall_max_tilt = np.fall_max_tilt;
  lockstep_ = np.lockstep;
  lockstep_timeout_ = np.lockstep_timeout;
  lockstep_speed_ = np.lockstep_speed;
  clock_rate_ = np.clock_rate;
  display_clock_rate_ = np.display_clock_rate;
  joint_state_rate_ = np.joint_state_rate;
  lockstep_startup_timeout_ = np.lockstep_startup_timeout;
  realtime_priority_ = np.realtime_priority;
  wait_for_start_ = np.wait_for_start;
  publish_goal_ = np.publish_goal;
  publish_floor_zones_ = np.publish_floor_zones;
  shutdown_on_end_ = np.shutdown_on_end;
  publish_sole_tf_ = np.publish_sole_tf;
  result_path_ = param<std::string>(pnh_, "result_path", "");
  return true;
}

bool BulletSimNode::loadSceneAndRobot(std::string* error) {
  if (!setup_.scenario_path.empty()) {
    if (!loadSimScene(setup_.scenario_path, &scene_, error)) return false;
  }
  if (!setup_.robot_override.empty()) scene_.robot = setup_.robot_override;
  robot_ = loadRobotShared(scene_.robot, error);
  return robot_ != nullptr;
}

bool BulletSimNode::buildWorld(std::string* error) {
  if (world_.init(robot_, setup_.world, error) != WorldStatus::kOk) return false;
  for (const SceneObstacle& o : scene_.sim_obstacles) {
    if (world_.addObstacle(o.body, error) < 0) return false;
  }
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  if (!standingPosture(*robot_, scene_.start, &base, &q, error)) return false;
  if (!world_.humanoid().setState(base, q) || !world_.motors().setTargets(q, Eigen::VectorXd::Zero(q.size()))) {
    *error = "the standing posture moves a welded joint";  // the posture and the welds both come from the config
    return false;
  }

  const RobotModel& model = robot_->model;
  for (int i = 0; i < model.numActuated(); ++i) joint_index_[model.joints()[model.actuatedJoints()[i]].name] = i;
  cmd_q_ = q;
  cmd_qd_ = Eigen::VectorXd::Zero(q.size());
  return true;
}

bool BulletSimNode::makeSensors(std::string* error) {
  if (!setup_.mocap.validate(error)) return false;
  mocap_ = std::make_unique<MocapEmulator>(setup_.mocap);
  std::vector<std::string> obstacle_ids;
  for (const ScenarioObstacle& o : scene_.obstacles) obstacle_ids.push_back(o.id);
  overrides_ = std::make_unique<ObstacleOverrides>(obstacle_ids);
  return makeCamera(error);
}

bool BulletSimNode::makeCamera(std::string* error) {
  const bool camera_on = setup_.camera_enabled < 0 ? scene_.sensors.depth_camera : setup_.camera_enabled == 1;
  ROS_INFO("bullet_sim: camera/enabled = %s", camera_on ? "true" : "false");
  if (!camera_on) return true;
  const DepthCameraOptions& co = setup_.camera;
  if (!co.validate(error)) return false;
  const std::string& link = setup_.camera_link;
  camera_link_ = robot_->model.linkIndex(link);
  if (camera_link_ < 0) {
    *error = "~camera/link: no link '" + link + "' in " + robot_->model.name();
    return false;
  }
  if (setup_.camera_offset.size() != 6) {
    *error = "~camera/offset must be [x, y, z, roll, pitch, yaw]";
    return false;
  }
  camera_offset_ = xyzRpy(setup_.camera_offset);
  camera_ = std::make_unique<DepthCamera>(co);
  camera_period_ = 1.0 / co.rate_hz;
  return true;
}

bool BulletSimNode::makeMonitors(std::string* error) {
  RunMonitorOptions ro;
  ro.fall.min_waist_height = setup_.fall_min_waist_height_ratio * robot_->config.standing_waist_height;
  ro.fall.max_tilt = setup_.fall_max_tilt;
  if (!ro.validate(error)) return false;
  monitor_ = std::make_unique<RunMonitor>(scene_, world_, ro);

  PacingOptions po;
  po.lockstep = lockstep_;
  po.time_step = world_.timeStep();
  po.speed = lockstep_speed_;
  po.command_timeout = lockstep_timeout_;
  po.startup_timeout = lockstep_startup_timeout_;
  pacer_ = std::make_unique<StepPacer>(po, &pacing_clock_);
  return true;
}

void BulletSimNode::advertise() {
  joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("/joint_states", 10);
  measured_pub_ = nh_.advertise<replan_msgs::MeasuredState>("measured_state", 10);
  contacts_pub_ = nh_.advertise<replan_msgs::Contacts>("sim/contacts", 10);
  mocap_pub_ = nh_.advertise<replan_msgs::Obstacles3D>("mocap/obstacles_3d", 10);
  goal_pub_ = nh_.advertise<replan_msgs::Goal>("goal", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("sim/markers", 1, true);
  if (publish_floor_zones_) zones_pub_ = nh_.advertise<replan_msgs::FloorZones>("floor_zones", 1, true);
  if (camera_) camera_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points", 2);
  if (lockstep_) {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    display_clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock_display", 10);
  }
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  link_ = std::make_unique<RosControllerLink>(
      &command_sub_, [this] { publishBoundary(); }, kClockOffset);
  command_sub_ =
      nh_.subscribe("joint_command", 10, &BulletSimNode::onCommand, this, ros::TransportHints().tcpNoDelay());
  start_sub_ = nh_.subscribe("start", 10, &BulletSimNode::onStart, this);
  planner_sub_ = nh_.subscribe("planner/status", 50, &BulletSimNode::onPlanner, this);
  server_sub_ = nh_.subscribe("server/status", 50, &BulletSimNode::onServer, this);
  controller_sub_ = nh_.subscribe("controller/state", 10, &BulletSimNode::onController, this);
  override_sub_ = nh_.subscribe("sim/obstacle_override", 10, &BulletSimNode::onOverride, this);
}

void BulletSimNode::publishStatics() {
  const RobotModel& model = robot_->model;
  std::vector<geometry_msgs::TransformStamped> statics(1);
  statics[0].header.stamp = stamp();
  statics[0].header.frame_id = "map";
  statics[0].child_frame_id = "odom";
  statics[0].transform.rotation.w = 1.0;  // ground truth: no odometry drift to correct
  if (camera_) {
    geometry_msgs::TransformStamped cam;
    cam.header.stamp = stamp();
    cam.header.frame_id = model.links()[camera_link_].name;
    cam.child_frame_id = "head_camera";
    cam.transform = toTransformMsg(camera_offset_);
    statics.push_back(cam);
  }
  static_tf_->sendTransform(statics);
  if (publish_floor_zones_) {
    replan_msgs::FloorZones zones;
    zones.header.stamp = stamp();
    zones.header.frame_id = "map";
    for (const FloorZoneSpec& z : scene_.floor_zones) {
      replan_msgs::FloorZone m;
      m.id = z.id;
      for (const Eigen::Vector2d& p : z.polygon) {
        geometry_msgs::Point32 v;
        v.x = static_cast<float>(p.x());
        v.y = static_cast<float>(p.y());
        m.polygon.points.push_back(v);
      }
      zones.zones.push_back(m);
    }
    zones_pub_.publish(zones);
  }
  ROS_INFO("bullet_sim: scenario '%s', robot '%s' (%.1f kg), %zu obstacles, %zu floor zones, %zu goal changes%s",
           scene_.name.c_str(), model.name().c_str(), model.totalMass(), scene_.obstacles.size(),
           scene_.floor_zones.size(), scene_.goal_changes.size(), camera_ ? ", depth camera" : "");
}

void BulletSimNode::onCommand(const replan_msgs::JointCommand::ConstPtr& msg) {
  const size_t n = msg->name.size();
  q_ = cmd_q_;  // candidates: a rejected message leaves the current command untouched
  qd_ = cmd_qd_;
  bool ok = n > 0 && msg->position.size() == n && (msg->velocity.empty() || msg->velocity.size() == n);
  // Time runs forward; only a restarted controller (cycle back to -1 or 0) may go back.
  if (ok && last_cycle_ >= 0 && msg->cycle < last_cycle_ && msg->cycle > 0) ok = false;
  for (size_t i = 0; ok && i < n; ++i) {
    auto it = joint_index_.find(msg->name[i]);
    const double v = msg->velocity.empty() ? 0.0 : msg->velocity[i];
    if (it == joint_index_.end() || !std::isfinite(msg->position[i]) || !std::isfinite(v)) {
      ok = false;
      break;
    }
    q_[it->second] = msg->position[i];
    qd_[it->second] = v;
  }
  if (!ok) {
    ++rejected_commands_;
    ROS_WARN_THROTTLE(
        1.0, "bullet_sim: rejected a joint command (sizes, unknown joint, non-finite or old cycle); %lu so far",
        static_cast<unsigned long>(rejected_commands_));
    return;
  }
  // A welded joint cannot follow: the whole command is refused rather than played without it.
  if (const int w = world_.humanoid().weldViolation(q_, &qd_); w >= 0) {
    ++rejected_commands_;
    ROS_WARN_THROTTLE(1.0,
                      "bullet_sim: rejected a joint command: joint '%s' is welded at %.6f rad (~humanoid/"
                      "weld_upper_body), commanded %.6f rad, %.6f rad/s; %lu rejected so far",
                      robot_->model.joints()[robot_->model.actuatedJoints()[w]].name.c_str(),
                      world_.humanoid().weldedPosition(w), q_[w], qd_[w],
                      static_cast<unsigned long>(rejected_commands_));
    return;
  }
  cmd_q_ = q_;
  cmd_qd_ = qd_;
  last_cycle_ = msg->cycle;
  link_->accepted(msg->header.stamp);
  // On the wall clock a command reaches the physics some time after the instant it is stamped for (transport, and
  // the step at which the callbacks run); the servo target is extrapolated over that age. Lockstep: age 0.
  const double age = (stamp() - msg->header.stamp).toSec();
  command_age_.record(static_cast<int64_t>(std::max(0.0, age) * 1e9));
  world_.motors().setTargets(cmd_q_, cmd_qd_, lockstep_ ? 0.0 : age);
  if (start_time_ < 0.0 && !wait_for_start_) {
    start_time_ = world_.time();
    openCpuWindow();
  }
}

void BulletSimNode::onStart(const replan_msgs::StartSignal::ConstPtr& msg) {
  if (msg->command == replan_msgs::StartSignal::START && start_time_ < 0.0) {
    start_time_ = world_.time();
    openCpuWindow();
    ROS_INFO("bullet_sim: start signal at sim time %.3f s", start_time_);
    if (publish_goal_) publishGoal(scene_.goal);
  }
}

void BulletSimNode::onPlanner(const replan_msgs::PlannerStatus::ConstPtr& msg) {
  // A latency sample per new trajectory that answered an update (the planner reports none for periodic ones); a
  // replan that sent nothing leaves the previous latency in the status, which must not be counted again. The
  // replanning latency is the environment's; a new goal's query is reported apart.
  if (msg->plan_id != last_plan_id_) {
    if (msg->replan_latency_ms > 0.0 && std::isfinite(msg->replan_latency_ms)) {
      if (msg->latency_source == replan_msgs::PlannerStatus::LATENCY_ENVIRONMENT)
        status_.replan_latencies_ms.push_back(msg->replan_latency_ms);
      else if (msg->latency_source == replan_msgs::PlannerStatus::LATENCY_GOAL)
        status_.goal_latencies_ms.push_back(msg->replan_latency_ms);
    }
    last_plan_id_ = msg->plan_id;
  }
  // A warning-time sample per reaction that has one: the count says when the status carries a new one.
  if (msg->warning_time_samples > last_warning_time_samples_ && std::isfinite(msg->warning_time_s)) {
    status_.warning_times_s.push_back(msg->warning_time_s);
    last_warning_time_samples_ = msg->warning_time_samples;
  }
  status_.replans = msg->replans;
  status_.committed_steps_saved = msg->committed_saved;
  status_.escape_steps = msg->escapes;
  status_.committed_steps_lost = msg->committed_lost;
}

void BulletSimNode::onServer(const replan_msgs::ServerStatus::ConstPtr& msg) {
  status_.trajectories_rejected = msg->rejected;
}

void BulletSimNode::onController(const replan_msgs::ControllerState::ConstPtr& msg) {
  // The run result reports these figures: a malformed or stale state must not overwrite them.
  const bool ok = msg->mode <= replan_msgs::ControllerState::MODE_STOPPING && msg->cycle >= 0 &&
                  std::isfinite(msg->dt) && msg->dt > 0.0 && std::isfinite(msg->late_threshold_us) &&
                  std::isfinite(msg->histogram_bin_us) && std::isfinite(msg->lateness_max_us);
  if (!ok || (status_.controller.received && static_cast<uint64_t>(msg->cycle) < status_.controller.cycles)) {
    ++rejected_states_;
    ROS_WARN_THROTTLE(5.0, "bullet_sim: rejected a controller state (bad field or cycle going back); %lu so far",
                      static_cast<unsigned long>(rejected_states_));
    return;
  }
  ControllerSummary& c = status_.controller;
  c.received = true;
  c.cycles = static_cast<uint64_t>(std::max<int64_t>(0, msg->cycle));
  if (std::abs(msg->late_threshold_us - 2500.0) < 1.0 || msg->histogram_bin_us <= 0.0) {
    c.late_cycles_over_2_5ms = msg->late_cycles;
  } else {
    uint64_t late = 0;  // the controller counts against another threshold: recount from its histogram
    for (size_t b = 0; b < msg->lateness_histogram.size(); ++b) {
      if (b * msg->histogram_bin_us >= 2500.0) late += msg->lateness_histogram[b];
    }
    c.late_cycles_over_2_5ms = late;
  }
  c.lateness_p50_us = msg->lateness_p50_us;
  c.lateness_p99_us = msg->lateness_p99_us;
  c.lateness_p999_us = msg->lateness_p999_us;
  c.lateness_max_us = msg->lateness_max_us;
}

void BulletSimNode::onOverride(const replan_msgs::Obstacles3D::ConstPtr& msg) {
  // Only the ids and poses count; the shapes are the scenario's.
  for (const replan_msgs::Obstacle3D& o : msg->obstacles) {
    const geometry_msgs::Pose& p = o.pose;
    const OverrideStatus s =
        overrides_->set(msg->header.frame_id, o.id, Eigen::Vector3d(p.position.x, p.position.y, p.position.z),
                        Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z));
    if (s != OverrideStatus::kOk) {
      ROS_WARN_THROTTLE(1.0, "bullet_sim: obstacle override of '%s' rejected: %s (%lu rejected so far)", o.id.c_str(),
                        toString(s), static_cast<unsigned long>(overrides_->rejected()));
    }
  }
}

void BulletSimNode::publishGoal(const Pose2D& goal) {
  replan_msgs::Goal g;
  g.header.stamp = stamp();
  g.header.frame_id = "map";
  g.x = goal.x;
  g.y = goal.y;
  g.yaw = goal.yaw;
  g.tolerance_xy = scene_.goal_tolerance_xy;
  g.tolerance_yaw = scene_.goal_tolerance_yaw;
  goal_pub_.publish(g);
  monitor_->setGoal(goal);
}

void BulletSimNode::publishMeasuredState() {
  replan_msgs::MeasuredState m;
  m.header.stamp = stamp();
  m.header.frame_id = "map";
  const SimulatedHumanoid& h = world_.humanoid();
  m.base_pose = toPoseMsg(h.basePose());
  m.base_twist.linear = toVectorMsg(h.baseLinearVelocity());
  m.base_twist.angular = toVectorMsg(h.baseAngularVelocity());
  const FootForces& f = world_.footForces();
  m.zmp = toPointMsg(f.zmp);
  m.left_normal_force = f.normal_force[0];
  m.right_normal_force = f.normal_force[1];
  measured_pub_.publish(m);
}

void BulletSimNode::publishJointStatesAndTf() {
  const SimulatedHumanoid& h = world_.humanoid();
  const RobotModel& model = robot_->model;
  h.jointPositions(&state_q_);
  h.jointVelocities(&state_qd_);
  sensor_msgs::JointState js;
  js.header.stamp = stamp();
  for (int i = 0; i < model.numActuated(); ++i) {
    js.name.push_back(model.joints()[model.actuatedJoints()[i]].name);
    js.position.push_back(state_q_[i]);
    js.velocity.push_back(state_qd_[i]);
    js.effort.push_back(world_.motors().torques()[i]);
  }
  joint_state_pub_.publish(js);
  std::vector<geometry_msgs::TransformStamped> tfs;
  geometry_msgs::TransformStamped t;
  t.header.stamp = js.header.stamp;
  t.header.frame_id = "odom";
  t.child_frame_id = model.links()[model.rootLink()].name;
  const Eigen::Isometry3d base = h.basePose();
  t.transform = toTransformMsg(base);
  tfs.push_back(t);
  if (publish_sole_tf_) {
    for (int s = 0; s < 2; ++s) {
      const int sole = world_.soleLink(static_cast<Side>(s));
      t.header.frame_id = t.child_frame_id = "";
      t.header.frame_id = model.links()[model.rootLink()].name;
      t.child_frame_id = model.links()[sole].name;
      t.transform = toTransformMsg(base.inverse() * h.linkPose(sole));
      tfs.push_back(t);
    }
  }
  tf_->sendTransform(tfs);
}

void BulletSimNode::publishContacts() {
  replan_msgs::Contacts msg;
  msg.header.stamp = stamp();
  msg.header.frame_id = "map";
  for (const ActiveContact& a : monitor_->contacts().active()) {
    replan_msgs::Contact c;
    c.robot_link = robot_->model.links()[a.link].name;
    c.obstacle_id = scene_.obstacles[a.obstacle].id;
    c.depth = a.depth;
    c.position = toPointMsg(a.position);
    msg.contacts.push_back(c);
  }
  msg.total_events = monitor_->contacts().totalEvents();
  contacts_pub_.publish(msg);
}

void BulletSimNode::publishMocap() {
  const double t = world_.time();
  if (mocap_->due(t)) {
    std::vector<Eigen::Isometry3d> poses(world_.numObstacles());
    for (int i = 0; i < world_.numObstacles(); ++i) poses[i] = world_.obstaclePose(i);
    mocap_->capture(t, poses);
  }
  MocapFrame frame;
  while (mocap_->deliver(t, &frame)) {
    replan_msgs::Obstacles3D msg;
    msg.header.stamp = lockstep_ ? ros::Time(kClockOffset + frame.capture_time)
                                 : ros::Time::now() - ros::Duration(t - frame.capture_time);
    msg.header.frame_id = "map";
    for (size_t k = 0; k < frame.obstacles.size(); ++k)
      msg.obstacles.push_back(toObstacleMsg(scene_.sim_obstacles[frame.obstacles[k]], frame.poses[k]));
    mocap_pub_.publish(msg);
  }
}

void BulletSimNode::publishMarkers() {
  visualization_msgs::MarkerArray arr;
  const ros::Time now = stamp();
  for (int i = 0; i < world_.numObstacles(); ++i) {
    const SceneObstacle& o = scene_.sim_obstacles[i];
    visualization_msgs::Marker m;
    m.header.stamp = now;
    m.header.frame_id = "map";
    m.ns = "sim_obstacles";
    m.id = i;
    m.pose = toPoseMsg(world_.obstaclePose(i));
    m.color.r = 0.55f;
    m.color.g = 0.45f;
    m.color.b = 0.35f;
    m.color.a = 0.8f;
    switch (o.body.shape) {
      case ObstacleBody::Shape::kBox:
        m.type = visualization_msgs::Marker::CUBE;
        m.scale = toVectorMsg(o.body.size);
        break;
      case ObstacleBody::Shape::kCylinder:
        m.type = visualization_msgs::Marker::CYLINDER;
        m.scale = toVectorMsg(Eigen::Vector3d(2 * o.body.size.x(), 2 * o.body.size.x(), o.body.size.y()));
        break;
      case ObstacleBody::Shape::kSphere:
        m.type = visualization_msgs::Marker::SPHERE;
        m.scale = toVectorMsg(Eigen::Vector3d::Constant(2 * o.body.size.x()));
        break;
      case ObstacleBody::Shape::kMesh:
        m.type = visualization_msgs::Marker::MESH_RESOURCE;
        m.mesh_resource = o.mesh_uri;
        m.scale = toVectorMsg(Eigen::Vector3d::Constant(o.body.scale));
        break;
    }
    arr.markers.push_back(m);
  }
  for (size_t z = 0; z < scene_.floor_zones.size(); ++z) {
    visualization_msgs::Marker m;
    m.header.stamp = now;
    m.header.frame_id = "map";
    m.ns = "floor_zones";
    m.id = static_cast<int>(z);
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.pose.orientation.w = 1.0;
    m.scale.x = 0.02;
    m.color.r = 0.1f;
    m.color.g = 0.7f;
    m.color.b = 0.9f;
    m.color.a = 1.0f;
    const auto& poly = scene_.floor_zones[z].polygon;
    for (size_t k = 0; k <= poly.size(); ++k) {
      const Eigen::Vector2d& p = poly[k % poly.size()];
      m.points.push_back(toPointMsg(Eigen::Vector3d(p.x(), p.y(), 0.002)));
    }
    arr.markers.push_back(m);
  }
  markers_pub_.publish(arr);
}

void BulletSimNode::publishCamera() {
  const Eigen::Isometry3d pose = world_.humanoid().linkPose(camera_link_) * camera_offset_;
  std::vector<Eigen::Vector3f> points;
  camera_->render(world_, pose, &points);
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = stamp();
  cloud.header.frame_id = "head_camera";
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (const auto& p : points) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x;
    ++y;
    ++z;
  }
  camera_pub_.publish(cloud);
}

void BulletSimNode::publishBoundary() {
  publishMeasuredState();
  if (lockstep_) publishClock();
}

void BulletSimNode::publishClock(bool display_too) {
  rosgraph_msgs::Clock c;
  c.clock = stamp();
  clock_pub_.publish(c);
  if (display_too) display_clock_pub_.publish(c);
}

void BulletSimNode::finish(const std::string& reason) {
  if (finished_) return;
  finished_ = true;
  RunResult r = status_;
  monitor_->fill(world_, &r);
  r.end_reason = reason;
  const double wall = (ros::WallTime::now() - wall_start_).toSec();
  r.real_time_factor = wall > 0.0 ? world_.time() / wall : 0.0;
  r.clock = lockstep_ ? "lockstep" : "wall";
  r.lockstep_timeouts = pacer_->timeouts();
  r.lockstep_from = pacer_->lockstepFrom();
  r.sim_lag_p99_ms = pacer_->lag().percentileMs(0.99);
  r.sim_lag_max_ms = pacer_->lag().maxMs();
  r.sim_behind_real_time_s = pacer_->behindRealTime();
  r.command_age_p99_ms = command_age_.percentileMs(0.99);
  r.command_age_max_ms = command_age_.maxMs();
  r.servo_saturations = world_.motors().saturations();
  r.sim_realtime_scheduling = realtime_.realtime_scheduling;
  r.cpu_budget_json = closeCpuWindow();
  ROS_INFO(
      "bullet_sim: run ended (%s): reached_goal=%d fell=%d contacts=%lu zone_violations=%d steps=%d "
      "final error %.3f m / %.3f rad; %lu commands, %lu rejected; %lu obstacle overrides, %lu rejected",
      reason.c_str(), r.reached_goal, r.fell, static_cast<unsigned long>(r.robot_obstacle_contacts),
      r.floor_zone_violations, r.steps_executed, r.final_xy_error, r.final_yaw_error,
      static_cast<unsigned long>(link_->commands()), static_cast<unsigned long>(rejected_commands_),
      static_cast<unsigned long>(overrides_->accepted()), static_cast<unsigned long>(overrides_->rejected()));
  if (!result_path_.empty()) {
    std::string error;
    if (writeRunResult(r, result_path_, &error)) {
      ROS_INFO("bullet_sim: wrote %s", result_path_.c_str());
    } else {
      ROS_ERROR("bullet_sim: %s", error.c_str());
    }
  }
}

void BulletSimNode::openCpuWindow() {
  // The master and the nodes answer over XML-RPC, which may take a while: not on the physics loop.
  cpu_window_ = std::async(std::launch::async, [sim_s = world_.time()] {
    setNormalScheduling();  // a helper of the physics thread, not part of its real-time work
    auto budget = std::make_unique<CpuBudget>();
    budget->start(stackProcesses(), ros::WallTime::now().toSec(), sim_s);
    return budget;
  });
}

std::string BulletSimNode::closeCpuWindow() {
  if (!cpu_window_.valid()) return "";
  std::unique_ptr<CpuBudget> budget = cpu_window_.get();
  budget->finish(stackProcesses(), ros::WallTime::now().toSec(), world_.time());
  for (const auto& [name, p] : budget->processes()) {
    if (p.measured)
      ROS_INFO("bullet_sim: CPU of %s over the run: %.2f s, %.1f %% of a core (%.1f %% at real time)", name.c_str(),
               p.cpu_end_s - p.cpu_start_s, 100.0 * p.coreShare(budget->window()),
               100.0 * p.coreShare(budget->simWindow()));
  }
  return budget->toJson();
}

void BulletSimNode::run() {
  startRun();
  double end_at = -1.0;  // sim time at which to stop after the run ended (lets the fall or rest show)
  std::string end_reason = "shutdown";
  while (ros::ok()) {
    const int64_t k = world_.steps();
    // Lockstep serves the callbacks at the control boundaries, where it waits for the cycle's command; on the wall
    // clock every physics step does, so that a command acts within one step of its arrival, not of the next boundary.
    if (k % control_steps_ == 0) {
      ros::spinOnce();
      awaitCommand();
    } else if (!lockstep_) {
      ros::spinOnce();
    }
    const double rt = runTime();
    moveObstacles(rt);
    applyGoalChanges(rt);
    world_.step();
    const RunState state = monitor_->update(world_, runTime());
    publishFlows(k);
    if (endRun(state, &end_at, &end_reason)) break;
    // Pacing: real time, or in lockstep at most lockstep_speed times real time.
    if (pacer_->paceStep() && !lockstep_)
      ROS_WARN_THROTTLE(5.0, "bullet_sim: physics behind real time (%lu resyncs)",
                        static_cast<unsigned long>(pacer_->resyncs()));
  }
  finish(end_reason);
}

void BulletSimNode::startRun() {
  // On the wall clock the physics stands for the world, which never waits for the planner's search or the Python
  // nodes (docs/DESIGN.md, "Simulation and clocks"). Lockstep waits for the controller anyway.
  setRealtimePriority(lockstep_ ? 0 : realtime_priority_, &realtime_);
  if (lockstep_) realtime_.scheduling_message = "lockstep: the physics keeps the default scheduler";
  if (realtime_.realtime_scheduling || lockstep_) {
    ROS_INFO("bullet_sim: physics thread: %s", realtime_.scheduling_message.c_str());
  } else {
    ROS_WARN("bullet_sim: physics thread: %s; on the wall clock it may fall behind real time under load",
             realtime_.scheduling_message.c_str());
  }
  // Physics steps between two instants `period` s apart, a multiple of `grid` steps (at least one grid).
  const double dt = world_.timeStep();
  const auto stepsEvery = [dt](double period, int grid) {
    return grid * std::max(1, static_cast<int>(std::lround(period / (dt * grid))));
  };
  control_steps_ = stepsEvery(0.005, 1);
  publish_steps_ = stepsEvery(1.0 / joint_state_rate_, 1);
  contact_steps_ = stepsEvery(0.02, 1);
  marker_steps_ = stepsEvery(0.5, 1);
  // /clock on the control boundaries, the display clock on /clock's: it never shows an instant /clock has not.
  clock_steps_ = stepsEvery(1.0 / clock_rate_, control_steps_);
  display_clock_steps_ = stepsEvery(1.0 / display_clock_rate_, clock_steps_);
  if (!wait_for_start_) {
    start_time_ = 0.0;
    if (publish_goal_) publishGoal(scene_.goal);
  }
  publishMarkers();
  publishBoundary();  // the first one: a lockstep controller takes its first deadline from it
  wall_start_ = ros::WallTime::now();
  pacer_->start();
}

void BulletSimNode::awaitCommand() {
  // Lockstep: once a controller is connected, do not advance past a 5 ms boundary before it has sent the command of
  // that cycle (stamped with the boundary by a lockstep controller).
  const CommandWaitResult wait = pacer_->awaitCommand(world_.time(), link_.get());
  if (wait.outcome == CommandWait::kTimedOut) {
    ROS_WARN_THROTTLE(5.0, "bullet_sim: no controller command for t=%.3f s within %.1f s; advancing (%lu times)",
                      stamp().toSec(), wait.timeout_s, static_cast<unsigned long>(pacer_->timeouts()));
  } else if (wait.outcome == CommandWait::kFirstReceived) {
    ROS_INFO("bullet_sim: lockstep with the controller from t=%.3f s (its first command after %.2f s)", world_.time(),
             wait.waited_s);
  }
}

void BulletSimNode::moveObstacles(double run_time) {
  for (int i = 0; i < world_.numObstacles(); ++i) {
    if (const Eigen::Isometry3d* held = overrides_->pose(i)) {
      world_.setObstaclePose(i, *held);
    } else if (scene_.obstacles[i].moves()) {
      world_.setObstaclePose(i, scene_.obstacles[i].poseAt(std::max(0.0, run_time)));
    }
  }
}

void BulletSimNode::applyGoalChanges(double run_time) {
  while (run_time >= 0.0 && next_goal_change_ < scene_.goal_changes.size() &&
         run_time >= scene_.goal_changes[next_goal_change_].t) {
    if (publish_goal_) publishGoal(scene_.goal_changes[next_goal_change_].goal);
    ROS_INFO("bullet_sim: goal change %zu at t=%.2f s", next_goal_change_, run_time);
    ++next_goal_change_;
  }
}

void BulletSimNode::publishFlows(int64_t k) {
  // At each control boundary the state of that instant, then in lockstep /clock (at ~clock_rate: every node of the
  // stack receives it, rospy ones included). The state is the lockstep controller's tick; the simulator waits for the
  // command of that boundary at the top of the next step.
  if (world_.steps() % control_steps_ == 0) {
    publishMeasuredState();
    if (lockstep_ && world_.steps() % clock_steps_ == 0) publishClock(world_.steps() % display_clock_steps_ == 0);
  }
  if (k % publish_steps_ == 0) publishJointStatesAndTf();
  if (k % contact_steps_ == 0) publishContacts();
  if (k % marker_steps_ == 0) publishMarkers();
  if (scene_.sensors.motion_capture) publishMocap();
  if (camera_ && world_.time() >= next_camera_) {
    next_camera_ = world_.time() + camera_period_;
    publishCamera();
  }
}

bool BulletSimNode::endRun(RunState state, double* end_at, std::string* end_reason) {
  if (state != RunState::kRunning && *end_at < 0.0) {
    *end_reason = state == RunState::kFell ? "fell: " + monitor_->fall().reason() : toString(state);
    ROS_WARN_COND(state == RunState::kFell, "bullet_sim: the robot fell (%s)", monitor_->fall().reason().c_str());
    finish(*end_reason);
    *end_at = world_.time() + 1.0;
  }
  return *end_at >= 0.0 && world_.time() >= *end_at && shutdown_on_end_;
}

}  // namespace
}  // namespace sim
}  // namespace replan

int main(int argc, char** argv) {
  ros::init(argc, argv, "bullet_sim");
  replan::installRosLogSink();
  replan::sim::BulletSimNode node;
  std::string error;
  if (!node.init(&error)) {
    ROS_FATAL("bullet_sim: %s", error.c_str());
    std::fprintf(stderr, "bullet_sim: %s\n", error.c_str());
    return 1;
  }
  node.run();
  return 0;
}
