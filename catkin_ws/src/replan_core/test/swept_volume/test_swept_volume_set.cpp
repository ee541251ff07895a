// The swept-volume set's data structure, storage and FCL check, on volumes given piece by piece. The volumes
// computed from the gait's motion are tested in test_swept_volume_conservative.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "replan_core/environment/occupancy_map.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

using namespace replan;

namespace {

VolumePiece piece(const Eigen::Vector3d& c, const Eigen::Vector3d& half, float t, int link, StepPhase phase,
                  double yaw = 0.0) {
  VolumePiece p;
  p.set(c, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), half);
  p.t_begin = t;
  p.t_end = t + 0.05f;
  p.link = static_cast<int16_t>(link);
  p.phase = phase;
  return p;
}

/// Two poses, one apex level; each volume a row of small boxes along x at the pose's y (left swing frame).
std::shared_ptr<SweptVolumeSet> makeSet() {
  const std::vector<Pose2D> poses = {{0.0, 0.19, 0.0}, {0.2, 0.19, 0.0}};
  const ActionSet actions = ActionSet::fromPoses(poses, {0.05}, {{0, 0}, {1, 0}});
  auto set = std::make_shared<SweptVolumeSet>();
  set->reset(actions, SweptVolumeParameters(), 42, {"foot", "shin"});
  for (int pose = 0; pose < 2; ++pose) {
    std::vector<VolumePiece> up;
    for (int i = 0; i < 5; ++i)  // the foot lifting behind the support foot
      up.push_back(piece({-0.1 + 0.02 * i, 0.19, 0.05 + 0.01 * i}, {0.02, 0.02, 0.02}, 0.05f * i, 0, StepPhase::kUp));
    set->setUpVolume(pose, set->addVolume(up));
  }
  for (int a = 0; a < 2; ++a) {
    std::vector<VolumePiece> down;
    const double x_end = poses[static_cast<size_t>(a)].x;
    for (int i = 0; i < 6; ++i)
      down.push_back(
          piece({x_end * i / 5.0, 0.19, 0.1 - 0.015 * i}, {0.03, 0.02, 0.02}, 0.35f + 0.05f * i, 1, StepPhase::kDown));
    set->setDownVolume(a, set->addVolume(down));
  }
  return set;
}

ObstaclePose at(double x, double y, double z) { return ObstaclePose::fromXyzRpy(x, y, z, 0, 0, 0); }

}  // namespace

TEST(SweptVolumeChecker, FreeCollisionAndTheEarliestPiece) {
  auto set = makeSet();
  OccupancyMap map;
  SweptVolumeChecker checker(set, map.fclTree());
  const Pose2D support(1.0, 0.0, 0.0);
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 1), StepCheck::kFree);
  // A bar across the path of the down half at x = 1.1 (support frame x = 0.1), 5 cm high.
  ASSERT_EQ(map.setObstacle("bar", ObstacleShape::box(0.01, 1.0, 0.01), at(1.1, 0.0, 0.075)), MapStatus::kOk);
  PieceHit hit;
  ASSERT_EQ(checker.check(support, Side::kRight, 0, 1, &hit), StepCheck::kCollision);
  EXPECT_EQ(hit.phase, StepPhase::kDown);
  EXPECT_EQ(hit.link, "shin");
  EXPECT_NEAR(hit.pose.translation().y(), 0.19, 1e-6);
  // The action landing at x = 0 does not reach the bar.
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 0), StepCheck::kFree);
  // A second obstacle under the up half: the earliest colliding piece is reported.
  ASSERT_EQ(map.setObstacle("block", ObstacleShape::box(0.05, 0.05, 0.05), at(0.97, 0.19, 0.07)), MapStatus::kOk);
  ASSERT_EQ(checker.check(support, Side::kRight, 0, 1, &hit), StepCheck::kCollision);
  EXPECT_EQ(hit.phase, StepPhase::kUp);
  EXPECT_EQ(hit.link, "foot");
  EXPECT_GT(hit.t_begin, 0.0f);  // the first up piece (x < -0.08) stays clear of the block cells (x > -0.06)
  // Moving both away makes the step free again: checks see the live map.
  ASSERT_EQ(map.moveObstacle("bar", at(5.0, 0.0, 0.075)), MapStatus::kOk);
  ASSERT_EQ(map.moveObstacle("block", at(5.0, 2.0, 0.07)), MapStatus::kOk);
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 1), StepCheck::kFree);
}

