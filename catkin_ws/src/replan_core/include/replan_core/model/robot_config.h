/// @file
/// The robot config YAML (replan_description/config/<robot>.yaml): what the URDF does not say about
/// walking — the leg chains, the sole frames and size, the standing stance and the upper-body posture
/// that Algorithm 1 holds fixed.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/model/leg_chain.h"
#include "replan_core/model/robot_model.h"

namespace replan {

struct LegConfig {
  std::string sole_frame;
  /// When the URDF has no sole frame: the link it is fixed to, and its pose in that link's frame (the config's
  /// `sole_frame: {name, parent, xyz, rpy}`). Empty: `sole_frame` is a link of the URDF.
  std::string sole_parent;
  Eigen::Isometry3d sole_offset = Eigen::Isometry3d::Identity();
  std::vector<std::string> joints;  ///< the six actuated joints, base to sole
};

struct RobotConfig {
  std::string name;
  std::string source_path;  ///< the YAML file this came from
  std::string urdf_path;    ///< absolute
  std::string base_link;
  LegConfig legs[2];                   ///< indexed by Side
  double sole_length = 0.0;            ///< along the sole x axis (m)
  double sole_width = 0.0;             ///< along the sole y axis (m)
  double feet_separation = 0.0;        ///< lateral distance between sole centres when standing (m)
  double standing_waist_height = 0.0;  ///< base_link height above the floor when standing (m)
  /// Joint → angle (rad) for every actuated joint that is not a leg joint.
  std::map<std::string, double> upper_body_posture;
  /// Optional per-robot overrides of gait parameters, by name (validated by the gait module).
  std::map<std::string, double> gait;
  /// Optional per-robot overrides of action-set parameters, by name: one number, or a list (apex_levels). Applied and
  /// validated by the action-set module (ActionSetParameters::forRobot, validate).
  std::map<std::string, std::vector<double>> action_set;
};

enum class ConfigStatus { kOk, kFileNotFound, kParseError, kInvalid };
const char* toString(ConfigStatus s);

/// Resolves "hrp2c" to <replan_description>/config/hrp2c.yaml; a value containing '/' or ending in .yaml is a path.
/// The description folder is $REPLAN_DESCRIPTION_DIR if set, else the source folder known at build time.
std::string resolveRobotConfigPath(const std::string& name_or_path);
std::string descriptionDirectory();

/// Parses a robot config. Unknown keys and bad values are errors naming the file, line and key.
ConfigStatus loadRobotConfig(const std::string& path, RobotConfig* config, std::string* error);

/// A loaded robot: config, kinematic model and the two leg chains, cross-checked against each other.
struct Robot {
  RobotConfig config;
  RobotModel model;
  LegChain legs[2];

  const LegChain& leg(Side s) const { return legs[static_cast<int>(s)]; }
  /// The full actuated-joint vector with the upper body at its nominal posture and the legs at `q_left`, `q_right`.
  Eigen::VectorXd composeConfiguration(const Vector6d& q_left, const Vector6d& q_right) const;
  /// The 12 leg joint names, left chain then right chain: the order of φ_lower samples.
  std::vector<std::string> legJointNames() const;
};

/// Loads config, URDF and leg chains, and checks that every name in the config exists in the URDF.
ConfigStatus loadRobot(const std::string& name_or_path, Robot* robot, std::string* error);
/// Same, returning nullptr (and the reason) on failure.
std::shared_ptr<const Robot> loadRobotShared(const std::string& name_or_path, std::string* error);

}  // namespace replan
