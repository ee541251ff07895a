#include "replan_core/swept_volume/robot_bodies.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "replan_core/model/collision_mesh.h"
#include "replan_core/model/convex_hull.h"

namespace replan {
namespace {

// A mesh as its convex hull (an FCL convex in the mesh's frame) and the tight box of the hull (`box_frame`, `half`).
bool meshShape(const CollisionGeometry& g, std::shared_ptr<fcl::CollisionGeometry<double>>* shape,
               Eigen::Isometry3d* box_frame, Eigen::Vector3d* half, std::string* error) {
  std::string why;
  std::vector<Eigen::Vector3d> points;
  ConvexHull hull;
  if (g.mesh_path.empty()) {
    why = "mesh '" + g.mesh_filename + "' was not resolved to a file";
  } else if (loadMeshVertices(g.mesh_path, g.mesh_scale, &points, &why) == MeshStatus::kOk &&
             convexHull(points, &hull, &why)) {
    tightBox(points, hull, box_frame, half);
    auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    *shape = std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(hull.triangles.size()), faces);
    return true;
  }
  if (error) *error = why;
  return false;
}

/// The bounds, in a box's frame, of the part of a convex hull (vertices and faces in that frame) between two planes
/// across `axis` (lo <= x[axis] <= hi): that part is a convex polytope whose vertices are hull vertices inside the slab
/// and the crossings of hull edges with its two planes. False when the hull does not reach into the slab.
bool sliceBounds(const std::vector<Eigen::Vector3d>& v, const std::vector<int>& faces, int axis, double lo, double hi,
                 Eigen::AlignedBox3d* bounds) {
  bounds->setEmpty();
  for (const auto& p : v)
    if (p[axis] >= lo && p[axis] <= hi) bounds->extend(p);
  for (size_t f = 0; f < faces.size(); f += static_cast<size_t>(faces[f]) + 1) {
    const int n = faces[f];
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d& a = v[static_cast<size_t>(faces[f + 1 + static_cast<size_t>(k)])];
      const Eigen::Vector3d& b = v[static_cast<size_t>(faces[f + 1 + static_cast<size_t>((k + 1) % n)])];
      for (double plane : {lo, hi}) {
        if ((a[axis] - plane) * (b[axis] - plane) > 0.0 || a[axis] == b[axis]) continue;
        bounds->extend(a + (plane - a[axis]) / (b[axis] - a[axis]) * (b - a));
      }
    }
  }
  return !bounds->isEmpty();
}

}  // namespace

bool RobotBodies::fromRobot(std::shared_ptr<const Robot> robot, RobotBodies* out, std::string* error) {
  RobotBodies b;
  b.robot_ = robot;
  const RobotModel& model = robot->model;
  if (model.linkIndex(robot->config.base_link) != model.rootLink()) {
    if (error)
      *error = "base link '" + robot->config.base_link + "' is not the URDF root: φ_lower's base pose cannot drive FK";
    return false;
  }
  std::vector<bool> lower(model.links().size(), false);
  lower[static_cast<size_t>(model.linkIndex(robot->config.base_link))] = true;
  for (const auto& leg : robot->legs) {
    for (int l : leg.childLinks()) lower[static_cast<size_t>(l)] = true;
    lower[static_cast<size_t>(leg.soleLink())] = true;
  }
  for (size_t li = 0; li < model.links().size(); ++li) {
    const Link& link = model.links()[li];
    if (link.collisions.empty()) continue;
    RobotBody body;
    body.link = static_cast<int>(li);
    body.name = link.name;
    body.lower_body = lower[li];
    body.source = static_cast<int>(b.bodies_.size());
    for (const auto& g : link.collisions) {
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      Eigen::Isometry3d box_frame = g.origin;
      switch (g.type) {
        case CollisionGeometry::Type::kBox:
          half = 0.5 * g.size;
          body.shapes.push_back(std::make_shared<fcl::Box<double>>(g.size));
          break;
        case CollisionGeometry::Type::kCylinder:
          half = {g.size.x(), g.size.x(), 0.5 * g.size.y()};
          body.shapes.push_back(std::make_shared<fcl::Cylinder<double>>(g.size.x(), g.size.y()));
          break;
        case CollisionGeometry::Type::kSphere:
          half = Eigen::Vector3d::Constant(g.size.x());
          body.shapes.push_back(std::make_shared<fcl::Sphere<double>>(g.size.x()));
          break;
        case CollisionGeometry::Type::kMesh: {
          Eigen::Isometry3d in_mesh;
          std::shared_ptr<fcl::CollisionGeometry<double>> shape;
          if (!meshShape(g, &shape, &in_mesh, &half, error)) {
            if (error) *error = "link '" + link.name + "': " + *error;
            return false;
          }
          body.shapes.push_back(std::move(shape));
          box_frame = g.origin * in_mesh;
          break;
        }
      }
      body.shape_origins.push_back(g.origin);
      body.box_frames.push_back(box_frame);
      for (int i = 0; i < 8; ++i)
        body.corners.push_back(box_frame * Eigen::Vector3d(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(),
                                                           i & 4 ? half.z() : -half.z()));
    }
    b.bodies_.push_back(std::move(body));
  }
  b.findMirrors();
  *out = std::move(b);
  return true;
}