TEST(SweptVolumeChecker, RightSwingIsTheMirrorImageAndTheSupportPoseIsApplied) {
  auto set = makeSet();
  OccupancyMap map;
  SweptVolumeChecker checker(set, map.fclTree());
  // Obstacle on the right of a left support foot facing +y: support frame (0.1, -0.19) -> world (0.19, 0.1).
  ASSERT_EQ(map.setObstacle("b", ObstacleShape::box(0.04, 0.04, 0.2), at(0.19, 0.1, 0.1)), MapStatus::kOk);
  const Pose2D support(0.0, 0.0, M_PI / 2);
  EXPECT_EQ(checker.check(support, Side::kLeft, 0, 1), StepCheck::kCollision);
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 1), StepCheck::kFree);  // left swing sweeps (−0.19, 0.1)
  std::vector<PieceHit> pieces;
  checker.stepPieces(support, Side::kLeft, 0, 1, &pieces);
  ASSERT_EQ(pieces.size(), 11u);
  for (const auto& p : pieces) EXPECT_NEAR(p.pose.translation().x(), 0.19, 1e-5);
}

// The second level: where a half's coarse volume collides, its fine volume decides, in check() and in the half checks;
// the earliest colliding piece is then the fine volume's. Without refinement the coarse volume answers alone.
TEST(SweptVolumeChecker, TheFineVolumeDecidesWhereTheCoarseOneCollides) {
  auto set = makeSet();
  // Action 1's fine landing volume: the same row of boxes, 3 cm lower and 1 cm tall (left swing frame).
  std::vector<VolumePiece> fine;
  for (int i = 0; i < 6; ++i)
    fine.push_back(
        piece({0.2 * i / 5.0, 0.19, 0.07 - 0.015 * i}, {0.03, 0.02, 0.005}, 0.35f + 0.05f * i, 1, StepPhase::kDown));
  set->setFineDownVolume(1, set->addVolume(fine));
  OccupancyMap map;
  SweptVolumeChecker checker(set, map.fclTree());
  SweptVolumeChecker coarse(set, map.fclTree());
  coarse.setRefine(false);
  const Pose2D support(1.0, 0.0, 0.0);
  // A bar at x = 1.1 (support frame 0.1), z 0.08 to 0.09 (its cells at most 2 cm larger): in the coarse third piece
  // (z 0.05 to 0.09), well above the fine one (z 0.035 to 0.045), clear of the up half (x <= 0).
  ASSERT_EQ(map.setObstacle("bar", ObstacleShape::box(0.01, 1.0, 0.01), at(1.1, 0.0, 0.085)), MapStatus::kOk);
  EXPECT_EQ(coarse.check(support, Side::kRight, 0, 1), StepCheck::kCollision);
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 1), StepCheck::kFree);
  EXPECT_EQ(checker.checkLanding(support, Side::kRight, 1), StepCheck::kFree);
  EXPECT_EQ(checker.counters().refinements, 2u);
  EXPECT_EQ(checker.counters().refined_free, 2u);
  // Action 0 lands short of the bar: its coarse volume clears it, nothing to refine.
  EXPECT_EQ(checker.check(support, Side::kRight, 0, 0), StepCheck::kFree);
  EXPECT_EQ(checker.counters().refinements, 2u);
  // Lower, the bar meets the fine volume too: a collision, named by the fine piece.
  ASSERT_EQ(map.moveObstacle("bar", at(1.1, 0.0, 0.04)), MapStatus::kOk);
  PieceHit hit;
  ASSERT_EQ(checker.check(support, Side::kRight, 0, 1, &hit), StepCheck::kCollision);
  EXPECT_EQ(hit.phase, StepPhase::kDown);
  EXPECT_NEAR(hit.half_extents.z(), 0.005, 1e-6);
  EXPECT_EQ(checker.counters().refined_free, 2u);
  // The fine ranges survive the cache.
  const std::string path = ::testing::TempDir() + "/replan_sv_fine_test.bin";
  std::string error;
  ASSERT_EQ(set->save(path, &error), SweptVolumeStatus::kOk) << error;
  SweptVolumeSet loaded;
  ASSERT_EQ(SweptVolumeSet::load(path, 42, &loaded, &error), SweptVolumeStatus::kOk) << error;
  EXPECT_EQ(loaded.fineDownVolume(1).piece_count, 6u);
  EXPECT_EQ(loaded.fineDownVolume(0).piece_count, 0u);
  std::remove(path.c_str());
}

