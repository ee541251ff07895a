/// @file
/// Builds the floating-base btMultiBody of a robot from replan_core's RobotModel (itself read from the URDF with
/// urdfdom): inertias, joint limits, effort limits, primitive collision shapes and mesh convex hulls (assimp).
#pragma once

#include <memory>
#include <string>

#include "replan_bullet_sim/simulated_humanoid.h"
#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct HumanoidOptions {
  double collision_margin = 0.001;  ///< m; Bullet's default 0.04 would lift the feet visibly
  double friction = 1.0;            ///< Coulomb coefficient of every robot link
  bool self_collision = false;      ///< link-vs-link collisions other than parent/child
  /// Every actuated joint that is not a leg joint is welded at the robot config's upper-body posture, which the
  /// controller holds (Algorithm 1): merged into its parent body like a fixed joint, with no degree of freedom and
  /// no servo. The links keep their shapes and poses; a command or state moving a welded joint is refused.
  bool weld_upper_body = true;
  std::string mesh_base_dir;  ///< for relative mesh paths in the URDF; empty = the URDF's folder
  /// The numeric options (the node reads them as ~humanoid/<name>).
  static const ParameterTable<HumanoidOptions>& parameterTable();
};

enum class BuildStatus { kOk, kBadMesh, kInvalidModel };
const char* toString(BuildStatus s);

class HumanoidBuilder {
 public:
  /// Builds `robot` into `world` (and keeps it there until `out` is destroyed). The robot starts at the model's
  /// neutral configuration with base_link at the origin; call SimulatedHumanoid::setState() to place it.
  static BuildStatus build(std::shared_ptr<const Robot> robot, const HumanoidOptions& options,
                           btMultiBodyDynamicsWorld* world, SimulatedHumanoid* out, std::string* error);

 private:
  struct Build;
  static bool setUpLinks(Build* b, std::string* error);
  static std::unique_ptr<btCollisionShape> makeShape(const Build& b, int link, const CollisionGeometry& g,
                                                     std::string* error);
  static BuildStatus addColliders(Build* b, btMultiBodyDynamicsWorld* world, std::string* error);
  static void addLimits(Build* b, btMultiBodyDynamicsWorld* world);
};

}  // namespace sim
}  // namespace replan
