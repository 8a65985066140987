#pragma once
// Internal: the RGB-D observation residual of rgbd_slam.h in ORB-SLAM2's stereo form
// (g2o::EdgeStereoSE3ProjectXYZ / EdgeStereoSE3ProjectXYZOnlyPose, used for RGB-D by
// Optimizer::PoseOptimization and Optimizer::LocalBundleAdjustment):
//
//   p^c = q_cw ⊗ p^w + t_cw,
//   r   = [ f_x x/z + c_x − u,  f_y y/z + c_y − v,  f_x x/z + c_x − bf/z − u_R ] / σ,
//
// u_R = u − bf/d the virtual right coordinate of a feature with depth d (Frame::
// ComputeStereoFromRGBD), σ = scale_factor^octave px the nominal per-level deviation
// (information I/σ² = Frame::mvInvLevelSigma2). Without depth the third row is dropped
// (ORB-SLAM2's monocular edge). Analytic Ceres costs (TrackingCost: pose only; BundleCost:
// pose and point) are used by the estimator; the templated functors (TrackingResidual,
// BundleResidual) are an independent reference for the tests. q_cw is in Eigen order
// (x, y, z, w), matching ceres::EigenQuaternionManifold.

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vantage::slam_internal {

// Predicted depths below this are clamped so that a grossly wrong pose (a point behind the
// camera) yields a huge, finite residual that the robust loss and χ² gate reject. [m]
inline constexpr double kMinPredictedDepth = 1e-3;

struct PinholeModel {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double bf = 0.0;  // virtual baseline × fx [m·px] (Frame::mbf)
};

struct Measurement {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double u_right = 0.0;     // u − bf/d; used iff has_right
  bool has_right = false;   // the feature had a valid depth
  double inv_sigma = 1.0;   // 1/σ of the feature's pyramid level [1/px]
  int rows() const { return has_right ? 3 : 2; }
};

// kRows = 2 (no depth) or 3 (with the virtual right coordinate).
template <int kRows, typename T>
void WhitenedResidual(const PinholeModel& model, const Measurement& z,
                      const Eigen::Matrix<T, 3, 1>& p_c, T* residual) {
  static_assert(kRows == 2 || kRows == 3);
  T depth = p_c.z();
  if (depth < T(kMinPredictedDepth)) depth = T(kMinPredictedDepth);
  const T s = T(z.inv_sigma);
  const T u = T(model.fx) * p_c.x() / depth + T(model.cx);
  residual[0] = (u - T(z.pixel.x())) * s;
  residual[1] = (T(model.fy) * p_c.y() / depth + T(model.cy) - T(z.pixel.y())) * s;
  if constexpr (kRows == 3) residual[2] = (u - T(model.bf) / depth - T(z.u_right)) * s;
}

template <typename T>
Eigen::Matrix<T, 3, 1> CameraFromWorld(const T* q_cw, const T* t_cw,
                                       const Eigen::Matrix<T, 3, 1>& p_w) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(q_cw);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_cw);
  return q * p_w + t;
}

// Pose-only residual: parameters (q_cw[4], t_cw[3]); the map point is a constant.
template <int kRows>
struct TrackingResidual {
  TrackingResidual(const PinholeModel& m, const Measurement& z, const Eigen::Vector3d& p)
      : model(m), measurement(z), p_w(p) {}
  template <typename T>
  bool operator()(const T* q_cw, const T* t_cw, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_c = CameraFromWorld(q_cw, t_cw, p_w.cast<T>().eval());
    WhitenedResidual<kRows>(model, measurement, p_c, residual);
    return true;
  }
  PinholeModel model;
  Measurement measurement;
  Eigen::Vector3d p_w;
};

// Bundle-adjustment residual: parameters (q_cw[4], t_cw[3], p_w[3]).
template <int kRows>
struct BundleResidual {
  BundleResidual(const PinholeModel& m, const Measurement& z) : model(m), measurement(z) {}
  template <typename T>
  bool operator()(const T* q_cw, const T* t_cw, const T* point, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_w(point);
    const Eigen::Matrix<T, 3, 1> p_c = CameraFromWorld(q_cw, t_cw, Eigen::Matrix<T, 3, 1>(p_w));
    WhitenedResidual<kRows>(model, measurement, p_c, residual);
    return true;
  }
  PinholeModel model;
  Measurement measurement;
};

