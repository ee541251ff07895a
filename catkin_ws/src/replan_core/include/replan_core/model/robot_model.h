/// @file
/// The kinematic and inertial tree of a robot, built from a URDF with urdfdom.
///
/// Everything downstream (gait, swept volumes, multibody ZMP, simulator) reads the robot from here;
/// nothing hard-codes link or joint names of a particular model.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <unordered_map>
#include <vector>

namespace replan {

/// A collision primitive attached to a link.
struct CollisionGeometry {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  /// kBox: full extents x y z; kCylinder: (radius, length, 0) along local z; kSphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_filename;  ///< kMesh only, as written in the URDF
  std::string mesh_path;      ///< kMesh only: the file it resolved to (fromUrdfFile), empty when not resolved
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in the link frame
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root
  std::vector<int> child_joints;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the CoM, link-frame axes
  std::vector<CollisionGeometry> collisions;
};

struct Joint {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, in the joint frame
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
  int q_index = -1;  ///< index in the actuated-joint vector, -1 when fixed
  bool actuated() const { return q_index >= 0; }
};

enum class ModelStatus { kOk, kFileNotFound, kParseError, kInvalidModel };
const char* toString(ModelStatus s);

/// A floating-base tree. Links are stored in topological order (a parent before its children), so a
/// single forward pass computes all link poses.
class RobotModel {
 public:
  /// Loads and validates a URDF file and resolves its collision meshes (packageSearchPath(), then next to the URDF:
  /// collision_mesh.h); a mesh that is not found is an error. On failure `error` says why and the model is left empty.
  static ModelStatus fromUrdfFile(const std::string& path, RobotModel* model, std::string* error);
  static ModelStatus fromUrdfString(const std::string& xml, RobotModel* model, std::string* error);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Indices into joints() of the actuated joints, ordered by q_index.
  const std::vector<int>& actuatedJoints() const { return actuated_; }
  int numActuated() const { return static_cast<int>(actuated_.size()); }
  int linkIndex(const std::string& name) const;   ///< -1 if absent
  int jointIndex(const std::string& name) const;  ///< -1 if absent
  int rootLink() const { return 0; }
  double totalMass() const { return total_mass_; }

  /// Adds a frame the URDF does not have: a massless link without geometry, fixed to `parent` at `offset` (in the
  /// parent link's frame). Returns false if the name is taken or the parent is not a link.
  bool addFixedFrame(const std::string& name, const std::string& parent, const Eigen::Isometry3d& offset,
                     std::string* error);

  /// Path of joints from link `from` down to its descendant `to`, root first. Empty if `to` is not below `from`.
  std::vector<int> jointPath(int from_link, int to_link) const;

  /// World poses of all links, given the root pose and the actuated joint positions (size numActuated()).
  void forwardKinematics(const Eigen::Isometry3d& root_pose, const Eigen::VectorXd& q,
                         std::vector<Eigen::Isometry3d>* link_poses) const;
  /// Whole-body CoM from link poses computed by forwardKinematics().
  Eigen::Vector3d centerOfMass(const std::vector<Eigen::Isometry3d>& link_poses) const;
  /// Joint positions with every actuated joint at zero, clamped into its limits.
  Eigen::VectorXd neutralConfiguration() const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> actuated_;
  std::unordered_map<std::string, int> link_index_;
  std::unordered_map<std::string, int> joint_index_;
  double total_mass_ = 0.0;
};

/// The transform a joint applies for position q (rotation about or translation along its axis).
Eigen::Isometry3d jointMotion(const Joint& joint, double q);

}  // namespace replan
