// Kajita preview control: the Riccati solution, closed-loop stability, exact tracking and the effect of preview.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "replan_core/gait/preview_control.h"

using namespace replan;

namespace {

PreviewController design(int horizon = 320, double zc = 0.715) {
  PreviewController p;
  PreviewController::Design d;
  d.com_height = zc;
  d.horizon = horizon;
  std::string error;
  EXPECT_TRUE(p.design(d, &error)) << error;
  return p;
}

// Largest |ZMP − reference| when following `ref` from rest at ref[0].
double trackingError(const PreviewController& p, const std::vector<double>& ref, int n, CartState* final_state) {
  CartState x(ref[0], 0.0, 0.0);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    worst = std::max(worst, std::abs(p.zmp(x) - ref[k]));
    x = p.advance(x, p.jerk(x, ref.data() + k + 1));
  }
  if (final_state) *final_state = x;
  return worst;
}

}  // namespace

TEST(PreviewControl, RiccatiSolutionIsSymmetricPositiveDefiniteAndStabilising) {
  const PreviewController p = design();
  EXPECT_LT(p.riccatiResidual(), 1e-9);
  const Eigen::Matrix3d& P = p.riccati();
  EXPECT_LT((P - P.transpose()).norm(), 1e-9 * P.norm());
  // Positive semi-definite (the state weight CᵀQC has rank 1, the solution is positive definite).
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().minCoeff(), 0.0);
  const double t = 0.005;
  Eigen::Matrix3d a;
  a << 1, t, t * t / 2, 0, 1, t, 0, 0, 1;
  const Eigen::Vector3d b(t * t * t / 6, t * t / 2, t);
  const Eigen::Matrix3d closed = a - b * p.gainState();
  const auto eig = closed.eigenvalues();
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(eig[i]), 1.0);
  // The preview gains decay: the far future matters less than the near one.
  const auto& f = p.gainPreview();
  EXPECT_LT(std::abs(f[300]), 0.05 * std::abs(*std::max_element(f.begin(), f.end(), [](double x, double y) {
                                return std::abs(x) < std::abs(y);
                              })));
}

TEST(PreviewControl, ConstantReferenceIsTrackedExactly) {
  // The tail of the gains beyond the window makes Σ f = K₀: no steady-state bias.
  const PreviewController p = design();
  double sum = 0.0;
  for (double v : p.gainPreview()) sum += v;
  EXPECT_NEAR(sum, p.gainState()[0], 1e-9 * p.gainState()[0]);
  std::vector<double> ref(2000, 0.1);
  ref[0] = 0.0;
  CartState x;
  trackingError(p, ref, 1500, &x);
  EXPECT_NEAR(x[0], 0.1, 1e-6);
  EXPECT_NEAR(x[1], 0.0, 1e-6);
  EXPECT_NEAR(p.zmp(x), 0.1, 1e-6);
}

TEST(PreviewControl, PreviewLetsTheCoMAnticipateAStep) {
  // A 0.1 m ZMP shift over 0.1 s, 1 s ahead (a double support): with 1.6 s of preview the CoM starts moving
  // early and the ZMP follows within a centimetre; with 0.1 s it cannot anticipate.
  std::vector<double> ref(3000, 0.1);
  for (int k = 0; k < 220; ++k) ref[k] = k < 200 ? 0.0 : 0.1 * (k - 200) / 20.0;
  const double long_preview = trackingError(design(320), ref, 1200, nullptr);
  const double short_preview = trackingError(design(20), ref, 1200, nullptr);
  EXPECT_LT(long_preview, 0.01);
  EXPECT_GT(short_preview, 3.0 * long_preview);
}

TEST(PreviewControl, RejectsBadDesigns) {
  PreviewController p;
  PreviewController::Design d;
  std::string error;
  d.com_height = 0.0;
  EXPECT_FALSE(p.design(d, &error));
  EXPECT_FALSE(error.empty());
  d = PreviewController::Design();
  d.horizon = 0;
  EXPECT_FALSE(p.design(d, &error));
}
