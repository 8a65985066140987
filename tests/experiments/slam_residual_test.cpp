// The analytic RGB-D residual Jacobians (u, v and the virtual right coordinate u_R) against
// Ceres autodiff of an independent templated implementation of the same residual
// (rgbd_residual.h) and against central finite differences, and the residual against a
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
  m.bf = 0.075 * m.fx;  // virtual baseline 7.5 cm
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
    const double depth = p_c.z() + 0.05 * unit(rng);
    z.has_right = true;
    z.u_right = z.pixel.x() - model.bf / depth;
  }
  z.inv_sigma = 1.0 / std::pow(1.2, static_cast<int>(seed % 8));  // octave seed % 8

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
  EXPECT_NEAR(r_a[0], (u - z.pixel.x()) * z.inv_sigma, 1e-9);
  EXPECT_NEAR(r_a[1], (v - z.pixel.y()) * z.inv_sigma, 1e-9);
  if constexpr (kRows == 3) {
    EXPECT_NEAR(r_a[2], (u - model.bf / p_c.z() - z.u_right) * z.inv_sigma, 1e-9);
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

// Central differences of the analytic residual in the translation and the point (both
// Euclidean, so no manifold is involved): checks every row, the u_R row in particular.
TEST(RgbdResidual, AnalyticJacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(77);
  std::normal_distribution<double> unit(0.0, 1.0);
  const PinholeModel model = Model();
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Quaterniond q(unit(rng), unit(rng), unit(rng), unit(rng));
    q.normalize();
    const double q_data[4] = {q.x(), q.y(), q.z(), q.w()};
    double t_data[3] = {unit(rng), unit(rng), unit(rng)};
    const Eigen::Vector3d p_c(unit(rng), unit(rng), 1.0 + 3.0 * std::abs(unit(rng)));
    const Eigen::Vector3d t(t_data[0], t_data[1], t_data[2]);
    Eigen::Vector3d p_w = q.conjugate() * (p_c - t);
    Measurement z;
    z.pixel = Eigen::Vector2d(320.0 + 30.0 * unit(rng), 240.0 + 30.0 * unit(rng));
    z.has_right = true;
    z.u_right = z.pixel.x() - model.bf / (p_c.z() + 0.1 * unit(rng));
    z.inv_sigma = 1.0 / std::pow(1.2, trial % 8);
    double r[3], jq[12], jt[9], jp[9];
    EvaluateRgbd<3>(model, z, q_data, t_data, p_w, r, jq, jt, jp);
    constexpr double kH = 1e-6;
    for (int c = 0; c < 3; ++c) {
      double rp[3], rm[3];
      double tp[3] = {t_data[0], t_data[1], t_data[2]}, tm[3] = {t_data[0], t_data[1], t_data[2]};
      tp[c] += kH;
      tm[c] -= kH;
      EvaluateRgbd<3>(model, z, q_data, tp, p_w, rp, nullptr, nullptr, nullptr);
      EvaluateRgbd<3>(model, z, q_data, tm, p_w, rm, nullptr, nullptr, nullptr);
      for (int row = 0; row < 3; ++row) {
        const double numeric = (rp[row] - rm[row]) / (2.0 * kH);
        EXPECT_NEAR(jt[row * 3 + c], numeric, 1e-5 * (1.0 + std::abs(numeric))) << "t row " << row;
      }
      Eigen::Vector3d pp = p_w, pm = p_w;
      pp[c] += kH;
      pm[c] -= kH;
      EvaluateRgbd<3>(model, z, q_data, t_data, pp, rp, nullptr, nullptr, nullptr);
      EvaluateRgbd<3>(model, z, q_data, t_data, pm, rm, nullptr, nullptr, nullptr);
      for (int row = 0; row < 3; ++row) {
        const double numeric = (rp[row] - rm[row]) / (2.0 * kH);
        EXPECT_NEAR(jp[row * 3 + c], numeric, 1e-5 * (1.0 + std::abs(numeric))) << "p row " << row;
      }
    }
    // The u_R row differs from the u row exactly by ∂(−bf/z)/∂p^c_z = bf/z² (in p^c).
    const Eigen::Matrix3d rotation = q.toRotationMatrix();
    for (int c = 0; c < 3; ++c) {
      const double expected = (jp[0 * 3 + c] + model.bf / (p_c.z() * p_c.z()) * z.inv_sigma * rotation(2, c));
      EXPECT_NEAR(jp[2 * 3 + c], expected, 1e-9 * (1.0 + std::abs(expected)));
    }
  }
}

// The pose-only optimiser's Jacobian in the left perturbation T ← (Exp(ω), v)·T against
// central differences of the residual under that very perturbation, all three rows.
TEST(RgbdResidual, PoseJacobianMatchesFiniteDifferencesOfTheLeftPerturbation) {
  std::mt19937_64 rng(91);
  std::normal_distribution<double> unit(0.0, 1.0);
  const PinholeModel model = Model();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d p_c(unit(rng), unit(rng), 1.0 + 3.0 * std::abs(unit(rng)));
    Measurement z;
    z.pixel = Eigen::Vector2d(320.0 + 30.0 * unit(rng), 240.0 + 30.0 * unit(rng));
    z.has_right = true;
    z.u_right = z.pixel.x() - model.bf / (p_c.z() + 0.1 * unit(rng));
    z.inv_sigma = 1.0 / std::pow(1.2, trial % 8);
    double r[3];
    Eigen::Matrix<double, 3, 6> j;
    ResidualAndPoseJacobian<3>(model, z, p_c, r, &j);
    constexpr double kH = 1e-6;
    for (int c = 0; c < 6; ++c) {
      auto perturbed = [&](double h) {
        Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
        delta[c] = h;
        Eigen::Isometry3d update = Eigen::Isometry3d::Identity();
        if (c < 3) update.linear() = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(c)).toRotationMatrix();
        update.translation() = delta.tail<3>();
        Eigen::Vector3d out;
        ResidualAndCameraJacobian<3>(model, z, update * p_c, out.data(), nullptr);
        return out;
      };
      const Eigen::Vector3d numeric = (perturbed(kH) - perturbed(-kH)) / (2.0 * kH);
      for (int row = 0; row < 3; ++row) {
        EXPECT_NEAR(j(row, c), numeric[row], 1e-5 * (1.0 + std::abs(numeric[row]))) << "row " << row << " col " << c;
      }
    }
  }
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
