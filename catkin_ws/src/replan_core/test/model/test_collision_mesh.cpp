// Collision meshes: how URIs resolve, and that a hull and its tight box hold every vertex of the mesh.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

#include "replan_core/model/collision_mesh.h"
#include "replan_core/model/convex_hull.h"
#include "replan_core/model/robot_config.h"

using namespace replan;

namespace {

// A scratch tree: <root>/ws/pkg_a/meshes/a.stl, <root>/share/pkg_b/urdf/robot.urdf and <root>/share/pkg_b/m/b.stl.
class MeshUris : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/replan_mesh_uris_XXXXXX";
    root_ = mkdtemp(tmpl);
    for (const char* d :
         {"/ws", "/ws/pkg_a", "/ws/pkg_a/meshes", "/share", "/share/pkg_b", "/share/pkg_b/urdf", "/share/pkg_b/m"})
      mkdir((root_ + d).c_str(), 0755);
    std::ofstream(root_ + "/ws/pkg_a/meshes/a.stl") << "solid a\nendsolid a\n";
    std::ofstream(root_ + "/share/pkg_b/m/b.stl") << "solid b\nendsolid b\n";
  }
  void TearDown() override { std::system(("rm -rf " + root_).c_str()); }
  std::string root_;
};

}  // namespace

TEST_F(MeshUris, PackageUrisResolveThroughTheSearchPathThenNextToTheUrdf) {
  std::string path, error;
  const std::string urdf_dir = root_ + "/share/pkg_b/urdf";
  // A folder of the search path that holds the package, and one that is the package.
  EXPECT_TRUE(resolveMeshUri("package://pkg_a/meshes/a.stl", urdf_dir, {"/nonexistent", root_ + "/ws"}, &path, &error))
      << error;
  EXPECT_EQ(path, root_ + "/ws/pkg_a/meshes/a.stl");
  EXPECT_TRUE(resolveMeshUri("package://pkg_a/meshes/a.stl", urdf_dir, {root_ + "/ws/pkg_a"}, &path, &error)) << error;
  EXPECT_EQ(path, root_ + "/ws/pkg_a/meshes/a.stl");
  // Not on the search path: the URDF's ancestor folder named like the package.
  EXPECT_TRUE(resolveMeshUri("package://pkg_b/m/b.stl", urdf_dir, {root_ + "/ws"}, &path, &error)) << error;
  EXPECT_EQ(path, root_ + "/share/pkg_b/m/b.stl");
  // Relative to the URDF, file:// and absolute.
  EXPECT_TRUE(resolveMeshUri("../m/b.stl", urdf_dir, {}, &path, &error)) << error;
  EXPECT_EQ(path, urdf_dir + "/../m/b.stl");
  EXPECT_TRUE(resolveMeshUri("file://" + root_ + "/share/pkg_b/m/b.stl", "", {}, &path, &error)) << error;
  EXPECT_TRUE(resolveMeshUri(root_ + "/share/pkg_b/m/b.stl", "", {}, &path, &error)) << error;
}

TEST_F(MeshUris, AMissingMeshNamesThePlacesTried) {
  std::string path, error;
  EXPECT_FALSE(resolveMeshUri("package://pkg_c/x.stl", root_ + "/share/pkg_b/urdf", {root_ + "/ws"}, &path, &error));
  EXPECT_NE(error.find("package://pkg_c/x.stl"), std::string::npos) << error;
  EXPECT_NE(error.find(root_ + "/ws/pkg_c/x.stl"), std::string::npos) << error;
  EXPECT_FALSE(resolveMeshUri("nothing.dae", root_, {}, &path, &error));
  EXPECT_NE(error.find(root_ + "/nothing.dae"), std::string::npos) << error;
}

TEST(ConvexHull, CubeHasItsEightCornersAndTwelveOutwardTriangles) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? 1.0 : -1.0, i & 2 ? 2.0 : -2.0, i & 4 ? 0.5 : -0.5);
  pts.emplace_back(0.1, 0.2, 0.0);  // inside
  ConvexHull hull;
  std::string error;
  ASSERT_TRUE(convexHull(pts, &hull, &error)) << error;
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n =
        (hull.vertices[static_cast<size_t>(t[1])] - a).cross(hull.vertices[static_cast<size_t>(t[2])] - a);
    EXPECT_GT(n.dot(a), 0.0);  // outward: the centre (origin) lies behind every face
  }
  Eigen::Isometry3d frame;
  Eigen::Vector3d half;
  tightBox(pts, hull, &frame, &half);
  EXPECT_NEAR(half.prod(), 1.0 * 2.0 * 0.5, 1e-9);
  EXPECT_FALSE(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, &hull, &error));  // coplanar
}

// Every collision mesh of JVRC-1: its hull and the hull's tight box hold every vertex, and the box is not much
// larger than the vertices' own bounding box in the mesh frame.
TEST(ConvexHull, Jvrc1HullsAndTheirBoxesHoldEveryMeshVertex) {
  Robot robot;
  std::string error;
  ASSERT_EQ(loadRobot("jvrc1", &robot, &error), ConfigStatus::kOk) << error << " (./replan setup installs JVRC-1)";
  int meshes = 0;
  for (const Link& link : robot.model.links()) {
    for (const CollisionGeometry& g : link.collisions) {
      ASSERT_EQ(g.type, CollisionGeometry::Type::kMesh);
      std::vector<Eigen::Vector3d> pts;
      ASSERT_EQ(loadMeshVertices(g.mesh_path, g.mesh_scale, &pts, &error), MeshStatus::kOk) << error;
      ConvexHull hull;
      ASSERT_TRUE(convexHull(pts, &hull, &error)) << link.name << ": " << error;
      Eigen::Isometry3d frame;
      Eigen::Vector3d half;
      tightBox(pts, hull, &frame, &half);
      Eigen::AlignedBox3d aabb;
      double worst_face = -1.0, worst_box = -1.0;
      for (const auto& p : pts) {
        aabb.extend(p);
        for (const auto& t : hull.triangles) {
          const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
          const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                        .cross(hull.vertices[static_cast<size_t>(t[2])] - a)
                                        .normalized();
          worst_face = std::max(worst_face, n.dot(p - a));
        }
        worst_box = std::max(worst_box, ((frame.inverse() * p).cwiseAbs() - half).maxCoeff());
      }
      EXPECT_LE(worst_face, 1e-9) << link.name << ": a vertex lies outside its hull";
      EXPECT_LE(worst_box, 1e-9) << link.name << ": a vertex lies outside the hull's box";
      EXPECT_LE(8.0 * half.prod(), aabb.volume() + 1e-12) << link.name << ": the tight box is larger than the AABB";
      ++meshes;
    }
  }
  EXPECT_GT(meshes, 20);
}
