// A mesh robot's bodies (JVRC-1): the boxes the swept volumes bound hold every mesh vertex, and the exact check sees
// the convex hull of the mesh, not its box.
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <limits>

#include "replan_core/gait/standing_posture.h"
#include "replan_core/model/collision_mesh.h"
#include "replan_core/model/convex_hull.h"
#include "replan_core/swept_volume/sampled_motion_checker.h"

using namespace replan;

namespace {

constexpr double kCell = 0.005;  // m, octree resolution of the checks below

struct Standing {
  std::shared_ptr<const Robot> robot;
  std::shared_ptr<RobotBodies> bodies;
  LowerBodyTrajectory traj;  // one sample: the standing posture
  std::vector<Eigen::Isometry3d> poses;
};

Standing standing() {
  Standing s;
  std::string error;
  s.robot = loadRobotShared("jvrc1", &error);
  EXPECT_TRUE(s.robot) << error << " (`./replan setup` installs JVRC-1)";
  if (!s.robot) return s;
  s.bodies = std::make_shared<RobotBodies>();
  EXPECT_TRUE(RobotBodies::fromRobot(s.robot, s.bodies.get(), &error)) << error;
  StandingPosture posture;
  EXPECT_TRUE(solveStandingPosture(*s.robot, Pose2D{0.0, 0.0, 0.0}, &posture, &error)) << error;
  LowerBodySample sample;
  for (int k = 0; k < 6; ++k) {
    sample.q[static_cast<size_t>(k)] = posture.legs[0][k];
    sample.q[static_cast<size_t>(6 + k)] = posture.legs[1][k];
  }
  sample.base = posture.base;
  s.traj.samples = {sample};
  Eigen::VectorXd q;
  s.bodies->linkPosesAt(s.traj, 0.0, &s.poses, &q);
  return s;
}

std::vector<Eigen::Vector3d> meshVertices(const CollisionGeometry& g) {
  std::vector<Eigen::Vector3d> pts;
  std::string error;
  EXPECT_EQ(loadMeshVertices(g.mesh_path, g.mesh_scale, &pts, &error), MeshStatus::kOk) << error;
  for (auto& p : pts) p = g.origin * p;  // link frame
  return pts;
}

// How far `p` lies outside the 8-corner box `first` of `body` (negative: inside), link frame.
double outsideBox(const RobotBody& body, size_t box, const Eigen::Vector3d& p) {
  const Eigen::Isometry3d& frame = body.box_frames[box];
  const Eigen::Vector3d half = (frame.inverse() * body.corners[8 * box + 7]).cwiseAbs();
  return ((frame.inverse() * p).cwiseAbs() - half).maxCoeff();
}

std::shared_ptr<const fcl::OcTree<double>> oneCell(const Eigen::Vector3d& world) {
  auto tree = std::make_shared<octomap::OcTree>(kCell);
  tree->updateNode(octomap::point3d(world.x(), world.y(), world.z()), true);
  return std::make_shared<const fcl::OcTree<double>>(std::static_pointer_cast<const octomap::OcTree>(tree));
}

Eigen::Vector3d cellCentre(const Eigen::Vector3d& world) {
  octomap::OcTree tree(kCell);
  const octomap::point3d c = tree.keyToCoord(tree.coordToKey(octomap::point3d(world.x(), world.y(), world.z())));
  return {c.x(), c.y(), c.z()};
}

// Whether a body other than `self` touches the tree (the gap test needs a cell only `self`'s box reaches).
bool otherBodyHits(const Standing& s, const RobotBody& self, const fcl::OcTree<double>& tree) {
  for (const RobotBody& body : s.bodies->bodies()) {
    if (&body == &self) continue;
    for (size_t k = 0; k < body.shapes.size(); ++k) {
      fcl::CollisionRequest<double> request;
      fcl::CollisionResult<double> result;
      fcl::collide(body.shapes[k].get(), s.poses[static_cast<size_t>(body.link)] * body.shape_origins[k], &tree,
                   fcl::Transform3d::Identity(), request, result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

}  // namespace

TEST(MeshBodies, EveryMeshVertexLiesInItsBodysBoxWholeAndSegmented) {
  const Standing s = standing();
  ASSERT_TRUE(s.bodies);
  const RobotBodies segmented = s.bodies->segmented(0.1);
  int checked = 0;
  for (size_t b = 0; b < s.bodies->bodies().size(); ++b) {
    const RobotBody& body = s.bodies->bodies()[b];
    const Link& link = s.robot->model.links()[static_cast<size_t>(body.link)];
    ASSERT_EQ(body.shapes.size(), link.collisions.size());
    for (size_t g = 0; g < link.collisions.size(); ++g) {
      EXPECT_EQ(body.shapes[g]->getNodeType(), fcl::GEOM_CONVEX) << body.name;
      for (const auto& p : meshVertices(link.collisions[g])) {
        EXPECT_LE(outsideBox(body, g, p), 1e-9) << body.name;
        // Some segment of the same body holds it too.
        double best = std::numeric_limits<double>::infinity();
        for (const RobotBody& seg : segmented.bodies())
          if (seg.source == static_cast<int>(b))
            for (size_t k = 0; k < seg.box_frames.size(); ++k) best = std::min(best, outsideBox(seg, k, p));
        EXPECT_LE(best, 1e-9) << body.name << " segmented";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000);
}

// A mesh link cut into segments (the crossing family's volumes): each segment bounds the part of the hull between its
// cuts, so a foot's toe segment is lower than its ankle one, and the segments together are smaller than the box.
TEST(MeshBodies, SegmentsBoundTheirPartOfTheHullNotASliceOfItsBox) {
  const Standing s = standing();
  ASSERT_TRUE(s.bodies);
  const RobotBodies segmented = s.bodies->segmented(0.09);
  const auto boxVolume = [](const RobotBody& body, size_t k) {
    const Eigen::Vector3d half = (body.box_frames[k].inverse() * body.corners[8 * k + 7]).cwiseAbs();
    return 8.0 * half.prod();
  };
  int feet = 0;
  for (size_t b = 0; b < s.bodies->bodies().size(); ++b) {
    const RobotBody& body = s.bodies->bodies()[b];
    double parts = 0.0;
    int n = 0;
    for (const RobotBody& seg : segmented.bodies())
      if (seg.source == static_cast<int>(b))
        for (size_t k = 0; k < seg.box_frames.size(); ++k, ++n) parts += boxVolume(seg, k);
    if (n < 2 || body.box_frames.size() != 1) continue;
    const double whole = boxVolume(body, 0);
    EXPECT_LE(parts, whole * (1.0 + 1e-9)) << body.name;
    if (body.link == s.robot->legs[0].soleLink() || body.name == "L_ANKLE_P_S" || body.name == "R_ANKLE_P_S") {
      // JVRC-1's foot (0.25 x 0.10 x 0.114 m box): its hull is 4 cm lower at the toe than at the ankle (0.87 of the
      // box in three 8.4 cm segments).
      EXPECT_LT(parts, 0.95 * whole) << body.name;
      ++feet;
    }
  }
  EXPECT_EQ(feet, 2);
}

// One occupied cell inside a body's tight box but clear of its hull: the sampled check says free where the box says
// hit. One cell on a hull vertex: the sampled check says hit.
TEST(MeshBodies, SampledCheckSeesTheHullNotItsBox) {
  const Standing s = standing();
  ASSERT_TRUE(s.bodies);
  int gaps = 0, hits = 0;
  for (const RobotBody& body : s.bodies->bodies()) {
    const Link& link = s.robot->model.links()[static_cast<size_t>(body.link)];
    if (link.collisions.size() != 1) continue;
    const Eigen::Isometry3d& pose = s.poses[static_cast<size_t>(body.link)];
    const std::vector<Eigen::Vector3d> pts = meshVertices(link.collisions[0]);
    ConvexHull hull;
    std::string error;
    ASSERT_TRUE(convexHull(pts, &hull, &error)) << error;
    // A cell clear of the hull: all its corners beyond one face plane.
    auto clearOfHull = [&](const Eigen::Vector3d& centre_world) {
      for (const auto& t : hull.triangles) {
        const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
        const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                      .cross(hull.vertices[static_cast<size_t>(t[2])] - a)
                                      .normalized();
        bool all = true;
        for (int i = 0; i < 8 && all; ++i) {
          const Eigen::Vector3d c =
              centre_world + 0.5 * kCell * Eigen::Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
          all = n.dot(pose.inverse() * c - a) > 1e-4;
        }
        if (all) return true;
      }
      return false;
    };
    // The box's corner regions: points near each box corner, stepped inwards until clear of the hull.
    const Eigen::Isometry3d& frame = body.box_frames[0];
    const Eigen::Vector3d half = (frame.inverse() * body.corners[7]).cwiseAbs();
    bool found = false;
    for (int corner = 0; corner < 8 && !found; ++corner) {
      const Eigen::Vector3d dir(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
      const Eigen::Vector3d local = frame * (dir.cwiseProduct(half - Eigen::Vector3d::Constant(kCell)));
      const Eigen::Vector3d cell = cellCentre(pose * local);
      if (outsideBox(body, 0, pose.inverse() * cell) > -1e-4 || !clearOfHull(cell)) continue;
      const auto tree = oneCell(cell);
      if (otherBodyHits(s, body, *tree)) continue;  // a neighbouring link fills that corner
      found = true;
      // The box would hit.
      fcl::Transform3d box_pose = fcl::Transform3d::Identity();
      box_pose.matrix() = (pose * frame).matrix();
      const fcl::Box<double> box(2.0 * half);
      fcl::CollisionRequest<double> request;
      fcl::CollisionResult<double> result;
      fcl::collide(&box, box_pose, tree.get(), fcl::Transform3d::Identity(), request, result);
      EXPECT_TRUE(result.isCollision()) << body.name;
      // Only this body could touch the cell; the check says free.
      SampledMotionChecker checker(s.bodies, tree);
      std::string hit;
      EXPECT_FALSE(checker.collides(s.traj, 0.0, 0.0, 0.005, false, nullptr, &hit)) << body.name << " vs " << hit;
      ++gaps;
    }
    // A hull vertex: its cell overlaps the hull.
    SampledMotionChecker on_vertex(s.bodies, oneCell(pose * hull.vertices[0]));
    std::string hit;
    EXPECT_TRUE(on_vertex.collides(s.traj, 0.0, 0.0, 0.005, false, nullptr, &hit)) << body.name;
    EXPECT_TRUE(on_vertex.collides(s.traj, 0.0, 0.0, 0.005, true, nullptr, &hit)) << body.name << " (prefilter)";
    ++hits;
  }
  EXPECT_GT(gaps, 3);
  EXPECT_GT(hits, 20);
}
