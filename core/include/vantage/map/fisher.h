#pragma once
// Fisher information of one observed point for the camera pose (paper Eq. 2-5).
//
// Measurement models:
//  * Bearing (default, the paper's): g(ξ, p) = p^c/‖p^c‖ with p^c = R^T (p^w − t). Its 3×6
//    Jacobian w.r.t. the pose ξ = [t, φ] (right perturbation R·exp(φ^)) is
//        ∂g/∂t = −(I − g gᵀ) Rᵀ / d,     ∂g/∂φ = [g]×,       d = ‖p^c‖,
//    and with isotropic noise Q = σ² I the FIM J^T Q^{-1} J has trace (2/d² + 2)/σ² — it
//    depends only on the distance: rotation invariance (Zhang & Scaramuzza 2019), so the
//    scalar information needs only the camera position. The 2×6 form uses an orthonormal
//    basis of the tangent plane at g instead and gives the same FIM.
//  * RGB-D (option): z = (u, v, depth) of a pinhole camera looking at the point, with
//    Q* = diag(δp², δp², δz²), δp² = 0.25 px², δz = 1.425e-6·z² (z and δz in mm) (Sec. V-B).
//
// Criteria of the 6×6 FIM (or of its 3×3 position block): T-opt (trace, the paper's default),
// D-opt (log det), E-opt (min eigenvalue).

#include <Eigen/Core>
#include <string>

namespace vantage {

enum class FisherCriterion { kTrace, kLogDet, kMinEigenvalue };
enum class FisherBlock { kFull, kPosition };  // 6×6 FIM or its translation 3×3 block
enum class MeasurementModel { kBearing, kRgbd };

struct FisherOptions {
  MeasurementModel model = MeasurementModel::kBearing;
  FisherCriterion criterion = FisherCriterion::kTrace;
  FisherBlock block = FisherBlock::kFull;
  // Isotropic bearing noise std σ (unit-free, on the unit sphere). 1.0 makes Q = I as in the
  // paper's main simulations; only ratios matter for planning with the trace criterion.
  double bearing_sigma = 1.0;
  // RGB-D model (Sec. V-B).
  double pixel_variance = 0.25;         // δp² [px²]
  double depth_noise_coeff = 1.425e-6;  // δz = coeff · z² with z in mm
  double focal_length_px = 466.0;       // 640 px over a 69° horizontal FOV
  // Points closer than this give no information (avoids the 1/d² singularity) [m].
  double min_distance = 0.05;
  bool IsValid(std::string* error) const;
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Full FIM of one point p_w seen by a camera at (R_wc, t_wc) under the bearing model.
Matrix6d BearingFisherMatrix(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& t_wc,
                             const Eigen::Vector3d& p_w, double sigma);
// 3×6 bearing Jacobian ∂g/∂[t, φ] (right perturbation), exposed for tests.
Eigen::Matrix<double, 3, 6> BearingJacobian(const Eigen::Matrix3d& R_wc,
                                            const Eigen::Vector3d& t_wc,
                                            const Eigen::Vector3d& p_w);
// Scalar information I^F(χ, p) of the options' model and criterion for a camera at `camera`
// (for the RGB-D model the camera looks straight at p). 0 if the point is closer than
// min_distance.
double FisherInformation(const FisherOptions& options, const Eigen::Vector3d& camera,
                         const Eigen::Vector3d& p_w);

}  // namespace vantage