TEST(SweptVolumeChecker, BadRequestsAreRejected) {
  auto set = makeSet();
  OccupancyMap map;
  SweptVolumeChecker checker(set, map.fclTree());
  EXPECT_EQ(checker.check({0, 0, 0}, Side::kRight, 0, 7), StepCheck::kUnknownAction);
  EXPECT_EQ(checker.check({0, 0, 0}, Side::kRight, -1, 0), StepCheck::kUnknownAction);
  EXPECT_EQ(checker.check({NAN, 0, 0}, Side::kRight, 0, 0), StepCheck::kNonFinitePose);
}

TEST(SweptVolumeSet, TreeNodesContainTheirPieces) {
  auto set = makeSet();
  for (int a = 0; a < 2; ++a) {
    const VolumeRange& r = set->downVolume(a);
    const VolumeNode& root = set->nodes()[r.first_node];
    for (uint32_t i = 0; i < r.piece_count; ++i) {
      Eigen::Vector3d corners[8];
      pieceCorners(set->pieces()[r.first_piece + i], corners);
      for (const auto& c : corners)
        EXPECT_TRUE(((c - root.centre()).cwiseAbs() - root.halfExtents()).maxCoeff() <= 1e-7);
    }
  }
}

TEST(SweptVolumeSet, CacheRoundTripAndRejection) {
  auto set = makeSet();
  const std::string path = ::testing::TempDir() + "/replan_sv_test.bin";
  std::string error;
  ASSERT_EQ(set->save(path, &error), SweptVolumeStatus::kOk) << error;
  SweptVolumeSet loaded;
  ASSERT_EQ(SweptVolumeSet::load(path, 42, &loaded, &error), SweptVolumeStatus::kOk) << error;
  EXPECT_EQ(loaded.actions().size(), 2u);
  EXPECT_EQ(loaded.pieces().size(), set->pieces().size());
  EXPECT_EQ(loaded.linkNames(), set->linkNames());
  EXPECT_EQ(loaded.downVolume(1).piece_count, 6u);
  EXPECT_NEAR(loaded.actions().action(1).landing.x, 0.2, 1e-12);
  EXPECT_EQ(SweptVolumeSet::load(path, 43, &loaded, &error), SweptVolumeStatus::kCacheCorrupt);
  EXPECT_NE(error.find("hash"), std::string::npos);
  EXPECT_EQ(SweptVolumeSet::load(path + ".none", 42, &loaded, &error), SweptVolumeStatus::kCacheMiss);
  // A truncated file is corrupt, never half-loaded.
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 9));
  EXPECT_EQ(SweptVolumeSet::load(path, 42, &loaded, &error), SweptVolumeStatus::kCacheCorrupt);
  // A tree whose root names itself as its child (a cycle) is rejected: the checker's search relies on the shape.
  const VolumeNode& root = set->nodes()[set->downVolume(1).first_node];
  ASSERT_GE(root.left, 0);
  const size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&root), sizeof(root)));
  ASSERT_NE(at, std::string::npos);
  VolumeNode cyclic = root;
  cyclic.left = 0;
  bytes.replace(at, sizeof(cyclic), std::string(reinterpret_cast<const char*>(&cyclic), sizeof(cyclic)));
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(SweptVolumeSet::load(path, 42, &loaded, &error), SweptVolumeStatus::kCacheCorrupt);
  EXPECT_NE(error.find("tree"), std::string::npos) << error;
  std::remove(path.c_str());
}
