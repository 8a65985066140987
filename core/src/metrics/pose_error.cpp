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
  if (name == "d" || name == "degrees") return DeltaUnit::kDegrees;
  if (name == "r" || name == "radians") return DeltaUnit::kRadians;
  return Status::InvalidArgument("unknown delta unit '" + std::string(name) +
                                 "' (expected f, m, d or r)");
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
  // Angle-axis angles lie in [0, π] (evo: "delta angle must be within [0, pi]").
  if (delta_unit == DeltaUnit::kDegrees && !(delta >= 0.0 && delta <= 180.0)) {
    if (error) *error = "delta must be in [0, 180] for delta unit d (got " + Format(delta) + ")";
    return false;
  }
  if (delta_unit == DeltaUnit::kRadians && !(delta >= 0.0 && delta <= std::numbers::pi)) {
    if (error) *error = "delta must be in [0, pi] for delta unit r (got " + Format(delta) + ")";
    return false;
  }
  if (!std::isfinite(rel_delta_tol) || rel_delta_tol < 0.0) {
    if (error) *error = "rel_delta_tol must be finite and >= 0 (got " + Format(rel_delta_tol) + ")";
    return false;
  }
  return true;
}

std::vector<IndexPair> PairsByIndex(std::size_t num_poses, std::size_t delta, bool all_pairs) {
  std::vector<IndexPair> pairs;
  if (delta == 0) return pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < num_poses && i + delta > i; ++i) {
      pairs.emplace_back(i, i + delta);
    }
    return pairs;
  }
  for (std::size_t i = 0; i + delta < num_poses && i + delta > i; i += delta) {
    pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

std::vector<IndexPair> PairsByPath(const StampedTrajectory& trajectory, double delta, double tol,
                                   bool all_pairs) {
  const std::size_t n = trajectory.size();
  std::vector<IndexPair> pairs;
  if (all_pairs) {
    // evo: distances = geometry.accumulated_distances(positions) (cumulative sum).
    std::vector<double> s(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      s[k] = s[k - 1] +
             (trajectory.poses[k].translation() - trajectory.poses[k - 1].translation()).norm();
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // f(j) = |(s_j − s_i) − delta| for j > i, as evo computes it. s_j − s_i is
      // non-decreasing in j, so f falls until k, the first j where (s_j − s_i) − delta ≥ 0,
      // and rises from k on: np.argmin's first minimiser is k or the first j < k with
      // f(j) = f(k − 1) (ties go to the lower index). O(n log n) instead of evo's O(n²).
      auto f = [&](std::size_t j) { return std::abs((s[j] - s[i]) - delta); };
      const auto first_at_or_above =
          std::partition_point(s.begin() + static_cast<std::ptrdiff_t>(i + 1), s.end(),
                               [&](double sj) { return (sj - s[i]) - delta < 0.0; });
      const std::size_t k = static_cast<std::size_t>(first_at_or_above - s.begin());
      std::size_t best = k;
      if (k > i + 1) {
        // On the falling side f is non-increasing: the first j in (i, k) with f(j) = f(k − 1).
        const double f_low = f(k - 1);
        std::size_t lo = i + 1;
        std::size_t hi = k - 1;
        while (lo < hi) {  // first j in [lo, hi] with f(j) <= f_low
          const std::size_t mid = lo + (hi - lo) / 2;
          if (f(mid) > f_low) {
            lo = mid + 1;
          } else {
            hi = mid;
          }
        }
        if (k == n || f(lo) <= f(k)) best = lo;
      }
      if (best >= n) continue;
      if (f(best) > tol) continue;
      pairs.emplace_back(i, best);
    }
    return pairs;
  }
  std::vector<std::size_t> ids;
  double current_path = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      current_path +=
          (trajectory.poses[i].translation() - trajectory.poses[i - 1].translation()).norm();
    }
    if (current_path >= delta) {
      ids.push_back(i);
      current_path = 0.0;
    }
  }
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

std::vector<IndexPair> PairsByAngle(const StampedTrajectory& trajectory, double delta_rad,
                                    double tol_rad, bool all_pairs) {
  const std::size_t n = trajectory.size();
  std::vector<IndexPair> pairs;
  auto angle = [&](std::size_t i, std::size_t j) {
    // evo: lie.relative_so3(r1, r2) = r1ᵀ r2, angle of its rotation vector.
    return RotationAngle(trajectory.poses[i].linear().transpose() * trajectory.poses[j].linear());
  };
  if (all_pairs) {
    const double lower = delta_rad - tol_rad;
    const double upper = delta_rad + tol_rad;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double a = angle(i, j);
        if (lower <= a && a <= upper) pairs.emplace_back(i, j);
      }
    }
    return pairs;
  }
  double accumulated = 0.0;
  std::size_t start = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    accumulated += angle(k, k + 1);
    if (accumulated >= delta_rad) {
      pairs.emplace_back(start, k + 1);
      accumulated = 0.0;
      start = k + 1;
    }
  }
  return pairs;
}

std::vector<IndexPair> RpePairs(const StampedTrajectory& trajectory, const RpeOptions& options) {
  const double tol = options.delta * options.rel_delta_tol;
  switch (options.delta_unit) {
    case DeltaUnit::kFrames:
      return PairsByIndex(trajectory.size(), static_cast<std::size_t>(options.delta),
                          options.all_pairs);
    case DeltaUnit::kMeters:
      return PairsByPath(trajectory, options.delta, tol, options.all_pairs);
    case DeltaUnit::kDegrees:
      // np.deg2rad(x) = x · (π / 180).
      return PairsByAngle(trajectory, options.delta * (std::numbers::pi / 180.0),
                          tol * (std::numbers::pi / 180.0), options.all_pairs);
    case DeltaUnit::kRadians:
      return PairsByAngle(trajectory, options.delta, tol, options.all_pairs);
  }
  return {};
}

StatusOr<PoseErrorResult> ComputeRpe(const StampedTrajectory& ref, const StampedTrajectory& est,
                                     const RpeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("RPE: " + error);
  VANTAGE_RETURN_IF_ERROR(CheckAssociated(ref, est, "RPE"));
  PoseErrorResult result;
  result.pairs = RpePairs(est, options);
  if (result.pairs.empty()) {
    return Status::FailedPrecondition("RPE: delta = " + Format(options.delta) + " (" +
                                      std::string(vantage::Name(options.delta_unit)) +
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
