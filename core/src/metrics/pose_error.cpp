#include "vantage/metrics/pose_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace vantage {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

// Error of one error pose E (APE: P_ref⁻¹ P_est; RPE: Q⁻¹ P).
double PoseErrorOf(const Eigen::Isometry3d& e, PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return e.translation().norm();
    case PoseRelation::kRotationPart:
      return (e.linear() - Eigen::Matrix3d::Identity()).norm();
    case PoseRelation::kFullTransformation:
      return (e.matrix() - Eigen::Matrix4d::Identity()).norm();
    case PoseRelation::kRotationAngleRad:
      return RotationAngle(e.linear());
    case PoseRelation::kRotationAngleDeg:
      return RotationAngle(e.linear()) * kDegreesPerRadian;
  }
  return 0.0;
}

Status CheckAssociated(const StampedTrajectory& ref, const StampedTrajectory& est,
                       const char* metric) {
  if (ref.size() != est.size()) {
    return Status::InvalidArgument(std::string(metric) +
                                   ": trajectories must have the same number of poses "
                                   "(reference " +
                                   std::to_string(ref.size()) + ", estimate " +
                                   std::to_string(est.size()) + ")");
  }
  if (ref.empty()) return Status::InvalidArgument(std::string(metric) + ": no poses");
  return Status::Ok();
}

std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

StatusOr<PoseRelation> ParsePoseRelation(std::string_view name) {
  if (name == "trans_part") return PoseRelation::kTranslationPart;
  if (name == "rot_part") return PoseRelation::kRotationPart;
  if (name == "full") return PoseRelation::kFullTransformation;
  if (name == "angle_rad") return PoseRelation::kRotationAngleRad;
  if (name == "angle_deg") return PoseRelation::kRotationAngleDeg;
  return Status::InvalidArgument("unknown pose relation '" + std::string(name) +
                                 "' (expected trans_part, rot_part, full, angle_rad, angle_deg)");
}

const char* PoseRelationName(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return "trans_part";
    case PoseRelation::kRotationPart:
      return "rot_part";
    case PoseRelation::kFullTransformation:
      return "full";
    case PoseRelation::kRotationAngleRad:
      return "angle_rad";
    case PoseRelation::kRotationAngleDeg:
      return "angle_deg";
  }
  return "unknown";
}

const char* PoseRelationDescription(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return "translation part";
    case PoseRelation::kRotationPart:
      return "rotation part";
    case PoseRelation::kFullTransformation:
      return "full transformation";
    case PoseRelation::kRotationAngleRad:
      return "rotation angle in radians";
    case PoseRelation::kRotationAngleDeg:
      return "rotation angle in degrees";
  }
  return "unknown";
}

const char* PoseRelationUnit(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return "m";
    case PoseRelation::kRotationAngleRad:
      return "rad";
    case PoseRelation::kRotationAngleDeg:
      return "deg";
    case PoseRelation::kRotationPart:
    case PoseRelation::kFullTransformation:
      return "unit-less";
  }
  return "unknown";
}

StatusOr<ErrorStatistics> ComputeStatistics(std::span<const double> errors) {
  if (errors.empty()) return Status::InvalidArgument("statistics of an empty error list");
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sse = 0.0;
  ErrorStatistics s;
  s.min = errors.front();
  s.max = errors.front();
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double e = errors[i];
    if (!std::isfinite(e)) {
      return Status::InvalidArgument("error " + std::to_string(i) + " is not finite");
    }
    sum += e;
    sse += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  s.mean = sum / n;
  s.sse = sse;
  s.rmse = std::sqrt(sse / n);
  double squared_deviation = 0.0;  // two-pass, as np.std
  for (const double e : errors) squared_deviation += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(squared_deviation / n);

  std::vector<double> sorted(errors.begin(), errors.end());
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  const double upper = sorted[mid];
  if (sorted.size() % 2 == 1) {
    s.median = upper;
  } else {
    const double lower =
        *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid));
    s.median = 0.5 * (lower + upper);
  }
  return s;
}

