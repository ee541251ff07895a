// Leg IK: the generic damped-Newton solver on both models (mini_biped has hip roll-pitch-yaw), the closed form
// on hrp2c, and unreachable targets.
#include <gtest/gtest.h>

#include <random>

#include "replan_core/gait/leg_ik.h"
#include "replan_core/model/robot_config.h"

using namespace replan;

namespace {

std::shared_ptr<const Robot> robot(const std::string& name) {
  std::string error;
  auto r = loadRobotShared(name, &error);
  EXPECT_TRUE(r) << error;
  return r;
}

// Random leg configurations within the limits, knee bent (away from the stretched singularity).
Vector6d randomPosture(const LegChain& chain, std::mt19937* rng, int knee) {
  Vector6d q;
  for (int i = 0; i < 6; ++i) {
    const double lo = chain.lower()[i], hi = chain.upper()[i];
    std::uniform_real_distribution<double> d(lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo));
    q[i] = d(*rng);
  }
  q[knee] = std::uniform_real_distribution<double>(0.3, 1.8)(*rng);
  return q;
}

void expectGenericSolves(const std::string& name, int knee) {
  auto r = robot(name);
  std::mt19937 rng(3);
  for (int side = 0; side < 2; ++side) {
    const LegChain& chain = r->legs[side];
    LegIk ik;
    std::string error;
    ASSERT_TRUE(ik.build(chain, &error)) << error;
    ik.setAnalyticEnabled(false);
    int solved = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Vector6d truth = randomPosture(chain, &rng, knee);
      const Eigen::Isometry3d target = chain.forward(truth);
      // Warm start 0.15 rad away on every joint, as a previous sample far away would be.
      Vector6d q = truth + 0.15 * Vector6d::Ones();
      double res = 1.0;
      if (ik.solve(target, &q, &res)) ++solved;
      const Eigen::Isometry3d fk = chain.forward(q);
      EXPECT_LT((fk.translation() - target.translation()).norm(), 1e-6) << name << " trial " << trial;
      EXPECT_LT(Eigen::AngleAxisd(fk.linear() * target.linear().transpose()).angle(), 1e-6);
      EXPECT_LT(res, 1e-9);
    }
    EXPECT_EQ(solved, 200);
  }
}

}  // namespace

TEST(LegIk, GenericSolverOnMiniBipedWithHipRollPitchYaw) {
  auto r = robot("mini_biped");
  LegIk ik;
  ASSERT_TRUE(ik.build(r->legs[0], nullptr));
  EXPECT_FALSE(ik.hasAnalyticSolver());  // other axis order: no closed form, the generic solver does it all
  expectGenericSolves("mini_biped", 3);
}

TEST(LegIk, GenericSolverOnHrp2c) { expectGenericSolves("hrp2c", 3); }

TEST(LegIk, ClosedFormOnHrp2cAgreesWithForwardKinematicsAndTheGenericSolver) {
  auto r = robot("hrp2c");
  std::mt19937 rng(11);
  for (int side = 0; side < 2; ++side) {
    LegIk ik;
    ASSERT_TRUE(ik.build(r->legs[side], nullptr));
    ASSERT_TRUE(ik.hasAnalyticSolver());
    for (int trial = 0; trial < 300; ++trial) {
      const Vector6d truth = randomPosture(r->legs[side], &rng, 3);
      const Eigen::Isometry3d target = r->legs[side].forward(truth);
      Vector6d q;
      ASSERT_TRUE(ik.solveAnalytic(target, &q));
      EXPECT_LT(ik.residual(q, target), 1e-9);
      // Same branch as the posture it came from (hip pitch within (−π/2, π/2), knee bent forward).
      EXPECT_LT((q - truth).cwiseAbs().maxCoeff(), 1e-7) << trial;
    }
  }
}

TEST(LegIk, UnreachableTargetFailsWithItsResidual) {
  for (const char* name : {"hrp2c", "mini_biped"}) {
    auto r = robot(name);
    LegIk ik;
    ASSERT_TRUE(ik.build(r->legs[0], nullptr));
    Vector6d q = 0.5 * (r->legs[0].lower() + r->legs[0].upper());
    Eigen::Isometry3d target = r->legs[0].forward(q);
    target.translation().z() -= 2.0;  // two metres below any reach
    double res = 0.0;
    EXPECT_FALSE(ik.solve(target, &q, &res)) << name;
    EXPECT_GT(res, 0.5);
    EXPECT_FALSE(ik.solveGlobal(target, &q, &res));
    EXPECT_TRUE(q.allFinite());
  }
}
