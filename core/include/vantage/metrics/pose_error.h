#pragma once
// Absolute and relative pose errors with evo's definitions (evo.core.metrics APE / RPE).
//
// APE, for associated poses P_ref,i and P_est,i (after alignment):
//     E_i = P_ref,i⁻¹ · P_est,i
//   translation part      e_i = ‖p_est,i − p_ref,i‖                         (m)
//   rotation part         e_i = ‖rot(E_i) − I₃‖_F                           (unit-less)
//   full transformation   e_i = ‖E_i − I₄‖_F                                 (unit-less)
//   rotation angle        e_i = |angle(rot(E_i))|  in rad or deg
// (evo computes relative_se3(P_est, P_ref) = E_i⁻¹; every error above is invariant under
// E ↦ E⁻¹, so the numbers are the same.)
//
// RPE, for index pairs (i, j) chosen on the estimate:
//     Q = P_ref,i⁻¹ P_ref,j,  P = P_est,i⁻¹ P_est,j,  E_ij = Q⁻¹ P
// with the same error functions applied to E_ij (translation part: ‖trans(E_ij)‖). Pairs
// (evo.core.filters, evo ≥ 1.26; tol = rel_delta_tol · d, evo's rel_delta_tol = 0.1):
//   frames (delta = d, integer ≥ 1):
//     consecutive: ids 0, d, 2d, ... < n; pairs are consecutive ids.
//     all pairs:   (i, i + d) for every i with i + d < n.
//   meters (delta = d > 0), s_k = Σ_{m=1..k} ‖p_m − p_{m−1}‖ (s_0 = 0):
//     consecutive: walk the estimate accumulating ‖p_k − p_{k−1}‖; an index is taken (and the
//       sum reset to 0) when the sum reaches ≥ d — the first id is the first index where that
//       happens, not 0 (evo's filter_pairs_by_path); pairs are consecutive ids.
//     all pairs: for every i < n − 1, j = the first j > i minimising |(s_j − s_i) − d|; the
//       pair (i, j) is kept iff that minimum is ≤ tol.
//   degrees / radians (delta = d in [0, 180] deg or [0, π] rad; d and tol are converted to
//     radians as np.deg2rad), θ(i, j) = rotation angle of R_i⁻¹ R_j (RotationAngle):
//     consecutive: accumulate θ(k, k+1) for k = 0, 1, ...; when the sum reaches ≥ d the pair
//       (start, k+1) is taken, the sum reset and start = k+1 (start is 0 at first).
//     all pairs: every (i, j), i < j, with d − tol ≤ θ(i, j) ≤ d + tol (O(n²), as evo).
// (evo's defaults: consecutive pairs, pairs from the estimate.) No pairs is an error.
//
// Statistics (evo PE.get_all_statistics): max, mean, median (mean of the two middle values for
// even n, as numpy), min, rmse = sqrt(mean e²), sse = Σ e², std = population standard deviation.
//
//   StatusOr<PoseErrorResult> ape = ComputeApe(assoc.ref, assoc.est,
//                                              PoseRelation::kTranslationPart);
//   std::cout << ape->stats.rmse << "\n";

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {

enum class PoseRelation {
  kTranslationPart,
  kRotationPart,
  kFullTransformation,
  kRotationAngleRad,
  kRotationAngleDeg,
};

// evo's -r names: "trans_part", "rot_part", "full", "angle_rad", "angle_deg".
StatusOr<PoseRelation> ParsePoseRelation(std::string_view name);
constexpr std::array<EnumName<PoseRelation>, 5> EnumNames(PoseRelation) {
  return {{{PoseRelation::kTranslationPart, "trans_part"},
           {PoseRelation::kRotationPart, "rot_part"},
           {PoseRelation::kFullTransformation, "full"},
           {PoseRelation::kRotationAngleRad, "angle_rad"},
           {PoseRelation::kRotationAngleDeg, "angle_deg"}}};
}
const char* PoseRelationDescription(PoseRelation relation);  // "translation part", ...
const char* PoseRelationUnit(PoseRelation relation);         // "m", "deg", "rad", "unit-less"

struct ErrorStatistics {
  double max = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double min = 0.0;
  double rmse = 0.0;
  double sse = 0.0;
  double std = 0.0;  // population (numpy's np.std, ddof = 0)
};

// kInvalidArgument on an empty list or a non-finite error.
StatusOr<ErrorStatistics> ComputeStatistics(std::span<const double> errors);

using IndexPair = std::pair<std::size_t, std::size_t>;

struct PoseErrorResult {
  std::vector<double> errors;    // one per associated pose (APE) or pose pair (RPE)
  std::vector<IndexPair> pairs;  // RPE only: the (i, j) pose pairs, in order
  ErrorStatistics stats;
};

// ref and est associated pose by pose (same size ≥ 1).
StatusOr<PoseErrorResult> ComputeApe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     PoseRelation relation);

enum class DeltaUnit { kFrames, kMeters, kDegrees, kRadians };

// evo's --delta_unit: "f" / "frames", "m" / "meters", "d" / "degrees", "r" / "radians".
StatusOr<DeltaUnit> ParseDeltaUnit(std::string_view name);
constexpr std::array<EnumName<DeltaUnit>, 4> EnumNames(DeltaUnit) {
  return {{{DeltaUnit::kFrames, "frames"},
           {DeltaUnit::kMeters, "m"},
           {DeltaUnit::kDegrees, "deg"},
           {DeltaUnit::kRadians, "rad"}}};
}

struct RpeOptions {
  PoseRelation relation = PoseRelation::kTranslationPart;
  // evo_rpe defaults: delta 1 frame.
  double delta = 1.0;
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  bool all_pairs = false;      // evo_rpe --all_pairs
  double rel_delta_tol = 0.1;  // evo's RPE(rel_delta_tol): all-pairs tolerance, × delta

  // delta finite; frames: an integer in [1, 2^53]; meters: > 0; degrees: [0, 180];
  // radians: [0, π]; rel_delta_tol finite and ≥ 0.
  bool IsValid(std::string* error) const;
};

// The pairs defined above (exposed for tests). Angles in radians.
std::vector<IndexPair> PairsByIndex(std::size_t num_poses, std::size_t delta,
                                    bool all_pairs = false);
std::vector<IndexPair> PairsByPath(const StampedTrajectory& trajectory, double delta,
                                   double tol = 0.0, bool all_pairs = false);
std::vector<IndexPair> PairsByAngle(const StampedTrajectory& trajectory, double delta_rad,
                                    double tol_rad = 0.0, bool all_pairs = false);
// The pairs ComputeRpe uses for `options` (on the estimate).
std::vector<IndexPair> RpePairs(const StampedTrajectory& trajectory, const RpeOptions& options);

StatusOr<PoseErrorResult> ComputeRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     const RpeOptions& options);

}  // namespace vantage
