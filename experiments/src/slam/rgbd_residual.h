#pragma once
// Internal: the whitened RGB-D observation residual of rgbd_slam.h, as Ceres autodiff
// functors for pose-only tracking (point constant) and for bundle adjustment (point free).
//
//   p^c = q_cw ⊗ p^w + t_cw,   r = [(π(p^c) - u)/σ_p, (p^c_z - d)/σ_z(d)]
//
// q_cw is stored in Eigen's coefficient order (x, y, z, w), matching
// ceres::EigenQuaternionManifold.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vantage::slam_internal {

// Predicted depths below this are clamped in the projection so that a grossly wrong pose
// (a point behind the camera) yields a huge, finite residual that the robust loss and the
// χ² gate reject, instead of a division by ~0. [m]
inline constexpr double kMinPredictedDepth = 1e-3;

struct PinholeModel {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double inv_pixel_sigma = 0.0;
};

struct Measurement {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth = 0.0;            // <= 0: no depth, the residual has 2 rows
  double inv_depth_sigma = 0.0;  // 1/σ_z(depth), used iff depth > 0
  // Extra whitening factor of all rows: 1 in bundle adjustment; in tracking it folds in the
  // (approximate) uncertainty of the fixed map point, see rgbd_slam.cpp.
  double weight = 1.0;
  bool has_depth() const { return depth > 0.0; }
};

// kRows = 2 (pixel only) or 3 (pixel + depth).
template <int kRows, typename T>
void WhitenedResidual(const PinholeModel& model, const Measurement& z,
                      const Eigen::Matrix<T, 3, 1>& p_c, T* residual) {
  static_assert(kRows == 2 || kRows == 3);
  T depth = p_c.z();
  if (depth < T(kMinPredictedDepth)) depth = T(kMinPredictedDepth);
  const T pixel_scale = T(model.inv_pixel_sigma * z.weight);
  residual[0] = (T(model.fx) * p_c.x() / depth + T(model.cx) - T(z.pixel.x())) * pixel_scale;
  residual[1] = (T(model.fy) * p_c.y() / depth + T(model.cy) - T(z.pixel.y())) * pixel_scale;
  if constexpr (kRows == 3) {
    residual[2] = (p_c.z() - T(z.depth)) * T(z.inv_depth_sigma * z.weight);
  }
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

// ‖r‖² at double precision (the χ² statistic of one observation).
inline double SquaredWhitenedError(const PinholeModel& model, const Measurement& z,
                                   const double* q_cw, const double* t_cw,
                                   const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = CameraFromWorld(q_cw, t_cw, p_w);
  double r[3] = {0.0, 0.0, 0.0};
  if (z.has_depth()) {
    WhitenedResidual<3>(model, z, p_c, r);
  } else {
    WhitenedResidual<2>(model, z, p_c, r);
  }
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

}  // namespace vantage::slam_internal
