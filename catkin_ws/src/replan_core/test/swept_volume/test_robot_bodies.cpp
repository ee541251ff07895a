// The robot's exact shapes grown by a margin (RobotBodies::inflated), which bench_swept_volume uses to bound how far
// a free step's motion clears the map: each primitive grows by the margin on every side, the boxes the swept volumes
// bound do not change, and a mesh robot says why it cannot be grown.
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <memory>

#include "replan_core/swept_volume/robot_bodies.h"

using namespace replan;

namespace {

RobotBodies bodiesOf(const std::string& name) {
  std::string error;
  auto robot = loadRobotShared(name, &error);
  EXPECT_TRUE(robot) << error;
  RobotBodies bodies;
  if (robot) {
    EXPECT_TRUE(RobotBodies::fromRobot(robot, &bodies, &error)) << error;
  }
  return bodies;
}

/// Does `shape`, at the origin, touch an octree whose only occupied cell (2 mm) is centred at `cell`?
bool touchesCell(const fcl::CollisionGeometry<double>& shape, const Eigen::Vector3d& cell) {
  auto tree = std::make_shared<octomap::OcTree>(0.002);
  tree->updateNode(
      octomap::point3d(static_cast<float>(cell.x()), static_cast<float>(cell.y()), static_cast<float>(cell.z())), true);
  const fcl::OcTree<double> fcl_tree(tree);
  fcl::CollisionRequest<double> request;
  fcl::CollisionResult<double> result;
  fcl::collide(&shape, fcl::Transform3d::Identity(), &fcl_tree, fcl::Transform3d::Identity(), request, result);
  return result.isCollision();
}

}  // namespace

TEST(RobotBodies, InflatedGrowsEveryPrimitiveByTheMarginOnEachSide) {
  const RobotBodies bodies = bodiesOf("hrp2c");
  ASSERT_FALSE(bodies.bodies().empty());
  RobotBodies grown;
  std::string error;
  ASSERT_TRUE(bodies.inflated(0.02, &grown, &error)) << error;
  ASSERT_EQ(grown.bodies().size(), bodies.bodies().size());
  int boxes = 0, cylinders = 0;
  for (size_t b = 0; b < bodies.bodies().size(); ++b) {
    const RobotBody& a = bodies.bodies()[b];
    const RobotBody& g = grown.bodies()[b];
    ASSERT_EQ(g.shapes.size(), a.shapes.size()) << a.name;
    EXPECT_EQ(g.corners, a.corners) << a.name;  // the swept volumes' boxes stay the real geometry's
    for (size_t k = 0; k < a.shapes.size(); ++k) {
      if (const auto* box = dynamic_cast<const fcl::Box<double>*>(a.shapes[k].get())) {
        const auto* big = dynamic_cast<const fcl::Box<double>*>(g.shapes[k].get());
        ASSERT_NE(big, nullptr) << a.name;
        EXPECT_TRUE(big->side.isApprox(box->side + Eigen::Vector3d::Constant(0.04), 1e-12)) << a.name;
        ++boxes;
      } else if (const auto* cyl = dynamic_cast<const fcl::Cylinder<double>*>(a.shapes[k].get())) {
        const auto* big = dynamic_cast<const fcl::Cylinder<double>*>(g.shapes[k].get());
        ASSERT_NE(big, nullptr) << a.name;
        EXPECT_NEAR(big->radius, cyl->radius + 0.02, 1e-12) << a.name;
        EXPECT_NEAR(big->lz, cyl->lz + 0.04, 1e-12) << a.name;
        ++cylinders;
      } else if (const auto* sph = dynamic_cast<const fcl::Sphere<double>*>(a.shapes[k].get())) {
        const auto* big = dynamic_cast<const fcl::Sphere<double>*>(g.shapes[k].get());
        ASSERT_NE(big, nullptr) << a.name;
        EXPECT_NEAR(big->radius, sph->radius + 0.02, 1e-12) << a.name;
      }
    }
  }
  EXPECT_GT(boxes + cylinders, 10);
}

TEST(RobotBodies, AGrownShapeTouchesWhatLiesWithinItsMargin) {
  // The first box of hrp2c's bodies, in its own frame, and a cell 15 mm off its +x face: clear of the box and of the
  // box grown by 1 cm, touched by the box grown by 2 cm.
  const RobotBodies bodies = bodiesOf("hrp2c");
  RobotBodies by_1cm, by_2cm;
  std::string error;
  ASSERT_TRUE(bodies.inflated(0.01, &by_1cm, &error)) << error;
  ASSERT_TRUE(bodies.inflated(0.02, &by_2cm, &error)) << error;
  for (size_t b = 0; b < bodies.bodies().size(); ++b) {
    const auto& shapes = bodies.bodies()[b].shapes;
    for (size_t k = 0; k < shapes.size(); ++k) {
      const auto* box = dynamic_cast<const fcl::Box<double>*>(shapes[k].get());
      if (!box) continue;
      const Eigen::Vector3d cell(0.5 * box->side.x() + 0.015, 0.0, 0.0);
      EXPECT_FALSE(touchesCell(*shapes[k], cell)) << bodies.bodies()[b].name;
      EXPECT_FALSE(touchesCell(*by_1cm.bodies()[b].shapes[k], cell)) << bodies.bodies()[b].name;
      EXPECT_TRUE(touchesCell(*by_2cm.bodies()[b].shapes[k], cell)) << bodies.bodies()[b].name;
      return;
    }
  }
  FAIL() << "hrp2c has no box";
}

TEST(RobotBodies, AMeshRobotCannotBeInflatedAndSaysWhichBody) {
  const RobotBodies bodies = bodiesOf("jvrc1");
  ASSERT_FALSE(bodies.bodies().empty());
  RobotBodies grown;
  std::string error;
  EXPECT_FALSE(bodies.inflated(0.01, &grown, &error));
  EXPECT_NE(error.find("body '"), std::string::npos) << error;
  EXPECT_NE(error.find("only boxes, cylinders and spheres"), std::string::npos) << error;
}
