#include "replan_core/model/robot_model.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <deque>
#include <fstream>
#include <sstream>

#include "replan_core/model/collision_mesh.h"

namespace replan {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

bool convertGeometry(const urdf::Collision& c, CollisionGeometry* out) {
  if (!c.geometry) return false;
  out->origin = toIsometry(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      out->type = CollisionGeometry::Type::kBox;
      out->size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cy = static_cast<const urdf::Cylinder&>(*c.geometry);
      out->type = CollisionGeometry::Type::kCylinder;
      out->size = Eigen::Vector3d(cy.radius, cy.length, 0.0);
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*c.geometry);
      out->type = CollisionGeometry::Type::kSphere;
      out->size = Eigen::Vector3d(s.radius, 0.0, 0.0);
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*c.geometry);
      out->type = CollisionGeometry::Type::kMesh;
      out->mesh_filename = m.filename;
      out->mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      return true;
    }
  }
  return false;
}

}  // namespace

const char* toString(ModelStatus s) {
  switch (s) {
    case ModelStatus::kOk:
      return "ok";
    case ModelStatus::kFileNotFound:
      return "file not found";
    case ModelStatus::kParseError:
      return "URDF parse error";
    case ModelStatus::kInvalidModel:
      return "invalid model";
  }
  return "?";
}

ModelStatus RobotModel::fromUrdfFile(const std::string& path, RobotModel* model, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error) *error = "cannot open URDF '" + path + "'";
    return ModelStatus::kFileNotFound;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  ModelStatus status = fromUrdfString(ss.str(), model, error);
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.find_last_of('/'));
  const std::vector<std::string> search_path = packageSearchPath();
  for (Link& link : model->links_) {
    for (CollisionGeometry& g : link.collisions) {
      if (status != ModelStatus::kOk || g.type != CollisionGeometry::Type::kMesh) continue;
      std::string why;
      if (!resolveMeshUri(g.mesh_filename, dir, search_path, &g.mesh_path, &why)) {
        if (error) *error = "link '" + link.name + "': " + why;
        status = ModelStatus::kFileNotFound;
      }
    }
  }
  if (status != ModelStatus::kOk) {
    *model = RobotModel();
    if (error) *error = path + ": " + *error;
  }
  return status;
}

ModelStatus RobotModel::fromUrdfString(const std::string& xml, RobotModel* model, std::string* error) {
  *model = RobotModel();
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf || !urdf->getRoot()) {
    if (error) *error = "urdfdom could not parse the XML";
    return ModelStatus::kParseError;
  }
  RobotModel m;
  m.name_ = urdf->getName();
  // Breadth-first from the root gives the topological order that forwardKinematics() relies on.
  std::deque<urdf::LinkConstSharedPtr> queue{urdf->getRoot()};
  while (!queue.empty()) {
    urdf::LinkConstSharedPtr ul = queue.front();
    queue.pop_front();
    Link link;
    link.name = ul->name;
    if (ul->inertial) {
      link.mass = ul->inertial->mass;
      const Eigen::Isometry3d io = toIsometry(ul->inertial->origin);
      link.com = io.translation();
      Eigen::Matrix3d inertia;
      inertia << ul->inertial->ixx, ul->inertial->ixy, ul->inertial->ixz, ul->inertial->ixy, ul->inertial->iyy,
          ul->inertial->iyz, ul->inertial->ixz, ul->inertial->iyz, ul->inertial->izz;
      link.inertia = io.linear() * inertia * io.linear().transpose();
      if (!(link.mass >= 0.0) || !std::isfinite(link.mass)) {
        if (error) *error = "link '" + link.name + "' has an invalid mass";
        return ModelStatus::kInvalidModel;
      }
    }
    for (const auto& c : ul->collision_array) {
      CollisionGeometry g;
      if (c && convertGeometry(*c, &g)) link.collisions.push_back(g);
    }
    const int link_idx = static_cast<int>(m.links_.size());
    m.link_index_[link.name] = link_idx;
    if (ul->parent_joint) {
      const urdf::Joint& uj = *ul->parent_joint;
      Joint j;
      j.name = uj.name;
      j.child_link = link_idx;
      j.parent_link = m.linkIndex(uj.parent_link_name);
      j.origin = toIsometry(uj.parent_to_joint_origin_transform);
      j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
      switch (uj.type) {
        case urdf::Joint::REVOLUTE:
          j.type = Joint::Type::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          j.type = Joint::Type::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          j.type = Joint::Type::kPrismatic;
          break;
        case urdf::Joint::FIXED:
          j.type = Joint::Type::kFixed;
          break;
        default:
          if (error) *error = "joint '" + uj.name + "' has a type this model does not support (floating/planar)";
          return ModelStatus::kInvalidModel;
      }
      if (j.type != Joint::Type::kFixed) {
        if (j.axis.norm() < 1e-9) {
          if (error) *error = "joint '" + uj.name + "' has a zero axis";
          return ModelStatus::kInvalidModel;
        }
        j.axis.normalize();
        if (uj.limits) {
          j.lower = uj.limits->lower;
          j.upper = uj.limits->upper;
          j.effort = uj.limits->effort;
          j.velocity = uj.limits->velocity;
        }
        if (j.type == Joint::Type::kContinuous) {
          j.lower = -M_PI;
          j.upper = M_PI;
        }
        if (!(j.lower <= j.upper)) {
          if (error) *error = "joint '" + uj.name + "' has lower limit above upper limit";
          return ModelStatus::kInvalidModel;
        }
        j.q_index = static_cast<int>(m.actuated_.size());
        m.actuated_.push_back(static_cast<int>(m.joints_.size()));
      }
      link.parent_joint = static_cast<int>(m.joints_.size());
      m.joint_index_[j.name] = link.parent_joint;
      m.links_[j.parent_link].child_joints.push_back(link.parent_joint);
      m.joints_.push_back(j);
    }
    m.total_mass_ += link.mass;
    m.links_.push_back(link);
    for (const auto& child : ul->child_links) queue.push_back(child);
  }
  *model = std::move(m);
  return ModelStatus::kOk;
}