// ‖r‖² (the χ² statistic of one observation, ORB-SLAM2's edge chi2()).
inline double SquaredWhitenedError(const PinholeModel& model, const Measurement& z,
                                   const double* q_cw, const double* t_cw,
                                   const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = CameraFromWorld(q_cw, t_cw, p_w);
  double r[3] = {0.0, 0.0, 0.0};
  if (z.has_right) {
    WhitenedResidual<3>(model, z, p_c, r);
  } else {
    WhitenedResidual<2>(model, z, p_c, r);
  }
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

// Predicted depth of the point (ORB-SLAM2's isDepthPositive test in local BA).
inline double PredictedDepth(const double* q_cw, const double* t_cw, const Eigen::Vector3d& p_w) {
  return CameraFromWorld(q_cw, t_cw, p_w).z();
}

// Whitened residual at the camera-frame point p^c and its Jacobian ∂r/∂p^c (kRows × 3).
template <int kRows>
void ResidualAndCameraJacobian(const PinholeModel& model, const Measurement& z,
                               const Eigen::Vector3d& p_c, double* residual,
                               Eigen::Matrix<double, kRows, 3>* d_residual) {
  const bool clamped = p_c.z() < kMinPredictedDepth;
  const double depth = clamped ? kMinPredictedDepth : p_c.z();
  const double inv_depth = 1.0 / depth;
  const double s = z.inv_sigma;
  const double u = model.fx * p_c.x() * inv_depth + model.cx;
  residual[0] = (u - z.pixel.x()) * s;
  residual[1] = (model.fy * p_c.y() * inv_depth + model.cy - z.pixel.y()) * s;
  if constexpr (kRows == 3) residual[2] = (u - model.bf * inv_depth - z.u_right) * s;
  if (d_residual == nullptr) return;
  Eigen::Matrix<double, kRows, 3>& d = *d_residual;
  d.setZero();
  d(0, 0) = model.fx * inv_depth * s;
  d(1, 1) = model.fy * inv_depth * s;
  if (!clamped) {
    d(0, 2) = -model.fx * p_c.x() * inv_depth * inv_depth * s;
    d(1, 2) = -model.fy * p_c.y() * inv_depth * inv_depth * s;
  }
  if constexpr (kRows == 3) {
    // u_R(p^c) = f_x x/z + c_x − bf/z: ∂/∂x = f_x/z, ∂/∂z = (−f_x x + bf)/z².
    d(2, 0) = d(0, 0);
    if (!clamped) d(2, 2) = (-model.fx * p_c.x() + model.bf) * inv_depth * inv_depth * s;
  }
}

// Residual and its Jacobian in a left perturbation of the pose, T_cw ← Exp(δ)·T_cw with
// δ = (ω, v): ∂p^c/∂δ = [−[p^c]×, I] (used by the pose-only optimiser).
template <int kRows>
void ResidualAndPoseJacobian(const PinholeModel& model, const Measurement& z,
                             const Eigen::Vector3d& p_c, double* residual,
                             Eigen::Matrix<double, kRows, 6>* jacobian) {
  Eigen::Matrix<double, kRows, 3> d;
  ResidualAndCameraJacobian<kRows>(model, z, p_c, residual, &d);
  Eigen::Matrix3d p_hat;
  p_hat << 0.0, -p_c.z(), p_c.y(), p_c.z(), 0.0, -p_c.x(), -p_c.y(), p_c.x(), 0.0;
  jacobian->template leftCols<3>() = -d * p_hat;
  jacobian->template rightCols<3>() = d;
}

// Analytic residual and Jacobians (row-major, Ceres layout); null Jacobians are skipped.
template <int kRows>
void EvaluateRgbd(const PinholeModel& model, const Measurement& z, const double* q_cw,
                  const double* t_cw, const Eigen::Vector3d& p_w, double* residual,
                  double* jacobian_q, double* jacobian_t, double* jacobian_p) {
  const Eigen::Vector3d v(q_cw[0], q_cw[1], q_cw[2]);
  const double w = q_cw[3];
  const Eigen::Vector3d v_cross_p = v.cross(p_w);
  const Eigen::Vector3d p_c = p_w + 2.0 * w * v_cross_p + 2.0 * v.cross(v_cross_p) +
                              Eigen::Map<const Eigen::Vector3d>(t_cw);
  if (jacobian_q == nullptr && jacobian_t == nullptr && jacobian_p == nullptr) {
    ResidualAndCameraJacobian<kRows>(model, z, p_c, residual, nullptr);
    return;
  }
  Eigen::Matrix<double, kRows, 3> d_residual;  // ∂r/∂p^c
  ResidualAndCameraJacobian<kRows>(model, z, p_c, residual, &d_residual);

  using RowMajor3 = Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>;
  using RowMajor4 = Eigen::Matrix<double, kRows, 4, Eigen::RowMajor>;
  if (jacobian_t != nullptr) Eigen::Map<RowMajor3>{jacobian_t} = d_residual;
  if (jacobian_q != nullptr) {
    // ∂p^c/∂v = 2(−w[p]× + (v·p)I + v pᵀ − 2 p vᵀ),  ∂p^c/∂w = 2 v×p.
    Eigen::Matrix3d p_hat;
    p_hat << 0.0, -p_w.z(), p_w.y(), p_w.z(), 0.0, -p_w.x(), -p_w.y(), p_w.x(), 0.0;
    Eigen::Matrix<double, 3, 4> d_point;
    d_point.leftCols<3>() = 2.0 * (-w * p_hat + v.dot(p_w) * Eigen::Matrix3d::Identity() +
                                   v * p_w.transpose() - 2.0 * p_w * v.transpose());
    d_point.col(3) = 2.0 * v_cross_p;
    Eigen::Map<RowMajor4>{jacobian_q} = d_residual * d_point;
  }
  if (jacobian_p != nullptr) {
    // ∂p^c/∂p^w = I + 2w[v]× + 2[v]×[v]× (the rotation matrix for a unit quaternion).
    Eigen::Matrix3d v_hat;
    v_hat << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    const Eigen::Matrix3d rotation =
        Eigen::Matrix3d::Identity() + 2.0 * w * v_hat + 2.0 * v_hat * v_hat;
    Eigen::Map<RowMajor3>{jacobian_p} = d_residual * rotation;
  }
}

template <int kRows>
class TrackingCost final : public ceres::SizedCostFunction<kRows, 4, 3> {
 public:
  TrackingCost(const PinholeModel& model, const Measurement& z, const Eigen::Vector3d& p_w)
      : model_(model), measurement_(z), p_w_(p_w) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    EvaluateRgbd<kRows>(model_, measurement_, parameters[0], parameters[1], p_w_, residuals,
                        jacobians != nullptr ? jacobians[0] : nullptr,
                        jacobians != nullptr ? jacobians[1] : nullptr, nullptr);
    return true;
  }

 private:
  PinholeModel model_;
  Measurement measurement_;
  Eigen::Vector3d p_w_;
};

template <int kRows>
class BundleCost final : public ceres::SizedCostFunction<kRows, 4, 3, 3> {
 public:
  BundleCost(const PinholeModel& model, const Measurement& z) : model_(model), measurement_(z) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    EvaluateRgbd<kRows>(model_, measurement_, parameters[0], parameters[1],
                        Eigen::Map<const Eigen::Vector3d>(parameters[2]), residuals,
                        jacobians != nullptr ? jacobians[0] : nullptr,
                        jacobians != nullptr ? jacobians[1] : nullptr,
                        jacobians != nullptr ? jacobians[2] : nullptr);
    return true;
  }

 private:
  PinholeModel model_;
  Measurement measurement_;
};

}  // namespace vantage::slam_internal
