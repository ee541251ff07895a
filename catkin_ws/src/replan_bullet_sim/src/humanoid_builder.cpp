#include "replan_bullet_sim/humanoid_builder.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "replan_bullet_sim/bullet_conversions.h"
#include "replan_bullet_sim/mesh_shape.h"
#include "replan_core/common/logger.h"

namespace replan {
namespace sim {

const ParameterTable<HumanoidOptions>& HumanoidOptions::parameterTable() {
  using P = HumanoidOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"friction", &P::friction, R::closed(0.0, 10.0), "", "Coulomb coefficient of every robot link"},
      {"collision_margin", &P::collision_margin, R::closed(0.0, 0.05), "m",
       "of the links' collision shapes (Bullet's default 0.04 would lift the feet visibly)"},
      {"self_collision", &P::self_collision, R(), "", "link-vs-link collisions (parent/child pairs never collide)"},
      {"weld_upper_body", &P::weld_upper_body, R(), "",
       "the joints that are not leg joints are welded at the robot config's upper-body posture, which the "
       "controller holds: no degree of freedom, no servo; a command moving them is refused"},
  };
  return table;
}
namespace {

// A rigid body of the multibody: model links joined by fixed (or welded) joints.
struct Body {
  int head = -1;  // model link whose parent joint is movable (or the root)
  std::vector<int> members;
  double mass = 0.0;
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();
  Eigen::Isometry3d head_to_body = Eigen::Isometry3d::Identity();  // body frame in the head link frame
};

// Mass, centre of mass and principal inertia of a body; `rel[m]` is member m's frame in the head frame.
void computeInertia(const RobotModel& model, const std::vector<Eigen::Isometry3d>& rel, Body* body) {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int m : body->members) {
    const Link& l = model.links()[m];
    mass += l.mass;
    com += l.mass * (rel[m] * l.com);
  }
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (mass > 1e-9) {
    com /= mass;
    for (int m : body->members) {
      const Link& l = model.links()[m];
      const Eigen::Matrix3d r = rel[m].linear();
      const Eigen::Vector3d d = rel[m] * l.com - com;
      inertia +=
          r * l.inertia * r.transpose() + l.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  } else {
    // A massless leaf (e.g. a frame on a revolute joint) still needs a positive mass in Featherstone's algorithm.
    mass = 1e-3;
    inertia = 1e-7 * Eigen::Matrix3d::Identity();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  body->mass = mass;
  body->inertia_diag = eig.eigenvalues().cwiseMax(1e-7);
  body->head_to_body = Eigen::Isometry3d::Identity();
  body->head_to_body.linear() = axes;
  body->head_to_body.translation() = com;
}

// The bodies of the multibody: links joined by fixed joints, and by welded ones, are members of one body.
// Links are in topological order, so a parent's body exists before its children. Returns body index + 1 by link.
std::vector<int> groupIntoBodies(const RobotModel& model, const std::vector<char>& welded, std::vector<Body>* bodies) {
  const int num_links = static_cast<int>(model.links().size());
  std::vector<int> body_of(num_links, -1);
  for (int i = 0; i < num_links; ++i) {
    const int pj = model.links()[i].parent_joint;
    const Joint* j = pj >= 0 ? &model.joints()[pj] : nullptr;
    if (j && (j->type == Joint::Type::kFixed || (j->actuated() && welded[j->q_index]))) {
      body_of[i] = body_of[j->parent_link];
      (*bodies)[body_of[i]].members.push_back(i);
    } else {
      body_of[i] = static_cast<int>(bodies->size());
      Body b;
      b.head = i;
      b.members.push_back(i);
      bodies->push_back(b);
    }
  }
  return body_of;
}

// The link each link's contacts are reported on: the nearest one at or above it whose parent joint can move in the
// URDF (welding does not change the names contacts are reported by).
std::vector<int> segmentHeads(const RobotModel& model) {
  std::vector<int> head(model.links().size());
  for (size_t i = 0; i < head.size(); ++i) {
    const int pj = model.links()[i].parent_joint;
    head[i] = pj >= 0 && model.joints()[pj].type == Joint::Type::kFixed
                  ? head[static_cast<size_t>(model.joints()[pj].parent_link)]
                  : static_cast<int>(i);
  }
  return head;
}

// The welded joints (by q_index) and the configuration the bodies are built at: welded joints at the config's
// posture, every other joint at zero (where a movable joint's child frame is its joint frame).
std::vector<char> weldedJoints(const Robot& robot, bool weld, Eigen::VectorXd* build_q) {
  const int n = robot.model.numActuated();
  std::vector<char> welded(n, weld ? 1 : 0);
  for (const LegChain& leg : robot.legs) {
    for (int i : leg.qIndices()) welded[i] = 0;
  }
  const Eigen::VectorXd posture = robot.composeConfiguration(Vector6d::Zero(), Vector6d::Zero());
  *build_q = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (welded[i]) (*build_q)[i] = posture[i];
  }
  return welded;
}

void logWelds(const Logger& log, const RobotModel& model, const std::vector<char>& welded, const Eigen::VectorXd& q) {
  std::string list;
  int count = 0;
  for (int i = 0; i < model.numActuated(); ++i) {
    if (!welded[i]) continue;
    char item[160];
    std::snprintf(item, sizeof(item), "%s%s %.3f", count ? ", " : "",
                  model.joints()[model.actuatedJoints()[i]].name.c_str(), q[i]);
    list += item;
    ++count;
  }
  if (count)
    log.info("welded %d joints at the upper-body posture (humanoid/weld_upper_body, rad): %s", count, list.c_str());
}

}  // namespace

