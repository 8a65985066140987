#include "vantage/map/fisher.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace vantage {
namespace {

// δz is specified with z and δz in millimetres (Sec. V-B); we work in metres.
constexpr double kMillimetresPerMetre = 1000.0;
// Below this |z × up| the optical axis is (anti)parallel to the world vertical and the
// horizontal camera x axis is undefined; LookAtRotation then falls back to world x.
constexpr double kVerticalAxisTolerance = 1e-9;

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

const OptionSchema<FisherOptions>& FisherOptions::Schema() {
  using O = FisherOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "map.criterion", .doc = "Fisher criterion: trace (T-opt, the paper), logdet, mineig"},
               &O::criterion)
          .Add({.key = "map.block", .doc = "FIM block of the criterion: full (6x6, the paper) or position"},
               &O::block)
          .Add({.key = "map.fisher", .doc = "Fisher computation: the paper's or the release's"},
               &O::computation)
          .Add({.key = "map.model", .doc = "measurement model: bearing (Eq. 2-4) or rgbd (Sec. V-B)"},
               &O::model)
          .Add({.key = "map.bearing_sigma", .doc = "bearing noise σ on the unit sphere (1: Q = I)",
                .lo = 0.0, .lo_open = true},
               &O::bearing_sigma)
          .Add({.key = "map.pixel_variance", .unit = "px²", .doc = "rgbd: pixel noise variance δp²",
                .lo = 0.0, .lo_open = true},
               &O::pixel_variance)
          .Add({.key = "map.depth_noise_coeff", .unit = "1/mm",
                .doc = "rgbd: depth noise δz = coeff · z² (z in mm)", .lo = 0.0, .lo_open = true},
               &O::depth_noise_coeff)
          .Add({.key = "map.focal_length_px", .unit = "px", .doc = "rgbd: focal length of the model",
                .lo = 0.0, .lo_open = true},
               &O::focal_length_px)
          .Add({.key = "map.min_distance", .unit = "m",
                .doc = "points closer give no information (the 1/d² singularity)", .lo = 0.0,
                .lo_open = true},
               &O::min_distance)
          .Require({"map.fisher", "map.model"}, "the release's Fisher computations are bearing models",
                   [](const O& o) {
                     return o.computation == FisherComputation::kPaper ||
                            o.model == MeasurementModel::kBearing;
                   });
  return s;
}

Eigen::Matrix<double, 3, 6> BearingJacobian(const Eigen::Matrix3d& R_wc,
                                            const Eigen::Vector3d& t_wc,
                                            const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = R_wc.transpose() * (p_w - t_wc);
  const double d = p_c.norm();
  const Eigen::Vector3d g = p_c / d;
  const Eigen::Matrix3d tangent_projector = Eigen::Matrix3d::Identity() - g * g.transpose();
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -tangent_projector * R_wc.transpose() / d;
  J.rightCols<3>() = Hat(g);
  return J;
}

Eigen::Matrix<double, 2, 6> BearingTangentJacobian(const Eigen::Matrix3d& R_wc,
                                                   const Eigen::Vector3d& t_wc,
                                                   const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d g = (R_wc.transpose() * (p_w - t_wc)).normalized();
  // Seed the basis with the coordinate axis least aligned with g (well conditioned).
  Eigen::Index seed_axis = 0;
  g.cwiseAbs().minCoeff(&seed_axis);
  const Eigen::Vector3d seed = Eigen::Vector3d::Unit(seed_axis);
  const Eigen::Vector3d b1 = (seed - seed.dot(g) * g).normalized();
  const Eigen::Vector3d b2 = g.cross(b1);
  Eigen::Matrix<double, 3, 2> basis;
  basis << b1, b2;
  return basis.transpose() * BearingJacobian(R_wc, t_wc, p_w);
}

Matrix6d BearingFisherMatrix(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& t_wc,
                             const Eigen::Vector3d& p_w, double sigma) {
  const Eigen::Matrix<double, 3, 6> J = BearingJacobian(R_wc, t_wc, p_w);
  return J.transpose() * J / (sigma * sigma);
}

Eigen::Matrix<double, 3, 6> RgbdJacobian(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& t_wc,
                                         const Eigen::Vector3d& p_w, double focal_length_px) {
  const Eigen::Vector3d p_c = R_wc.transpose() * (p_w - t_wc);
  const double x = p_c.x(), y = p_c.y(), z = p_c.z();
  const double f = focal_length_px;
  Eigen::Matrix3d projection_jacobian;  // ∂(u, v, depth)/∂p^c
  projection_jacobian << f / z, 0.0, -f * x / (z * z), 0.0, f / z, -f * y / (z * z), 0.0, 0.0, 1.0;
  Eigen::Matrix<double, 3, 6> point_jacobian;  // ∂p^c/∂[t, φ]
  point_jacobian.leftCols<3>() = -R_wc.transpose();
  point_jacobian.rightCols<3>() = Hat(p_c);
  return projection_jacobian * point_jacobian;
}

double RgbdDepthStd(const FisherOptions& options, double depth_m) {
  const double depth_mm = depth_m * kMillimetresPerMetre;
  return options.depth_noise_coeff * depth_mm * depth_mm / kMillimetresPerMetre;
}

