// JVRC-1, a third-party robot taken as its URDF is (installed by ./replan setup): the config's added sole frames and
// its mesh geometry agree.
#include <gtest/gtest.h>

#include <fstream>

#include "replan_core/gait/standing_posture.h"
#include "replan_core/model/collision_mesh.h"
#include "replan_core/model/robot_config.h"

using namespace replan;

namespace {

Robot loadJvrc1() {
  Robot robot;
  std::string error;
  EXPECT_EQ(loadRobot("jvrc1", &robot, &error), ConfigStatus::kOk)
      << error << " (`./replan setup` installs JVRC-1 into replan_description/third_party)";
  return robot;
}

}  // namespace

TEST(Jvrc1Model, LoadsTheUneditedUrdfWithItsMeshesAndTheConfigsSoleFrames) {
  const Robot robot = loadJvrc1();
  EXPECT_EQ(robot.model.numActuated(), 44);
  int meshes = 0;
  for (const Link& link : robot.model.links())
    for (const CollisionGeometry& g : link.collisions) {
      EXPECT_EQ(g.type, CollisionGeometry::Type::kMesh) << link.name;
      EXPECT_TRUE(std::ifstream(g.mesh_path).good()) << link.name << ": " << g.mesh_filename;
      ++meshes;
    }
  EXPECT_GT(meshes, 20);
  // The sole frames are not in the URDF: the config fixes them to the ankle links.
  std::ifstream urdf(robot.config.urdf_path);
  const std::string xml((std::istreambuf_iterator<char>(urdf)), std::istreambuf_iterator<char>());
  EXPECT_EQ(xml.find("l_sole"), std::string::npos);
  for (Side s : {Side::kLeft, Side::kRight}) {
    const Link& sole = robot.model.links()[static_cast<size_t>(robot.leg(s).soleLink())];
    EXPECT_TRUE(sole.collisions.empty());
    EXPECT_EQ(sole.mass, 0.0);
    const Joint& fixed = robot.model.joints()[static_cast<size_t>(sole.parent_joint)];
    EXPECT_EQ(fixed.type, Joint::Type::kFixed);
    EXPECT_EQ(robot.model.links()[static_cast<size_t>(fixed.parent_link)].name,
              s == Side::kLeft ? "L_ANKLE_P_S" : "R_ANKLE_P_S");
  }
}

// In the standing posture the lowest point of each foot mesh touches the floor (z = 0) within a millimetre, the
// footprint is centred on the sole frame, and no other mesh point is below the floor.
TEST(Jvrc1Model, SolesOnTheFloorAtTheStandingPosture) {
  const Robot robot = loadJvrc1();
  StandingPosture posture;
  std::string error;
  ASSERT_TRUE(solveStandingPosture(robot, Pose2D{0.3, -0.2, 0.4}, &posture, &error)) << error;
  std::vector<Eigen::Isometry3d> poses;
  robot.model.forwardKinematics(posture.base, robot.composeConfiguration(posture.legs[0], posture.legs[1]), &poses);
  double lowest_other = 1e9;
  for (size_t li = 0; li < robot.model.links().size(); ++li) {
    const Link& link = robot.model.links()[li];
    int side = -1;
    for (int s = 0; s < 2; ++s)
      if (robot.legs[s].childLinks().back() == static_cast<int>(li)) side = s;
    for (const CollisionGeometry& g : link.collisions) {
      std::vector<Eigen::Vector3d> pts;
      ASSERT_EQ(loadMeshVertices(g.mesh_path, g.mesh_scale, &pts, &error), MeshStatus::kOk) << error;
      if (side < 0) {
        for (const auto& p : pts) lowest_other = std::min(lowest_other, (poses[li] * g.origin * p).z());
        continue;
      }
      // The footprint in the sole frame: its bottom at z = 0, centred on the origin.
      const Eigen::Isometry3d sole = poses[static_cast<size_t>(robot.legs[side].soleLink())];
      Eigen::AlignedBox3d box;
      double lowest = 1e9;
      for (const auto& p : pts) {
        const Eigen::Vector3d w = poses[li] * g.origin * p;
        lowest = std::min(lowest, w.z());
        box.extend(sole.inverse() * w);
      }
      EXPECT_NEAR(lowest, 0.0, 1e-3) << link.name;
      EXPECT_NEAR(box.center().x(), 0.0, 2e-3) << link.name;
      EXPECT_NEAR(box.center().y(), 0.0, 2e-3) << link.name;
      EXPECT_NEAR(box.sizes().x(), robot.config.sole_length, 5e-3) << link.name;
      EXPECT_NEAR(box.sizes().y(), robot.config.sole_width, 5e-3) << link.name;
    }
  }
  EXPECT_GT(lowest_other, 0.01);
}

TEST(Jvrc1Model, ASoleFrameOnAMissingLinkIsRejected) {
  const Robot robot = loadJvrc1();
  std::ifstream in(robot.config.source_path);
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string parent = "parent: L_ANKLE_P_S";
  ASSERT_NE(yaml.find(parent), std::string::npos);
  yaml.replace(yaml.find(parent), parent.size(), "parent: L_ANKLE");
  // Next to the original, so that its relative URDF path still holds.
  const std::string path =
      robot.config.source_path.substr(0, robot.config.source_path.rfind('/')) + "/.test_jvrc1_bad.yaml";
  std::ofstream(path) << yaml;
  Robot bad;
  std::string error;
  EXPECT_EQ(loadRobot(path, &bad, &error), ConfigStatus::kInvalid);
  std::remove(path.c_str());
  EXPECT_NE(error.find("legs.left.sole_frame: 'L_ANKLE' is not a link"), std::string::npos) << error;
}
