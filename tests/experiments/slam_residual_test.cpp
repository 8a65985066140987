// The analytic RGB-D residual Jacobians against Ceres autodiff of an independent templated
// implementation of the same residual (rgbd_residual.h), and the residual against a
// hand-computed projection.

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "slam/rgbd_residual.h"

namespace vantage::slam_internal {
namespace {

PinholeModel Model() {
  PinholeModel m;
  m.fx = 465.6;
  m.fy = 625.2;
  m.cx = 320.0;
  m.cy = 240.0;
  m.inv_pixel_sigma = 2.0;  // σ_p = 0.5 px
  return m;
}

template <int kRows>
void ExpectJacobiansMatchAutodiff(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const PinholeModel model = Model();
  Eigen::Quaterniond q(unit(rng), unit(rng), unit(rng), unit(rng));
  q.normalize();
  const Eigen::Vector3d t(unit(rng), unit(rng), unit(rng));
  // A point 2-6 m in front of the camera.
  const Eigen::Vector3d p_c(unit(rng), unit(rng), 4.0 + unit(rng));
  const Eigen::Vector3d p_w = q.conjugate() * (p_c - t);
  Measurement z;
  z.pixel = Eigen::Vector2d(300.0 + 10.0 * unit(rng), 200.0 + 10.0 * unit(rng));
  if constexpr (kRows == 3) {
    z.depth = p_c.z() + 0.05 * unit(rng);
    z.inv_depth_sigma = 1.0 / (1.425e-3 * z.depth * z.depth);
  }
  z.weight = 0.8;

  double q_data[4] = {q.x(), q.y(), q.z(), q.w()};
  double t_data[3] = {t.x(), t.y(), t.z()};
  double p_data[3] = {p_w.x(), p_w.y(), p_w.z()};
  const double* params[3] = {q_data, t_data, p_data};

  BundleCost<kRows> analytic(model, z);
  ceres::AutoDiffCostFunction<BundleResidual<kRows>, kRows, 4, 3, 3> autodiff(
      new BundleResidual<kRows>(model, z));
  double r_a[kRows], r_b[kRows];
  double jq_a[kRows * 4], jt_a[kRows * 3], jp_a[kRows * 3];
  double jq_b[kRows * 4], jt_b[kRows * 3], jp_b[kRows * 3];
  double* jac_a[3] = {jq_a, jt_a, jp_a};
  double* jac_b[3] = {jq_b, jt_b, jp_b};
  ASSERT_TRUE(analytic.Evaluate(params, r_a, jac_a));
  ASSERT_TRUE(autodiff.Evaluate(params, r_b, jac_b));
  for (int i = 0; i < kRows; ++i) EXPECT_NEAR(r_a[i], r_b[i], 1e-9);
  for (int i = 0; i < kRows * 4; ++i) EXPECT_NEAR(jq_a[i], jq_b[i], 1e-7 * (1 + std::abs(jq_b[i])));
  for (int i = 0; i < kRows * 3; ++i) {
    EXPECT_NEAR(jt_a[i], jt_b[i], 1e-7 * (1 + std::abs(jt_b[i])));
    EXPECT_NEAR(jp_a[i], jp_b[i], 1e-7 * (1 + std::abs(jp_b[i])));
  }

  // Pose-only cost: same residual and pose Jacobians.
  TrackingCost<kRows> tracking(model, z, p_w);
  double r_c[kRows], jq_c[kRows * 4], jt_c[kRows * 3];
  double* jac_c[2] = {jq_c, jt_c};
  ASSERT_TRUE(tracking.Evaluate(params, r_c, jac_c));
  for (int i = 0; i < kRows; ++i) EXPECT_DOUBLE_EQ(r_c[i], r_a[i]);
  for (int i = 0; i < kRows * 4; ++i) EXPECT_DOUBLE_EQ(jq_c[i], jq_a[i]);
  for (int i = 0; i < kRows * 3; ++i) EXPECT_DOUBLE_EQ(jt_c[i], jt_a[i]);

  // Hand-computed residual.
  const double u = model.fx * p_c.x() / p_c.z() + model.cx;
  const double v = model.fy * p_c.y() / p_c.z() + model.cy;
  EXPECT_NEAR(r_a[0], (u - z.pixel.x()) * model.inv_pixel_sigma * z.weight, 1e-9);
  EXPECT_NEAR(r_a[1], (v - z.pixel.y()) * model.inv_pixel_sigma * z.weight, 1e-9);
  if constexpr (kRows == 3) {
    EXPECT_NEAR(r_a[2], (p_c.z() - z.depth) * z.inv_depth_sigma * z.weight, 1e-9);
  }
  double squared = 0.0;
  for (int i = 0; i < kRows; ++i) squared += r_a[i] * r_a[i];
  EXPECT_NEAR(SquaredWhitenedError(model, z, q_data, t_data, p_w), squared, 1e-9 * (1 + squared));
}

TEST(RgbdResidual, AnalyticJacobiansMatchAutodiffWithDepth) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) ExpectJacobiansMatchAutodiff<3>(seed);
}

TEST(RgbdResidual, AnalyticJacobiansMatchAutodiffPixelOnly) {
  for (std::uint64_t seed = 21; seed <= 40; ++seed) ExpectJacobiansMatchAutodiff<2>(seed);
}

TEST(RgbdResidual, PointBehindCameraGivesFiniteResidual) {
  const PinholeModel model = Model();
  Measurement z;
  z.pixel = Eigen::Vector2d(320.0, 240.0);
  const double q[4] = {0.0, 0.0, 0.0, 1.0};
  const double t[3] = {0.0, 0.0, 0.0};
  const Eigen::Vector3d behind(0.5, 0.2, -2.0);
  const double e = SquaredWhitenedError(model, z, q, t, behind);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_GT(e, 1e6);  // rejected by any sensible χ² gate
}

}  // namespace
}  // namespace vantage::slam_internal