Matrix6d RgbdFisherMatrix(const FisherOptions& options, const Eigen::Matrix3d& R_wc,
                          const Eigen::Vector3d& t_wc, const Eigen::Vector3d& p_w) {
  const double depth = (R_wc.transpose() * (p_w - t_wc)).z();
  if (!(depth >= options.min_distance)) return Matrix6d::Zero();
  const double depth_std = RgbdDepthStd(options, depth);
  const Eigen::Vector3d inverse_noise(1.0 / options.pixel_variance, 1.0 / options.pixel_variance,
                                      1.0 / (depth_std * depth_std));
  const Eigen::Matrix<double, 3, 6> J = RgbdJacobian(R_wc, t_wc, p_w, options.focal_length_px);
  return J.transpose() * inverse_noise.asDiagonal() * J;
}

Matrix6d FisherMatrix(const FisherOptions& options, const Eigen::Matrix3d& R_wc,
                      const Eigen::Vector3d& t_wc, const Eigen::Vector3d& p_w) {
  if (options.model == MeasurementModel::kRgbd) {
    return RgbdFisherMatrix(options, R_wc, t_wc, p_w);
  }
  if (!((p_w - t_wc).norm() >= options.min_distance)) return Matrix6d::Zero();
  return BearingFisherMatrix(R_wc, t_wc, p_w, options.bearing_sigma);
}

int ObservationRank(MeasurementModel model) {
  return model == MeasurementModel::kRgbd ? 3 : 2;
}

double EvaluateFisherCriterion(const FisherOptions& options, const Matrix6d& fim) {
  const Eigen::Index n = options.block == FisherBlock::kFull ? 6 : 3;
  const Eigen::MatrixXd block = fim.topLeftCorner(n, n);
  if (options.criterion == FisherCriterion::kTrace) return std::max(0.0, block.trace());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(block, Eigen::EigenvaluesOnly);
  // Round-off can make structurally zero eigenvalues slightly negative; a PSD matrix has none.
  const Eigen::VectorXd eigenvalues = solver.eigenvalues().cwiseMax(0.0);  // ascending
  if (options.criterion == FisherCriterion::kLogDet) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) sum += std::log1p(eigenvalues[k]);
    return sum;
  }
  const Eigen::Index rank = std::min<Eigen::Index>(ObservationRank(options.model), n);
  return eigenvalues[n - rank];
}

Matrix6d ReleaseFisherMatrix(const FisherOptions& options, const Eigen::Vector3d& camera,
                             const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = p_w - camera;  // camera rotation = identity (:118)
  const double d = p_c.norm();
  if (!(d >= options.min_distance)) return Matrix6d::Zero();
  const Eigen::Matrix3d df = Eigen::Matrix3d::Identity() / d - p_c * p_c.transpose() / (d * d * d);
  Eigen::Matrix<double, 3, 6> jac;
  jac.leftCols<3>().setIdentity();
  Eigen::Matrix3d skew;  // [p_w]×, of the world point (Cal_Jacobi :41-49)
  skew << 0, -p_w.z(), p_w.y(), p_w.z(), 0, -p_w.x(), -p_w.y(), p_w.x(), 0;
  jac.rightCols<3>() = -skew;
  const Eigen::Matrix<double, 3, 6> J = df * jac;
  Matrix6d fim;
  if (options.computation == FisherComputation::kReleaseUncertainty) {
    constexpr double kPixelVariance = 0.01;   // Q_z(0,0), Q_z(1,1) (:157-158)
    constexpr double kDepthCoeff = 0.001425;  // δz = coeff·d² (:156)
    const double dz = kDepthCoeff * d * d;
    Eigen::Matrix3d q = Eigen::Matrix3d::Identity();
    q(0, 0) = q(1, 1) = kPixelVariance;
    q(2, 2) = dz;
    q(0, 2) = p_c.x() * (dz - kPixelVariance);
    q(1, 2) = p_c.y() * (dz - kPixelVariance);
    fim = J.transpose() * q.inverse() * J;
  } else {
    fim = J.transpose() * J;
  }
  return 0.5 * (fim + fim.transpose());
}

double FisherInformation(const FisherOptions& options, const Eigen::Vector3d& camera,
                         const Eigen::Vector3d& p_w) {
  const double d = (p_w - camera).norm();
  if (!(d >= options.min_distance)) return 0.0;
  if (options.computation != FisherComputation::kPaper) {
    return EvaluateFisherCriterion(options, ReleaseFisherMatrix(options, camera, p_w));
  }
  if (options.model == MeasurementModel::kRgbd) {
    const Matrix6d fim = RgbdFisherMatrix(options, LookAtRotation(camera, p_w), camera, p_w);
    return EvaluateFisherCriterion(options, fim);
  }
  // Bearing model: closed-form spectrum (header comment), two equal non-zero eigenvalues.
  const double inverse_variance = 1.0 / (options.bearing_sigma * options.bearing_sigma);
  const double inverse_d2 = 1.0 / (d * d);
  const double eigenvalue = options.block == FisherBlock::kFull
                                ? (1.0 + inverse_d2) * inverse_variance
                                : inverse_d2 * inverse_variance;
  switch (options.criterion) {
    case FisherCriterion::kTrace:
      return 2.0 * eigenvalue;
    case FisherCriterion::kLogDet:
      return 2.0 * std::log1p(eigenvalue);
    case FisherCriterion::kMinEigenvalue:
      return eigenvalue;
  }
  return 0.0;  // unreachable: all enumerators handled above
}

Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& camera, const Eigen::Vector3d& target) {
  const Eigen::Vector3d direction = target - camera;
  const double norm = direction.norm();
  if (!(norm > 0.0)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = direction / norm;
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < kVerticalAxisTolerance) {
    x = Eigen::Vector3d::UnitX() - z.x() * z;
  }
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  return R;
}

}  // namespace vantage
