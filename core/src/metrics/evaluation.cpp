#include "vantage/metrics/evaluation.h"

namespace vantage {
namespace {

// Associates (by time when both are stamped, else by index) and aligns.
StatusOr<Evaluation> Prepare(const StampedTrajectory& ref, const StampedTrajectory& est,
                             const EvaluationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  const bool by_time = ref.IsStamped() && est.IsStamped();
  StatusOr<AssociatedTrajectories> associated =
      by_time ? AssociateTrajectories(ref, est, options.association) : PairByIndex(ref, est);
  if (!associated.ok()) return associated.status();
  Evaluation ev;
  ev.associated_by_time = by_time;
  ev.num_matched = associated->ref.size();
  ev.max_possible_matches = associated->max_possible_matches;
  ev.ref = std::move(associated->ref);
  ev.est_aligned = std::move(associated->est);
  StatusOr<Sim3> applied = AlignTrajectory(ev.ref, options.alignment, &ev.est_aligned);
  if (!applied.ok()) return applied.status();
  ev.alignment = *applied;
  return ev;
}

}  // namespace

bool EvaluationOptions::IsValid(std::string* error) const {
  std::string inner;
  if (!association.IsValid(&inner)) {
    if (error) *error = "association: " + inner;
    return false;
  }
  if (!alignment.IsValid(&inner)) {
    if (error) *error = "alignment: " + inner;
    return false;
  }
  return true;
}

StatusOr<Evaluation> EvaluateApe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                 const EvaluationOptions& options, PoseRelation relation) {
  StatusOr<Evaluation> ev = Prepare(ref, est, options);
  if (!ev.ok()) return ev.status();
  StatusOr<PoseErrorResult> result = ComputeApe(ev->ref, ev->est_aligned, relation);
  if (!result.ok()) return result.status();
  ev->result = std::move(*result);
  return ev;
}

StatusOr<Evaluation> EvaluateRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                 const EvaluationOptions& options, const RpeOptions& rpe) {
  std::string error;
  if (!rpe.IsValid(&error)) return Status::InvalidArgument("RPE: " + error);
  StatusOr<Evaluation> ev = Prepare(ref, est, options);
  if (!ev.ok()) return ev.status();
  StatusOr<PoseErrorResult> result = ComputeRpe(ev->ref, ev->est_aligned, rpe);
  if (!result.ok()) return result.status();
  ev->result = std::move(*result);
  return ev;
}

}  // namespace vantage
