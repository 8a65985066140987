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
// with the same error functions applied to E_ij (translation part: ‖trans(E_ij)‖). Pairs:
//   frames (delta = d, integer ≥ 1): ids 0, d, 2d, ... < n; pairs are consecutive ids.
//   meters (delta = d > 0): walk the estimate accumulating ‖p_k − p_{k−1}‖; an index is taken
//       (and the sum reset to 0) when the sum reaches ≥ d — the first id is the first index
//       where that happens, not 0 (evo's filter_pairs_by_path); pairs are consecutive ids.
// (evo's defaults: consecutive pairs, pairs from the estimate.) No pairs is an error.
//
// Statistics (evo PE.get_all_statistics): max, mean, median (mean of the two middle values for
// even n, as numpy), min, rmse = sqrt(mean e²), sse = Σ e², std = population standard deviation.
//
//   StatusOr<PoseErrorResult> ape = ComputeApe(assoc.ref, assoc.est,
//                                              PoseRelation::kTranslationPart);
//   std::cout << ape->stats.rmse << "\n";

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
const char* PoseRelationName(PoseRelation relation);         // "trans_part", ...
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

enum class DeltaUnit { kFrames, kMeters };

// "f" / "frames", "m" / "meters".
StatusOr<DeltaUnit> ParseDeltaUnit(std::string_view name);
const char* DeltaUnitName(DeltaUnit unit);  // "frames", "m"

struct RpeOptions {
  PoseRelation relation = PoseRelation::kTranslationPart;
  // evo_rpe defaults: delta 1 frame.
  double delta = 1.0;
  DeltaUnit delta_unit = DeltaUnit::kFrames;

  // delta finite; frames: an integer in [1, 2^53]; meters: > 0.
  bool IsValid(std::string* error) const;
};

// The pairs defined above (exposed for tests).
std::vector<IndexPair> PairsByIndex(std::size_t num_poses, std::size_t delta);
std::vector<IndexPair> PairsByPath(const StampedTrajectory& trajectory, double delta);

StatusOr<PoseErrorResult> ComputeRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     const RpeOptions& options);

}  // namespace vantage
