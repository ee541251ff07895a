// The 200 Hz controller node: parameters, topics and the loop's status; everything else is in
// replan_control (ControlLoop, TopicRobotInterface).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <replan_msgs/ControllerState.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/StartSignal.h>
#include <ros/ros.h>

#include <cmath>
#include <memory>

#include "replan_control/control_loop.h"
#include "replan_control/ros/controller_node_parameters.h"
#include "replan_control/ros/conversions.h"
#include "replan_control/ros/lockstep_cycle_clock.h"
#include "replan_control/ros/topic_robot_interface.h"
#include "replan_control/standing_posture.h"
#include "replan_ros/diagnostic_values.h"
#include "replan_ros/header_checks.h"
#include "replan_ros/parameter_reader.h"
#include "replan_ros/ros_log_sink.h"
#include "replan_ros/steady_timer.h"

using namespace replan;
using namespace replan::control;

namespace {

// s: a rejected input is logged at most once per period and call site, with the running count, so that a flood of
// garbage does not flood the log; every rejection is counted (diagnostics: inputs_rejected).
constexpr double kRejectionLogPeriod = 5.0;

class ControllerNode {
 public:
  bool init() {
    installRosLogSink();
    ParameterReader p(pnh_);
    const std::string robot_name = p.text("robot", "hrp2c");
    ControlLoopConfig c;
    p.read(ControlLoopConfig::parameterTable(), &c);
    ControllerNodeParameters np;
    p.read(ControllerNodeParameters::parameterTable(), &np);
    const Pose2D start(np.start_x, np.start_y, np.start_yaw);
    state_rate_ = np.state_rate;
    const double sim_connect_timeout = np.sim_connect_timeout;
    frame_id_ = p.text("frame_id", "map");
    std::string error;
    if (!p.ok() || !c.validate(&error)) {
      ROS_FATAL("controller: bad parameters: %s%s", p.errors().c_str(), error.c_str());
      return false;
    }
    robot_ = loadRobotShared(robot_name, &error);
    if (!robot_) {
      ROS_FATAL("controller: cannot load robot '%s': %s", robot_name.c_str(), error.c_str());
      return false;
    }
    leg_names_ = robot_->legJointNames();
    ControlSample initial;
    if (!standingSample(*robot_, start, &initial, &error)) {
      ROS_FATAL("controller: no standing posture for '%s': %s", robot_name.c_str(), error.c_str());
      return false;
    }
    std::vector<std::string> names;
    for (int j : robot_->model.actuatedJoints()) names.push_back(robot_->model.joints()[static_cast<size_t>(j)].name);
    robot_interface_ = std::make_unique<TopicRobotInterface>(nh_, "joint_command", "measured_state", names, frame_id_);
    loop_ = std::make_unique<ControlLoop>(*robot_, c, robot_interface_.get(), nullptr);
    loop_->setInitialPosture(initial);
    // Under use_sim_time (a lockstep simulator) the loop follows the measured states' boundaries instead of
    // CLOCK_MONOTONIC.
    if (ros::Time::isSimTime()) {
      loop_->setClock(&lockstep_clock_);
      robot_interface_->followLockstep(&lockstep_clock_);
    }
    ROS_INFO("controller: cycle clock %s", loop_->clock().name());
    // A lockstep simulator holds its clock for the commands of a connected controller only: the loop starts once
    // the simulator is connected, so that no command is lost and no tick passes unwaited before it.
    if (ros::Time::isSimTime() && !robot_interface_->waitForSubscriber(sim_connect_timeout)) {
      ROS_WARN("controller: no subscriber on %s after %.0f s; starting the loop anyway",
               ros::names::resolve(nh_.getNamespace(), "joint_command").c_str(), sim_connect_timeout);
    }

    state_pub_ = nh_.advertise<replan_msgs::ControllerState>("controller/state", 5, true);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    trajectory_sub_ = nh_.subscribe("trajectory", 10, &ControllerNode::onTrajectory, this);
    start_sub_ = nh_.subscribe("start", 10, &ControllerNode::onStart, this);
    loop_->start();
    collect_timer_ = createSteadyTimer(nh_, 0.05, [this] { loop_->collect(); });
    state_timer_ = createSteadyTimer(nh_, 1.0 / state_rate_, [this] { publishState(); });
    ROS_INFO("controller: %s, %d actuated joints, holding the standing posture until the start signal",
             robot_name.c_str(), robot_->model.numActuated());
    return true;
  }

  void shutdown() {
    if (loop_) loop_->shutdown();
  }

 private:
  void onStart(const replan_msgs::StartSignal::ConstPtr& msg) {
    if (msg->command == replan_msgs::StartSignal::START) {
      ROS_INFO("controller: start signal");
      loop_->requestStart();
    } else if (msg->command == replan_msgs::StartSignal::STOP) {
      ROS_INFO("controller: stop signal: finishing the current step, then holding");
      loop_->requestStop();
    } else {
      ++rejected_inputs_;
      ROS_WARN_THROTTLE(kRejectionLogPeriod,
                        "controller: ignored a start signal with unknown command %u (%lu inputs "
                        "rejected so far)",
                        msg->command, static_cast<unsigned long>(rejected_inputs_));
    }
  }