bool RobotModel::addFixedFrame(const std::string& name, const std::string& parent, const Eigen::Isometry3d& offset,
                               std::string* error) {
  const int parent_link = linkIndex(parent);
  if (parent_link < 0 || linkIndex(name) >= 0 || jointIndex(name + "_fixed") >= 0) {
    if (error) *error = parent_link < 0 ? "'" + parent + "' is not a link" : "'" + name + "' is already a link";
    return false;
  }
  // Appended last: its parent comes before it, so the topological order holds.
  Joint j;
  j.name = name + "_fixed";
  j.type = Joint::Type::kFixed;
  j.parent_link = parent_link;
  j.child_link = static_cast<int>(links_.size());
  j.origin = offset;
  Link link;
  link.name = name;
  link.parent_joint = static_cast<int>(joints_.size());
  links_[static_cast<size_t>(parent_link)].child_joints.push_back(link.parent_joint);
  joint_index_[j.name] = link.parent_joint;
  link_index_[name] = j.child_link;
  joints_.push_back(j);
  links_.push_back(link);
  return true;
}

int RobotModel::linkIndex(const std::string& name) const {
  auto it = link_index_.find(name);
  return it == link_index_.end() ? -1 : it->second;
}

int RobotModel::jointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  return it == joint_index_.end() ? -1 : it->second;
}

std::vector<int> RobotModel::jointPath(int from_link, int to_link) const {
  std::vector<int> path;
  if (from_link < 0 || to_link < 0 || from_link >= static_cast<int>(links_.size()) ||
      to_link >= static_cast<int>(links_.size()))
    return path;
  int l = to_link;
  while (l != from_link) {
    const int j = links_[l].parent_joint;
    if (j < 0) return {};
    path.push_back(j);
    l = joints_[j].parent_link;
  }
  return std::vector<int>(path.rbegin(), path.rend());
}

Eigen::Isometry3d jointMotion(const Joint& joint, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case Joint::Type::kRevolute:
    case Joint::Type::kContinuous:
      t.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
      break;
    case Joint::Type::kPrismatic:
      t.translation() = joint.axis * q;
      break;
    case Joint::Type::kFixed:
      break;
  }
  return t;
}

void RobotModel::forwardKinematics(const Eigen::Isometry3d& root_pose, const Eigen::VectorXd& q,
                                   std::vector<Eigen::Isometry3d>* link_poses) const {
  link_poses->resize(links_.size());
  (*link_poses)[0] = root_pose;
  for (size_t i = 1; i < links_.size(); ++i) {
    const Joint& j = joints_[links_[i].parent_joint];
    const double qi = j.actuated() ? q[j.q_index] : 0.0;
    (*link_poses)[i] = (*link_poses)[j.parent_link] * j.origin * jointMotion(j, qi);
  }
}

Eigen::Vector3d RobotModel::centerOfMass(const std::vector<Eigen::Isometry3d>& link_poses) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < links_.size(); ++i) sum += links_[i].mass * (link_poses[i] * links_[i].com);
  return total_mass_ > 0.0 ? Eigen::Vector3d(sum / total_mass_) : sum;
}

Eigen::VectorXd RobotModel::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(numActuated());
  for (int idx : actuated_) {
    const Joint& j = joints_[idx];
    q[j.q_index] = std::min(std::max(0.0, j.lower), j.upper);
  }
  return q;
}

}  // namespace replan