const char* toString(BuildStatus s) {
  switch (s) {
    case BuildStatus::kOk:
      return "ok";
    case BuildStatus::kBadMesh:
      return "bad mesh";
    case BuildStatus::kInvalidModel:
      return "invalid model";
  }
  return "?";
}

// What the build steps share.
struct HumanoidBuilder::Build {
  const Robot* robot = nullptr;
  const HumanoidOptions* options = nullptr;
  SimulatedHumanoid* out = nullptr;
  std::vector<Body> bodies;
  std::vector<int> body_of;  // by link: body index + 1 (0 = base)
  std::unique_ptr<btMultiBody> mb;
};

BuildStatus HumanoidBuilder::build(std::shared_ptr<const Robot> robot, const HumanoidOptions& options,
                                   btMultiBodyDynamicsWorld* world, SimulatedHumanoid* out, std::string* error) {
  const Logger log("replan.sim.builder");
  const RobotModel& model = robot->model;
  const int num_links = static_cast<int>(model.links().size());
  Build b;
  b.robot = robot.get();
  b.options = &options;
  b.out = out;
  Eigen::VectorXd build_q;
  const std::vector<char> welded = weldedJoints(*robot, options.weld_upper_body, &build_q);
  std::vector<Eigen::Isometry3d> build_poses;
  model.forwardKinematics(Eigen::Isometry3d::Identity(), build_q, &build_poses);
  b.body_of = groupIntoBodies(model, welded, &b.bodies);
  std::vector<Eigen::Isometry3d> rel(num_links);  // member frame in its head's frame (fixed and welded joints)
  for (int i = 0; i < num_links; ++i) rel[i] = build_poses[b.bodies[b.body_of[i]].head].inverse() * build_poses[i];
  for (Body& body : b.bodies) computeInertia(model, rel, &body);

  out->robot_ = robot;
  out->world_ = world;
  out->bindings_.assign(num_links, LinkBinding());
  for (int i = 0; i < num_links; ++i) {
    out->bindings_[i].body = b.body_of[i] - 1;
    out->bindings_[i].body_to_link = b.bodies[b.body_of[i]].head_to_body.inverse() * rel[i];
  }
  out->welded_ = welded;
  out->weld_q_ = build_q;
  out->effort_.assign(model.numActuated(), 0.0);
  for (int i = 0; i < model.numActuated(); ++i) {
    const Joint& j = model.joints()[model.actuatedJoints()[i]];
    out->effort_[i] = j.effort > 0.0 ? j.effort : 1e9;
    if (!(j.effort > 0.0) && !welded[i])
      log.warn("joint '%s' has no effort limit: motor torque unlimited", j.name.c_str());
  }
  out->body_head_link_.clear();
  out->body_mass_.clear();
  for (const Body& body : b.bodies) {
    out->body_head_link_.push_back(body.head);
    out->body_mass_.push_back(body.mass);
  }
  if (!setUpLinks(&b, error)) return BuildStatus::kInvalidModel;
  world->addMultiBody(b.mb.get());
  if (const BuildStatus s = addColliders(&b, world, error); s != BuildStatus::kOk) {
    world->removeMultiBody(b.mb.get());  // the colliders added so far go with `out`
    return s;
  }
  addLimits(&b, world);
  out->multibody_ = std::move(b.mb);
  out->body_pose_.assign(b.bodies.size(), Eigen::Isometry3d::Identity());
  Eigen::VectorXd q0 = model.neutralConfiguration();
  for (int i = 0; i < model.numActuated(); ++i) {
    if (welded[i]) q0[i] = build_q[i];
  }
  if (!out->setState(Eigen::Isometry3d::Identity(), q0)) {
    if (error) *error = "internal: the neutral configuration moves a welded joint";
    return BuildStatus::kInvalidModel;
  }
  logWelds(log, model, welded, build_q);
  log.info("built '%s': %d bodies from %d links, %d actuated joints (%d welded), %zu joint limits, %.2f kg",
           model.name().c_str(), static_cast<int>(b.bodies.size()), num_links, model.numActuated(), out->numWelded(),
           out->limits_.size(), model.totalMass());
  return BuildStatus::kOk;
}

