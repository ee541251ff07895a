// The measured stance: soles' poses to footsteps with their checks, and the rigid re-anchoring of the model's stance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "replan_core/planner/footstep_planner.h"
#include "replan_core/replanner/measured_stance.h"

namespace replan {
namespace {

Eigen::Isometry3d sole(double x, double y, double z, double yaw, double pitch = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return p;
}

TEST(MeasuredStance, SolesStandingOnTheFloorGiveTheirCentresAndHeadings) {
  MeasuredStanceParameters p;
  Footstep l, r;
  l.apex_height = r.apex_height = 0.07;
  std::string why;
  // Slightly pitched and a few mm above the floor, as a sole rests on a compliant floor.
  ASSERT_EQ(stanceFromSoles(sole(1.2, 0.45, 0.004, 0.3, 0.02), sole(1.25, 0.27, -0.002, 0.25), p, &l, &r, &why),
            MeasuredStanceStatus::kOk)
      << why;
  EXPECT_EQ(l.side, Side::kLeft);
  EXPECT_EQ(r.side, Side::kRight);
  EXPECT_NEAR(l.pose.x, 1.2, 1e-12);
  EXPECT_NEAR(l.pose.y, 0.45, 1e-12);
  EXPECT_NEAR(l.pose.yaw, 0.3, 1e-12);  // a pitch about the sole's y axis leaves its heading
  EXPECT_NEAR(r.pose.yaw, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(l.apex_height, 0.07);
}

TEST(MeasuredStance, FeetOffTheFloorTiltedSwappedOrBrokenAreRefusedWithAReason) {
  MeasuredStanceParameters p;
  Footstep l, r;
  l.pose = Pose2D(9, 9, 0);
  std::string why;
  const Eigen::Isometry3d right = sole(0, -0.095, 0, 0);
  EXPECT_EQ(stanceFromSoles(sole(0, 0.095, 0.05, 0), right, p, &l, &r, &why), MeasuredStanceStatus::kOffTheFloor);
  EXPECT_NE(why.find("left sole is 0.05 m off the floor"), std::string::npos) << why;
  EXPECT_EQ(stanceFromSoles(sole(0, 0.095, 0, 0, 0.3), right, p, &l, &r, &why), MeasuredStanceStatus::kTilted);
  EXPECT_EQ(stanceFromSoles(sole(0, -0.2, 0, 0), right, p, &l, &r, &why), MeasuredStanceStatus::kFeetSwapped);
  Eigen::Isometry3d nan = sole(0, 0.095, 0, 0);
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(stanceFromSoles(nan, right, p, &l, &r, &why), MeasuredStanceStatus::kNonFinite);
  Eigen::Isometry3d scaled = sole(0, 0.095, 0, 0);
  scaled.linear() *= 1.1;
  EXPECT_EQ(stanceFromSoles(scaled, right, p, &l, &r, &why), MeasuredStanceStatus::kNotRotation);
  EXPECT_EQ(l.pose.x, 9.0);  // untouched on failure

  MeasuredStanceParameters bad;
  bad.max_sole_tilt = 0.0;
  EXPECT_FALSE(bad.validate(&why));
  EXPECT_NE(why.find("max_sole_tilt"), std::string::npos) << why;
}

// A stance that slid and turned as one piece: the offset is the feet centre's motion, the re-anchored model stance is
// the measured one, and it keeps the model's placement of one foot relative to the other exactly (the joints the
// controller holds).
TEST(MeasuredStance, ReanchoringMovesTheModelStanceRigidlyOntoTheMeasuredCentre) {
  Footstep ml, mr;
  stanceAround(Pose2D(6.0, 1.2, 1.57), 0.19, &ml, &mr);
  mr.pose = mr.pose.compose(Pose2D(0.03, 0.0, -0.05));  // not quite parallel, as a walk may end
  const Pose2D drift(0.12, -0.11, 0.105);               // about the world origin
  Footstep ql = ml, qr = mr;
  ql.pose = drift.compose(ml.pose);
  qr.pose = drift.compose(mr.pose);
  const StanceOffset o = stanceOffset(ml, mr, ql, qr);
  const Pose2D c0 = feetCentre(ml, mr), c1 = feetCentre(ql, qr);
  EXPECT_NEAR(o.xy, std::hypot(c1.x - c0.x, c1.y - c0.y), 1e-12);
  EXPECT_GT(o.xy, 0.1);  // a turn about the origin moves a stance 6 m away by more than the translation
  EXPECT_NEAR(o.yaw, 0.105, 1e-9);
  EXPECT_NEAR(o.feet_mismatch, 0.0, 1e-9);
  Footstep al, ar;
  reanchoredStance(ml, mr, ql, qr, &al, &ar);
  EXPECT_NEAR(al.pose.x, ql.pose.x, 1e-9);
  EXPECT_NEAR(al.pose.y, ql.pose.y, 1e-9);
  EXPECT_NEAR(ar.pose.x, qr.pose.x, 1e-9);
  EXPECT_NEAR(wrapAngle(ar.pose.yaw - qr.pose.yaw), 0.0, 1e-9);
  const Pose2D rel_model = ml.pose.relative(mr.pose), rel_new = al.pose.relative(ar.pose);
  EXPECT_NEAR(rel_new.x, rel_model.x, 1e-12);
  EXPECT_NEAR(rel_new.y, rel_model.y, 1e-12);
  EXPECT_NEAR(rel_new.yaw, rel_model.yaw, 1e-12);

  // One foot alone 4 cm off: the centre moves 2 cm, and each foot disagrees 2 cm with the model's placement.
  qr = mr;
  ql = ml;
  ql.pose = ml.pose.compose(Pose2D(0.04, 0.0, 0.0));
  const StanceOffset one = stanceOffset(ml, mr, ql, qr);
  EXPECT_NEAR(one.xy, 0.02, 1e-9);
  EXPECT_NEAR(one.feet_mismatch, 0.02, 2e-3);
}

}  // namespace
}  // namespace replan