  void onTrajectory(const replan_msgs::LowerBodyTrajectory::ConstPtr& msg) {
    std::string reason;
    SubmitStatus status = SubmitStatus::kMalformed;
    if (msg->start_index < 0) {
      reason = "negative start index " + std::to_string(msg->start_index);
    } else if (msg->joint_names != leg_names_) {
      reason = "joint names do not match the robot's leg joints";
    } else if (!(std::abs(msg->dt - loop_->config().dt) < 1e-9)) {
      reason = "dt " + std::to_string(msg->dt) + " is not the controller period";
    } else if (!checkFrame(msg->header.frame_id, frame_id_, &reason)) {
      // refused: checkFrame gave the reason
    } else if (msg->samples.empty()) {
      status = loop_->submitEmpty(msg->start_index, msg->id, &reason);
    } else if (fromMessage(*msg, &samples_, &reason)) {
      status = loop_->submit(msg->start_index, samples_, msg->id, &reason);
    }
    if (status == SubmitStatus::kAccepted) {
      ROS_INFO("controller: trajectory %u accepted: %zu samples from cycle %ld", msg->id, msg->samples.size(),
               static_cast<long>(msg->start_index));
    } else {
      ++rejected_inputs_;
      ROS_WARN_THROTTLE(kRejectionLogPeriod, "controller: trajectory %u refused (%s): %s (%lu inputs rejected so far)",
                        msg->id, toString(status), reason.c_str(), static_cast<unsigned long>(rejected_inputs_));
    }
  }

  void publishState() {
    const ControlLoopStatus s = loop_->status();
    const LatenessSnapshot t = loop_->statistics().snapshot();
    const RealtimeSetup& rt = loop_->realtimeSetup();
    replan_msgs::ControllerState msg;
    // The time of the cycle it reports, so that the server extrapolates the cycle from an exact pair (in lockstep
    // this node's ROS time follows /clock_display, at 20 Hz).
    msg.header.stamp = robot_interface_->stampOf(s.cycle_deadline_ns);
    msg.header.frame_id = frame_id_;
    msg.mode = static_cast<uint8_t>(s.mode);
    msg.cycle = s.cycle;
    msg.dt = loop_->config().dt;
    msg.buffer_end = s.buffer_end;
    msg.active_trajectory_id = s.active_trajectory_id;
    msg.trajectories_applied = s.trajectories_applied;
    msg.trajectories_refused = s.trajectories_refused;
    msg.late_cycles = t.late_cycles;
    msg.late_threshold_us = t.late_threshold_us;
    msg.underruns = t.underruns;
    msg.overruns = t.overruns;
    msg.lateness_p50_us = t.p50_us;
    msg.lateness_p99_us = t.p99_us;
    msg.lateness_p999_us = t.p999_us;
    msg.lateness_max_us = t.max_us;
    msg.histogram_bin_us = t.histogram_bin_us;
    msg.lateness_histogram = t.histogram;
    msg.realtime_scheduling = rt.realtime_scheduling;
    msg.memory_locked = rt.memory_locked;
    int64_t held_cycle = 0;
    toMessage(loop_->heldSample(&held_cycle), &msg.last_sample);
    state_pub_.publish(msg);

    diagnostic_msgs::DiagnosticArray diag;
    diag.header.stamp = msg.header.stamp;
    diagnostic_msgs::DiagnosticStatus d;
    d.name = "replan_control: 200 Hz loop";
    d.hardware_id = robot_->config.name;
    d.level = diagnostic_msgs::DiagnosticStatus::OK;
    d.message = toString(s.mode);
    if (!rt.realtime_scheduling || !rt.memory_locked) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message += "; no SCHED_FIFO or mlockall";
    }
    if (t.late_cycles > 0 || robot_interface_->dropped() > 0) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message += "; late cycles or dropped commands";
    }
    auto add = [&d](const std::string& key, const std::string& value) { addDiagnosticValue(&d, key, value); };
    add("cycle", std::to_string(s.cycle));
    add("cycles", std::to_string(t.cycles));
    add("late_cycles", std::to_string(t.late_cycles));
    add("underruns", std::to_string(t.underruns));
    add("overruns", std::to_string(t.overruns));
    add("lateness_p50_us", std::to_string(t.p50_us));
    add("lateness_p99_us", std::to_string(t.p99_us));
    add("lateness_p999_us", std::to_string(t.p999_us));
    add("lateness_max_us", std::to_string(t.max_us));
    add("buffer_end", std::to_string(s.buffer_end));
    add("trajectories_applied", std::to_string(s.trajectories_applied));
    add("trajectories_refused", std::to_string(s.trajectories_refused));
    add("inputs_rejected", std::to_string(rejected_inputs_));
    add("commands_published", std::to_string(robot_interface_->published()));
    add("commands_dropped", std::to_string(robot_interface_->dropped()));
    add("measured_states_rejected", std::to_string(robot_interface_->measuredRejected()));
    add("sched_fifo", rt.scheduling_message);
    add("mlockall", rt.memory_message);
    diag.status.push_back(d);
    diagnostics_pub_.publish(diag);
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::shared_ptr<const Robot> robot_;
  std::vector<std::string> leg_names_;
  LockstepCycleClock lockstep_clock_;  // before the interface, which it must outlive (its queue holds a subscription)
  std::unique_ptr<TopicRobotInterface> robot_interface_;
  std::unique_ptr<ControlLoop> loop_;
  std::vector<ControlSample> samples_;
  ros::Publisher state_pub_, diagnostics_pub_;
  ros::Subscriber trajectory_sub_, start_sub_;
  ros::SteadyTimer collect_timer_, state_timer_;
  double state_rate_ = 5.0;
  std::string frame_id_;
  uint64_t rejected_inputs_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller");
  ControllerNode node;
  if (!node.init()) return 1;
  ros::spin();
  node.shutdown();
  return 0;
}