StatusOr<PoseErrorResult> ComputeApe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     PoseRelation relation) {
  VANTAGE_RETURN_IF_ERROR(CheckAssociated(ref, est, "APE"));
  PoseErrorResult result;
  result.errors.resize(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (relation == PoseRelation::kTranslationPart) {
      // Positions only, as evo (no pose products).
      result.errors[i] = (est.poses[i].translation() - ref.poses[i].translation()).norm();
    } else {
      result.errors[i] = PoseErrorOf(ref.poses[i].inverse() * est.poses[i], relation);
    }
  }
  for (std::size_t i = 0; i < result.errors.size(); ++i) {
    if (!std::isfinite(result.errors[i])) {
      return Status::NumericalFailure(
          "APE: the error of pose pair " + std::to_string(i) + " (reference " + ref.Location(i) +
          ", estimate " + est.Location(i) +
          ") is not finite: the coordinates are too large for double arithmetic");
    }
  }
  StatusOr<ErrorStatistics> stats = ComputeStatistics(result.errors);
  if (!stats.ok()) return Status::NumericalFailure("APE: " + stats.status().message());
  result.stats = *stats;
  return result;
}

StatusOr<DeltaUnit> ParseDeltaUnit(std::string_view name) {
  if (name == "f" || name == "frames") return DeltaUnit::kFrames;
  if (name == "m" || name == "meters") return DeltaUnit::kMeters;
  return Status::InvalidArgument("unknown delta unit '" + std::string(name) +
                                 "' (expected f or m)");
}

const char* DeltaUnitName(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "frames";
    case DeltaUnit::kMeters:
      return "m";
  }
  return "unknown";
}

bool RpeOptions::IsValid(std::string* error) const {
  if (!std::isfinite(delta)) {
    if (error) *error = "delta must be finite";
    return false;
  }
  // Frame deltas are converted to an index step: keep them exactly representable.
  constexpr double kMaxFrameDelta = 9007199254740992.0;  // 2^53
  if (delta_unit == DeltaUnit::kFrames &&
      (delta < 1.0 || delta != std::floor(delta) || delta > kMaxFrameDelta)) {
    if (error)
      *error =
          "delta must be an integer in [1, 2^53] for delta unit frames (got " + Format(delta) + ")";
    return false;
  }
  if (delta_unit == DeltaUnit::kMeters && !(delta > 0.0)) {
    if (error) *error = "delta must be > 0 for delta unit m (got " + Format(delta) + ")";
    return false;
  }
  return true;
}

std::vector<IndexPair> PairsByIndex(std::size_t num_poses, std::size_t delta) {
  std::vector<IndexPair> pairs;
  if (delta == 0) return pairs;
  for (std::size_t i = 0; i + delta < num_poses; i += delta) pairs.emplace_back(i, i + delta);
  return pairs;
}

std::vector<IndexPair> PairsByPath(const StampedTrajectory& trajectory, double delta) {
  std::vector<std::size_t> ids;
  double current_path = 0.0;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (i > 0) {
      current_path +=
          (trajectory.poses[i].translation() - trajectory.poses[i - 1].translation()).norm();
    }
    if (current_path >= delta) {
      ids.push_back(i);
      current_path = 0.0;
    }
  }
  std::vector<IndexPair> pairs;
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

StatusOr<PoseErrorResult> ComputeRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     const RpeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("RPE: " + error);
  VANTAGE_RETURN_IF_ERROR(CheckAssociated(ref, est, "RPE"));
  PoseErrorResult result;
  result.pairs = options.delta_unit == DeltaUnit::kFrames
                     ? PairsByIndex(est.size(), static_cast<std::size_t>(options.delta))
                     : PairsByPath(est, options.delta);
  if (result.pairs.empty()) {
    return Status::FailedPrecondition("RPE: delta = " + Format(options.delta) + " (" +
                                      DeltaUnitName(options.delta_unit) +
                                      ") produced no pose "
                                      "pairs among " +
                                      std::to_string(est.size()) + " poses - try a lower value");
  }
  result.errors.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    const Eigen::Isometry3d q = ref.poses[i].inverse() * ref.poses[j];
    const Eigen::Isometry3d p = est.poses[i].inverse() * est.poses[j];
    result.errors.push_back(PoseErrorOf(q.inverse() * p, options.relation));
  }
  for (std::size_t k = 0; k < result.errors.size(); ++k) {
    if (!std::isfinite(result.errors[k])) {
      const auto [i, j] = result.pairs[k];
      return Status::NumericalFailure(
          "RPE: the error of pose pair (" + std::to_string(i) + ", " + std::to_string(j) +
          ") (reference " + ref.Location(i) + " and " + ref.Location(j) + ", estimate " +
          est.Location(i) + " and " + est.Location(j) +
          ") is not finite: the coordinates are too large for double arithmetic");
    }
  }
  StatusOr<ErrorStatistics> stats = ComputeStatistics(result.errors);
  if (!stats.ok()) return Status::NumericalFailure("RPE: " + stats.status().message());
  result.stats = *stats;
  return result;
}

}  // namespace vantage
