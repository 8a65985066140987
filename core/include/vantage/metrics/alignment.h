#pragma once
// Trajectory alignment (evo.core.geometry.umeyama_alignment, PosePath3D.align / align_origin).
//
// Umeyama (PAMI 1991): given associated positions x_i (estimate) and y_i (reference),
// i = 1..n, find (R, t, c) minimising Σ ‖y_i − (c R x_i + t)‖²:
//     μ_x, μ_y = means,  σ_x² = (1/n) Σ ‖x_i − μ_x‖²,  Σ_xy = (1/n) Σ (y_i − μ_y)(x_i − μ_x)ᵀ
//     Σ_xy = U D Vᵀ (SVD),  S = diag(1, 1, det(U)·det(V) < 0 ? −1 : 1)
//     R = U S Vᵀ,  c = tr(D S) / σ_x² (1 without scale correction),  t = μ_y − c R μ_x.
// Fewer than 2 singular values > ε (collinear or coincident points) is a kNumericalFailure,
// as evo's "Degenerate covariance rank".
//
// Applying a Sim(3) (R, t, c) to an estimate pose [R_i | p_i] gives [R R_i | c R p_i + t]:
// positions are scaled, orientations only rotated (evo: scale(s) then transform(se3(R, t))).
//
// Modes (evo_ape / evo_rpe flags):
//   kSe3       -a      Umeyama without scale
//   kSim3      -a -s   Umeyama with scale
//   kScaleOnly -s      only the Umeyama scale c is applied (R, t of the fit are discarded)
//   align_origin       T ← T_ref,0 · T_est,0⁻¹ · T for every estimate pose (after kScaleOnly if
//                      both are given; not combinable with kSe3 / kSim3: current evo raises
//                      "align and align_origin can't be used simultaneously")
// n_to_align > 0 fits on the first n associated poses only (all when n ≥ size, as Python
// slicing does); the result is applied to every pose.
//
//   AlignmentOptions opt;
//   opt.type = AlignmentType::kSe3;
//   StatusOr<Sim3> applied = AlignTrajectory(assoc.ref, opt, &assoc.est);

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {

// x ↦ scale · rotation · x + translation.
struct Sim3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  // [scale·R | t; 0 0 0 1], evo's lie.sim3(r, t, s).
  Eigen::Matrix4d ToMatrix() const;
  // (a * b)(x) = a(b(x)).
  friend Sim3 operator*(const Sim3& a, const Sim3& b);
  // Applies the transform to a pose: [R R_i | c R p_i + t].
  Eigen::Isometry3d Apply(const Eigen::Isometry3d& pose) const;
};

// Umeyama fit of target ≈ c R source + t on corresponding columns (both 3×n, n ≥ 1).
StatusOr<Sim3> UmeyamaAlignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                bool with_scale);

enum class AlignmentType { kNone, kSe3, kSim3, kScaleOnly };

// "none", "se3", "sim3", "scale".
constexpr std::array<EnumName<AlignmentType>, 4> EnumNames(AlignmentType) {
  return {{{AlignmentType::kNone, "none"},
           {AlignmentType::kSe3, "se3"},
           {AlignmentType::kSim3, "sim3"},
           {AlignmentType::kScaleOnly, "scale"}}};
}

struct AlignmentOptions {
  AlignmentType type = AlignmentType::kNone;
  // Also move the estimate's first pose onto the reference's first pose (evo --align_origin).
  bool align_origin = false;
  // Number of leading poses used for the Umeyama fit; -1 (evo's default) means all.
  int n_to_align = -1;

  // n_to_align is -1 or ≥ 1 (evo needs at least one point; we need ≥ 3 non-collinear for a
  // non-degenerate fit, which is checked at fit time); align_origin not with kSe3 / kSim3.
  bool IsValid(std::string* error) const;
};

// Aligns *est (associated to ref pose by pose, same size) in place and returns the Sim(3) that
// was applied to every pose (identity for kNone without origin alignment). Unlike evo, whose
// reported transform for scale-only is the discarded Umeyama (R, t) with c, the returned value
// is always exactly what was applied.
StatusOr<Sim3> AlignTrajectory(const StampedTrajectory& ref, const AlignmentOptions& options,
                               StampedTrajectory* est);

}  // namespace vantage
