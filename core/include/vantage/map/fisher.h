#pragma once
// Fisher information of one observed point for the camera pose (paper Eq. 2-5).
//
// Pose perturbation (used by every Jacobian here): ξ = [δt, δφ] acts on the camera pose
// (R_wc, t_wc) as t_wc ← t_wc + δt (world frame) and R_wc ← R_wc · exp(δφ^) (right
// perturbation). The SE(3) right perturbation T·exp(δξ^) differs only by t ← t + R δρ, i.e.
// J_se3 = J · diag(R, I); its FIM diag(Rᵀ, I)·FIM·diag(R, I) is an orthogonal similarity of
// ours, so every criterion below (trace, log det, eigenvalues) is the same for both.
//
// Measurement models:
//  * Bearing (default, the paper's): g(ξ, p) = p^c/‖p^c‖ with p^c = R^T (p^w − t). Its 3×6
//    Jacobian w.r.t. the pose ξ = [t, φ] (right perturbation R·exp(φ^)) is
//        ∂g/∂t = −(I − g gᵀ) Rᵀ / d,     ∂g/∂φ = [g]×,       d = ‖p^c‖,
//    and with isotropic noise Q = σ² I the FIM J^T Q^{-1} J has trace (2/d² + 2)/σ² — it
//    depends only on the distance: rotation invariance (Zhang & Scaramuzza 2019), so the
//    scalar information needs only the camera position. The 2×6 form uses an orthonormal
//    basis of the tangent plane at g instead and gives the same FIM.
//    Spectrum (closed form, used by FisherInformation): the FIM has rank 2; its two non-zero
//    eigenvalues are both (1 + 1/d²)/σ² (full 6×6) and both 1/(σ² d²) (3×3 position block).
//  * RGB-D (option): z = (u, v, depth) of a pinhole camera (focal length f [px], principal
//    point at the image centre) looking at the point, with Q* = diag(δp², δp², δz²) (Sec. V-B):
//    δp² = 0.25 px² and δz = 1.425e-6·z² with z and δz in millimetres (Proença & Gao 2018,
//    the Kinect depth model of Khoshelham & Elberink; equivalently δz[m] = 1.425e-3·z[m]²).
//    We read the paper's "(mm²)" as the unit of z². Internally depth is in metres, so the
//    FIM has units px⁻²·(…) mixed with m⁻² exactly as J's rows are (px, px, m) per (m, rad).
//    A single RGB-D observation's FIM has rank 3 (its position block is full rank).
//
// Criteria of the 6×6 FIM (FisherBlock::kFull) or of its 3×3 position block (kPosition):
//  * T-opt: trace (the paper's default, Eq. 5).
//  * D-opt: log det(I + F). A single point's FIM is rank-deficient (rank 2 for the bearing
//    model), so log det F = −∞ for every camera; log det(I + F) = Σ_k log(1 + λ_k) is the
//    D-criterion with a unit prior information, finite, ≥ 0 and increasing in every eigenvalue.
//  * E-opt: the smallest *structurally non-zero* eigenvalue, i.e. the r-th largest eigenvalue
//    with r = min(ObservationRank(model), block size) (2 for the bearing model, 3 for RGB-D).
//    The plain λ_min of a single observation's FIM is identically 0 and would carry no
//    information; the r-th largest is the weakest direction among the observable ones.
// All criteria are ≥ 0, so the product of Eq. 9 keeps its meaning; they are never NaN.
//
// Computation (FisherComputation, config `map.fisher`): kPaper is everything above. The
// authors' release (github HITSZ-NRSL/IGLOV, src/view_path_planner/view_planning/src/
// infomation_cal.cpp) computes, for a camera at t with its rotation set to identity
// (Get_Twc_Infomation, :118), J = ∂(p_c/‖p_c‖)/∂p_c · [I, −[p_w]×] with p_c = p_w − t and the
// skew matrix of the WORLD point p_w (Cal_Jacobi, :23-56), so the rotational part of the
// trace grows with the distance of p_w from the world origin:
//  * kRelease: FIM = JᵀJ (Cal_Cell_Info, :136-147 — the one the release's planner gain uses,
//    Get_Point_Infogain :339-363);
//  * kReleaseUncertainty: FIM = Jᵀ Q_z⁻¹ J (Cal_Cell_Info_wUncertainty, :149-171, used by the
//    release's map export :660) with Q_z = I except Q(0,0) = Q(1,1) = 0.01 (the "pixel"
//    variance), Q(2,2) = δz = 0.001425·d², Q(0,2) = Δx·(δz − 0.01), Q(1,2) = Δy·(δz − 0.01)
//    (Δ = p_w − t; Q_z is not symmetric, as in the release).
// Both are symmetrised, ½(F + Fᵀ) (the trace is unchanged), before the criterion, and the
// trace is clamped at 0 like the others (Q_z⁻¹ need not be positive definite).
//
// Usage:
//   vantage::FisherOptions fo;                    // bearing model, trace, full FIM, σ = 1
//   double info = vantage::FisherInformation(fo, camera_position, voxel_centre);

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "vantage/common/enum_names.h"
#include "vantage/common/options.h"