bool HumanoidBuilder::setUpLinks(Build* b, std::string* error) {
  const RobotModel& model = b->robot->model;
  const std::vector<Body>& bodies = b->bodies;
  SimulatedHumanoid* out = b->out;
  const int n_mb_links = static_cast<int>(bodies.size()) - 1;
  b->mb = std::make_unique<btMultiBody>(n_mb_links, bodies[0].mass, toBt(bodies[0].inertia_diag), false, false);
  btMultiBody* mb = b->mb.get();
  out->joint_body_.assign(model.numActuated(), -1);
  for (int bi = 1; bi < static_cast<int>(bodies.size()); ++bi) {
    const Body& body = bodies[bi];
    const Joint& j = model.joints()[model.links()[body.head].parent_joint];
    const int parent_body = b->body_of[j.parent_link];
    // Joint frame in the parent body frame; the child head link frame equals the joint frame at q = 0.
    const Eigen::Isometry3d parent_to_joint = out->bindings_[j.parent_link].body_to_link * j.origin;
    const Eigen::Isometry3d& joint_to_body = body.head_to_body;
    const Eigen::Matrix3d r_parent_child = parent_to_joint.linear() * joint_to_body.linear();
    // Bullet: rotParentToThis maps parent-frame vectors to this frame; offsets as documented in btMultiBody.h.
    const btQuaternion rot_parent_to_this = toBt(Eigen::Quaterniond(r_parent_child.transpose()));
    const Eigen::Matrix3d r_body_joint = joint_to_body.linear().transpose();
    const btVector3 axis = toBt(Eigen::Vector3d(r_body_joint * j.axis));
    const btVector3 parent_com_to_pivot = toBt(Eigen::Vector3d(parent_to_joint.translation()));
    const btVector3 pivot_to_com = toBt(Eigen::Vector3d(r_body_joint * joint_to_body.translation()));
    const int link = bi - 1;
    const int parent_link = parent_body - 1;
    switch (j.type) {
      case Joint::Type::kRevolute:
      case Joint::Type::kContinuous:
        mb->setupRevolute(link, body.mass, toBt(body.inertia_diag), parent_link, rot_parent_to_this, axis,
                          parent_com_to_pivot, pivot_to_com, true);
        break;
      case Joint::Type::kPrismatic:
        mb->setupPrismatic(link, body.mass, toBt(body.inertia_diag), parent_link, rot_parent_to_this, axis,
                           parent_com_to_pivot, pivot_to_com, true);
        break;
      case Joint::Type::kFixed:
        if (error) *error = "internal: fixed joint '" + j.name + "' was not merged";
        return false;
    }
    if (j.actuated()) out->joint_body_[j.q_index] = link;
  }
  mb->finalizeMultiDof();
  // Bullet defaults to 0.04 damping on every multibody, which would hide the controller's errors.
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(b->options->self_collision);
  mb->setMaxCoordinateVelocity(50.0);
  return true;
}