void RobotBodies::findMirrors() {
  // Reflect each body's centre in the base frame's xz plane and take the body whose centre lies nearest.
  const RobotModel& model = robot_->model;
  mirror_.clear();
  Eigen::VectorXd q = robot_->composeConfiguration(Vector6d::Zero(), Vector6d::Zero());
  std::vector<Eigen::Isometry3d> poses;
  model.forwardKinematics(Eigen::Isometry3d::Identity(), q, &poses);
  std::vector<Eigen::Vector3d> centres;
  for (const auto& body : bodies_) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : body.corners) c += poses[static_cast<size_t>(body.link)] * p;
    centres.push_back(c / static_cast<double>(body.corners.size()));
  }
  for (size_t i = 0; i < centres.size(); ++i) {
    const Eigen::Vector3d m(centres[i].x(), -centres[i].y(), centres[i].z());
    int best = static_cast<int>(i);
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < centres.size(); ++j) {
      const double d = (centres[j] - m).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    mirror_.push_back(best);
  }
}

RobotBodies RobotBodies::segmented(double max_length) const {
  RobotBodies out;
  out.robot_ = robot_;
  for (const RobotBody& body : bodies_) {
    // Each primitive's 8 corners are consecutive (fromRobot): its box, in its own frame, from two opposite corners.
    bool cut = false;
    std::vector<RobotBody> pieces;
    for (size_t first = 0; first + 8 <= body.corners.size(); first += 8) {
      const Eigen::Isometry3d& origin = body.box_frames[first / 8];
      const Eigen::Vector3d half = (origin.inverse() * body.corners[first + 7]).cwiseAbs();
      int axis = 0;
      half.maxCoeff(&axis);
      const int n = max_length > 0.0 && body.lower_body
                        ? std::max(1, static_cast<int>(std::ceil(2.0 * half[axis] / max_length - 1e-9)))
                        : 1;
      cut = cut || n > 1;
      // A mesh's hull (in the box's frame): each segment bounds only the part of the hull it cuts out, not a slice of
      // the hull's box (a foot's toe is lower than its ankle).
      std::vector<Eigen::Vector3d> hull;
      const auto* convex = first / 8 < body.shapes.size()
                               ? dynamic_cast<const fcl::Convex<double>*>(body.shapes[first / 8].get())
                               : nullptr;
      if (convex && n > 1) {
        const Eigen::Isometry3d to_box = origin.inverse() * body.shape_origins[first / 8];
        for (const auto& p : convex->getVertices()) hull.push_back(to_box * p);
      }
      for (int k = 0; k < n; ++k) {
        RobotBody seg;
        seg.link = body.link;
        seg.name = body.name;
        seg.lower_body = body.lower_body;
        seg.source = body.source;
        Eigen::Vector3d lo = -half, hi = half;
        lo[axis] = -half[axis] + 2.0 * half[axis] * k / n;
        hi[axis] = -half[axis] + 2.0 * half[axis] * (k + 1) / n;
        Eigen::AlignedBox3d part;
        if (!hull.empty() && sliceBounds(hull, convex->getFaces(), axis, lo[axis], hi[axis], &part)) {
          lo = part.min();
          hi = part.max();
        }
        seg.box_frames.push_back(origin * Eigen::Translation3d(0.5 * (lo + hi)));
        for (int i = 0; i < 8; ++i)
          seg.corners.push_back(
              origin * Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()));
        pieces.push_back(std::move(seg));
      }
    }
    if (!cut) {
      out.bodies_.push_back(body);
      continue;
    }
    for (auto& seg : pieces) out.bodies_.push_back(std::move(seg));
  }
  out.findMirrors();
  return out;
}

bool RobotBodies::inflated(double margin, RobotBodies* out, std::string* error) const {
  *out = *this;
  for (RobotBody& body : out->bodies_) {
    for (auto& shape : body.shapes) {
      if (const auto* b = dynamic_cast<const fcl::Box<double>*>(shape.get())) {
        shape = std::make_shared<fcl::Box<double>>(b->side + Eigen::Vector3d::Constant(2.0 * margin));
      } else if (const auto* c = dynamic_cast<const fcl::Cylinder<double>*>(shape.get())) {
        shape = std::make_shared<fcl::Cylinder<double>>(c->radius + margin, c->lz + 2.0 * margin);
      } else if (const auto* sp = dynamic_cast<const fcl::Sphere<double>*>(shape.get())) {
        shape = std::make_shared<fcl::Sphere<double>>(sp->radius + margin);
      } else {
        *error = "body '" + body.name + "': only boxes, cylinders and spheres can be inflated";
        return false;
      }
    }
  }
  return true;
}

void RobotBodies::linkPosesAt(const LowerBodyTrajectory& traj, double t, std::vector<Eigen::Isometry3d>* link_poses,
                              Eigen::VectorXd* q) const {
  const double f = std::clamp(t / traj.dt, 0.0, static_cast<double>(traj.samples.size() - 1));
  const size_t i = std::min(static_cast<size_t>(f), traj.samples.size() - 1);
  const size_t j = std::min(i + 1, traj.samples.size() - 1);
  const double s = f - static_cast<double>(i);
  const LowerBodySample& a = traj.samples[i];
  const LowerBodySample& b = traj.samples[j];
  // The upper body stays at its posture: compose once, then only the twelve leg joints change.
  if (q->size() != robot_->model.numActuated()) *q = robot_->composeConfiguration(Vector6d::Zero(), Vector6d::Zero());
  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& idx = robot_->legs[side].qIndices();
    for (int k = 0; k < 6; ++k) {
      const size_t j = static_cast<size_t>(6 * side + k);
      (*q)[idx[static_cast<size_t>(k)]] = (1.0 - s) * a.q[j] + s * b.q[j];
    }
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = (1.0 - s) * a.base.translation() + s * b.base.translation();
  base.linear() = Eigen::Quaterniond(a.base.linear()).slerp(s, Eigen::Quaterniond(b.base.linear())).toRotationMatrix();
  robot_->model.forwardKinematics(base, *q, link_poses);
}

}  // namespace replan
