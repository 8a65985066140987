#pragma once
// One-call evo_ape / evo_rpe pipeline: associate (by time when both trajectories are stamped,
// by index otherwise), align, compute the error and its statistics.
//
//   EvaluationOptions opt;
//   opt.alignment.type = AlignmentType::kSe3;
//   StatusOr<Evaluation> ev = EvaluateApe(*ref, *est, opt, PoseRelation::kTranslationPart);
//   // ev->num_matched == 785, ev->result.stats.rmse == 0.013470088849733684 (fr1/xyz)

#include <cstddef>
#include <string>

#include "vantage/common/status.h"
#include "vantage/metrics/alignment.h"
#include "vantage/metrics/association.h"
#include "vantage/metrics/pose_error.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {

struct EvaluationOptions {
  AssociationOptions association;  // used when both trajectories are stamped
  AlignmentOptions alignment;

  bool IsValid(std::string* error) const;
};

struct Evaluation {
  StampedTrajectory ref;          // associated reference
  StampedTrajectory est_aligned;  // associated estimate after alignment
  std::size_t num_matched = 0;
  std::size_t max_possible_matches = 0;
  bool associated_by_time = false;
  Sim3 alignment;  // applied to the estimate (identity when not aligned)
  PoseErrorResult result;
};

StatusOr<Evaluation> EvaluateApe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                 const EvaluationOptions& options, PoseRelation relation);

StatusOr<Evaluation> EvaluateRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                 const EvaluationOptions& options, const RpeOptions& rpe);

}  // namespace vantage