namespace vantage {

enum class FisherCriterion { kTrace, kLogDet, kMinEigenvalue };
enum class FisherBlock { kFull, kPosition };  // 6×6 FIM or its translation 3×3 block
enum class MeasurementModel { kBearing, kRgbd };
enum class FisherComputation { kPaper, kRelease, kReleaseUncertainty };

struct FisherOptions {
  MeasurementModel model = MeasurementModel::kBearing;
  FisherComputation computation = FisherComputation::kPaper;  // see the header comment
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
  // The keys map.criterion, map.block, map.fisher and the noise model's map.*; IsValid
  // checks the same declarations.
  static const OptionSchema<FisherOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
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

// ---- Additional building blocks (tests, ablations) ------------------------------------

// 2×6 tangent-plane bearing Jacobian Bᵀ·∂g/∂ξ, B = 3×2 orthonormal basis of the plane ⊥ g.
// With noise σ² I₂ on the tangent plane it gives the same FIM as the 3×6 form.
Eigen::Matrix<double, 2, 6> BearingTangentJacobian(const Eigen::Matrix3d& R_wc,
                                                   const Eigen::Vector3d& t_wc,
                                                   const Eigen::Vector3d& p_w);

// 3×6 Jacobian of z = (f x/z, f y/z, z) (p^c = (x, y, z), pixels relative to the principal
// point, depth in metres) w.r.t. [t, φ]. Requires the point in front of the camera (z > 0).
Eigen::Matrix<double, 3, 6> RgbdJacobian(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& t_wc,
                                         const Eigen::Vector3d& p_w, double focal_length_px);
// RGB-D depth noise std δz [m] at depth z [m] (Sec. V-B, see the header comment).
double RgbdDepthStd(const FisherOptions& options, double depth_m);
// FIM Jᵀ Q*⁻¹ J of the RGB-D model; zero if the point's depth is below min_distance.
Matrix6d RgbdFisherMatrix(const FisherOptions& options, const Eigen::Matrix3d& R_wc,
                          const Eigen::Vector3d& t_wc, const Eigen::Vector3d& p_w);
// FIM of the options' measurement model (bearing: σ = options.bearing_sigma); zero if the
// point is closer than min_distance.
Matrix6d FisherMatrix(const FisherOptions& options, const Eigen::Matrix3d& R_wc,
                      const Eigen::Vector3d& t_wc, const Eigen::Vector3d& p_w);

// The release's FIM (kRelease or kReleaseUncertainty, header comment), symmetrised; zero if
// the point is closer than min_distance.
Matrix6d ReleaseFisherMatrix(const FisherOptions& options, const Eigen::Vector3d& camera,
                             const Eigen::Vector3d& p_w);

// Rank of one observation's FIM: 2 (bearing), 3 (RGB-D).
int ObservationRank(MeasurementModel model);
// The options' criterion (on the options' block) of a single observation's FIM, as defined in
// the header comment. Symmetric PSD input expected; the result is ≥ 0 and finite for finite
// input.
double EvaluateFisherCriterion(const FisherOptions& options, const Matrix6d& fim);

// Rotation R_wc of a camera at `camera` whose optical axis (camera z) points at `target`
// (camera x horizontal when possible). Both criteria of both models are invariant to the roll
// about the optical axis, so the choice of x does not matter. Identity if target == camera.
Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& camera, const Eigen::Vector3d& target);

// Name tables (vantage/common/enum_names.h: Name, Parse, NameList): the names configs, `--set`
// and `vantage map` take.
constexpr std::array<EnumName<FisherCriterion>, 3> EnumNames(FisherCriterion) {
  return {{{FisherCriterion::kTrace, "trace"},
           {FisherCriterion::kLogDet, "logdet"},
           {FisherCriterion::kMinEigenvalue, "mineig"}}};
}
constexpr std::array<EnumName<FisherBlock>, 2> EnumNames(FisherBlock) {
  return {{{FisherBlock::kFull, "full"}, {FisherBlock::kPosition, "position"}}};
}
constexpr std::array<EnumName<MeasurementModel>, 2> EnumNames(MeasurementModel) {
  return {{{MeasurementModel::kBearing, "bearing"}, {MeasurementModel::kRgbd, "rgbd"}}};
}
constexpr std::array<EnumName<FisherComputation>, 3> EnumNames(FisherComputation) {
  return {{{FisherComputation::kPaper, "paper"},
           {FisherComputation::kRelease, "release"},
           {FisherComputation::kReleaseUncertainty, "release_uncertainty"}}};
}

}  // namespace vantage