// One collision shape of a model link, in the link frame's place; nullptr with the reason on a bad mesh.
std::unique_ptr<btCollisionShape> HumanoidBuilder::makeShape(const Build& b, int link, const CollisionGeometry& g,
                                                             std::string* error) {
  const HumanoidOptions& options = *b.options;
  switch (g.type) {
    case CollisionGeometry::Type::kBox:
      return std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * g.size)));
    case CollisionGeometry::Type::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(g.size.x(), g.size.x(), 0.5 * g.size.y()));
    case CollisionGeometry::Type::kSphere:
      return std::make_unique<btSphereShape>(g.size.x());
    case CollisionGeometry::Type::kMesh:
      break;
  }
  const std::string& urdf_path = b.robot->config.urdf_path;
  const std::string urdf_dir = urdf_path.substr(0, urdf_path.find_last_of('/'));
  const std::string mesh_dir = options.mesh_base_dir.empty() ? urdf_dir : options.mesh_base_dir;
  std::vector<Eigen::Vector3d> vertices;
  std::string path = g.mesh_path, mesh_error;
  if (!options.mesh_base_dir.empty() || path.empty())
    resolveMeshUri(g.mesh_filename, mesh_dir, packageSearchPath(), &path, &mesh_error);
  if (loadMeshVertices(path, g.mesh_scale, &vertices, &mesh_error) != MeshStatus::kOk) {
    if (error) *error = "link '" + b.robot->model.links()[link].name + "': " + mesh_error;
    return nullptr;
  }
  return makeConvexHull(vertices, options.collision_margin);
}

BuildStatus HumanoidBuilder::addColliders(Build* b, btMultiBodyDynamicsWorld* world, std::string* error) {
  const RobotModel& model = b->robot->model;
  const HumanoidOptions& options = *b->options;
  SimulatedHumanoid* out = b->out;
  const std::vector<int> segment_head = segmentHeads(model);
  const int robot_mask =
      options.self_collision ? btBroadphaseProxy::AllFilter : (btBroadphaseProxy::AllFilter & ~kRobotGroup);
  out->shape_link_.assign(b->bodies.size(), {});
  // One compound per body; its children are the members' shapes, each remembering its link for the contacts.
  for (int bi = 0; bi < static_cast<int>(b->bodies.size()); ++bi) {
    auto compound = std::make_unique<btCompoundShape>();
    for (int m : b->bodies[bi].members) {
      for (const CollisionGeometry& g : model.links()[m].collisions) {
        std::unique_ptr<btCollisionShape> shape = makeShape(*b, m, g, error);
        if (!shape) return BuildStatus::kBadMesh;
        shape->setMargin(options.collision_margin);
        const Eigen::Isometry3d in_body = out->bindings_[m].body_to_link * g.origin;
        compound->addChildShape(toBt(in_body), shape.get());
        out->shape_link_[bi].push_back(segment_head[m]);
        out->shapes_.push_back(std::move(shape));
      }
    }
    if (compound->getNumChildShapes() == 0) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(b->mb.get(), bi - 1);
    collider->setCollisionShape(compound.get());
    collider->setFriction(options.friction);
    collider->setRestitution(0.0);
    // Static friction: without anchors the iterative solver lets a standing foot creep in yaw (~1e-4 rad/s).
    collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    world->addCollisionObject(collider.get(), kRobotGroup, robot_mask);
    if (bi == 0) {
      b->mb->setBaseCollider(collider.get());
    } else {
      b->mb->getLink(bi - 1).m_collider = collider.get();
    }
    out->shapes_.push_back(std::move(compound));
    out->colliders_.push_back(std::move(collider));
  }
  return BuildStatus::kOk;
}

// Joint limits of the revolute and prismatic joints of the multibody (continuous joints have none).
void HumanoidBuilder::addLimits(Build* b, btMultiBodyDynamicsWorld* world) {
  const RobotModel& model = b->robot->model;
  for (int bi = 1; bi < static_cast<int>(b->bodies.size()); ++bi) {
    const Joint& j = model.joints()[model.links()[b->bodies[bi].head].parent_joint];
    if (j.type == Joint::Type::kContinuous || !(j.upper > j.lower)) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(b->mb.get(), bi - 1, j.lower, j.upper);
    world->addMultiBodyConstraint(limit.get());
    b->out->limits_.push_back(std::move(limit));
  }
}

}  // namespace sim
}  // namespace replan
