/// @file
/// The server's checks of an incoming φⁿ_lower before it may reach the 200 Hz controller: well formed,
/// within joint limits, early enough, continuous with the controller's buffer at k0, ending at rest.
/// ROS-free; the node converts messages into a TrajectoryCandidate.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "replan_control/control_sample.h"
#include "replan_control/trajectory_buffer.h"
#include "replan_core/common/parameter_table.h"
#include "replan_core/model/robot_config.h"

namespace replan {
namespace server {

/// Values match replan_msgs/ServerStatus.
enum class Verdict : uint8_t {
  kAccepted = 0,
  kMalformed = 1,
  kJointLimits = 2,
  kTooLate = 3,
  kDiscontinuous = 4,
  kNotAtRest = 5,
  kNotStarted = 6,
};
constexpr int kNumVerdicts = 7;
const char* toString(Verdict v);

struct ValidationResult {
  Verdict verdict = Verdict::kAccepted;
  std::string reason;  ///< why not; for an accepted walk from rest re-anchored elsewhere, where
  /// Accepted as a walk from rest whose free-flyer starts away from the held one (rest_base_continuity_tolerance).
  bool reanchored = false;
  bool accepted() const { return verdict == Verdict::kAccepted; }
};

/// Defaults in one place; ranges checked by validate().
struct ValidatorConfig {
  double dt = 0.005;  ///< s, the controller period
  std::string frame_id = "map";
  int start_margin_cycles = 10;             ///< k0 >= current cycle + margin
  double continuity_tolerance = 0.02;       ///< rad, |q_new(k0) - q_buffer(k0)| per joint
  double base_continuity_tolerance = 0.02;  ///< m, free-flyer position at k0
  /// m, free-flyer position at k0 of a walk from rest: k0 at or after the buffer's last sample (the controller holds
  /// a rest posture), that sample and the new first one in double support. The joints must still continue within
  /// continuity_tolerance; the base may start where the planner measured the robot to stand: the controller commands
  /// joints only, and the floor position of a standing robot's posture is the planner's to re-anchor when the robot
  /// drifted from its plan. While walking the base must continue within base_continuity_tolerance.
  double rest_base_continuity_tolerance = 0.5;
  double base_orientation_continuity_tolerance = 0.02;  ///< rad, free-flyer orientation at k0 while walking
  /// rad, free-flyer orientation at k0 of a walk from rest (as rest_base_continuity_tolerance: the planner turns a
  /// standing robot's plan onto its measured heading).
  double rest_base_orientation_tolerance = 0.5;
  double limit_tolerance = 1e-6;              ///< rad outside the URDF limits still accepted
  int rest_samples = 20;                      ///< the last samples that must be at rest
  double rest_joint_velocity = 0.01;          ///< rad/s, largest joint speed over the last samples
  double rest_com_velocity = 0.005;           ///< m/s, largest CoM speed over the last samples
  double com_support_margin = 0.0;            ///< m, CoM inside the feet's convex hull by at least this
  double rest_sole_height_difference = 0.01;  ///< m, both soles on the same floor at the end
  size_t max_samples = 24001;                 ///< longest trajectory the controller's buffer takes

  /// The ranges of parameterTable(), then frame_id, the rest tolerances against the walking ones, max_samples.
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of the numeric fields (not frame_id, max_samples): validate(), the server node's
  /// reader and docs/PARAMETERS.md.
  static const ParameterTable<ValidatorConfig>& parameterTable();
};

/// An incoming trajectory after message conversion.
struct TrajectoryCandidate {
  uint32_t id = 0;
  int64_t start_index = 0;
  double dt = 0.0;
  std::string frame_id;
  std::vector<std::string> joint_names;
  std::vector<control::ControlSample> samples;  ///< may be empty: "stop at the next touch-down"
};

class TrajectoryValidator {
 public:
  TrajectoryValidator(const Robot& robot, const ValidatorConfig& config);

  const ValidatorConfig& config() const { return config_; }
  /// Checks in the order: malformed, joint limits, too late, discontinuous, not at rest. `current_cycle` is
  /// the best estimate of the controller's k now; `buffer` the mirror of its buffer. An empty trajectory is
  /// only checked for its header (it asks the controller to stop, which is never too late).
  ValidationResult validate(const TrajectoryCandidate& t, int64_t current_cycle,
                            const control::TrajectoryBuffer& buffer) const;

  /// Soles of a sample in the world frame (from the base pose and the leg joints), by Side.
  void solePoses(const control::ControlSample& s, Eigen::Isometry3d soles[2]) const;

 private:
  ValidationResult malformed(const TrajectoryCandidate& t) const;
  ValidationResult limits(const TrajectoryCandidate& t) const;
  ValidationResult continuity(const TrajectoryCandidate& t, const control::TrajectoryBuffer& buffer) const;
  ValidationResult atRest(const TrajectoryCandidate& t) const;

  const Robot& robot_;
  ValidatorConfig config_;
  std::vector<std::string> joint_names_;
  std::array<double, control::kLegJoints> lower_{}, upper_{};
};

/// True when p lies inside the convex hull of `points` by at least `margin` (negative margin: outside allowed).
bool insideConvexHull(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, double margin);

}  // namespace server
}  // namespace replan
