#include "vantage/metrics/association.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vantage {
namespace {

// First index (in [0, long.size())) of the minimal |long[j] − t|, for non-decreasing `shifted`.
// The computed differences fl(s − t) are monotone in s, so |·| is non-increasing below t and
// non-decreasing from t on; ties below t are resolved to their first occurrence.
std::size_t NearestSorted(const std::vector<double>& shifted, double t) {
  const auto first_not_below = std::lower_bound(shifted.begin(), shifted.end(), t);
  const std::size_t above = static_cast<std::size_t>(first_not_below - shifted.begin());
  if (above == 0) return 0;
  const double below_diff = std::abs(shifted[above - 1] - t);
  if (above < shifted.size() && std::abs(shifted[above] - t) < below_diff) return above;
  // The minimum is below t (or tied with the first stamp ≥ t, which comes later): find the
  // first index whose difference already equals it.
  const auto first_min =
      std::partition_point(shifted.begin(), shifted.begin() + static_cast<std::ptrdiff_t>(above),
                           [&](double s) { return std::abs(s - t) > below_diff; });
  return static_cast<std::size_t>(first_min - shifted.begin());
}

std::size_t NearestBruteForce(const std::vector<double>& shifted, double t) {
  std::size_t best = 0;
  double best_diff = std::abs(shifted[0] - t);
  for (std::size_t j = 1; j < shifted.size(); ++j) {
    const double diff = std::abs(shifted[j] - t);
    if (diff < best_diff) {
      best_diff = diff;
      best = j;
    }
  }
  return best;
}

std::string FormatSeconds(double s) {
  std::ostringstream os;
  os << s;
  return os.str();
}

}  // namespace

bool AssociationOptions::IsValid(std::string* error) const {
  if (!std::isfinite(max_diff) || max_diff < 0.0) {
    if (error) *error = "max_diff must be finite and >= 0 (got " + FormatSeconds(max_diff) + ")";
    return false;
  }
  if (!std::isfinite(offset)) {
    if (error) *error = "offset must be finite";
    return false;
  }
  return true;
}

void MatchTimeIndices(std::span<const double> short_stamps, std::span<const double> long_stamps,
                      double max_diff, double long_offset, std::vector<std::size_t>* short_indices,
                      std::vector<std::size_t>* long_indices) {
  short_indices->clear();
  long_indices->clear();
  if (long_stamps.empty()) return;
  // As evo: the offset is added to the long stamps first, then differences are taken.
  std::vector<double> shifted(long_stamps.begin(), long_stamps.end());
  for (double& s : shifted) s += long_offset;
  const bool sorted = std::is_sorted(shifted.begin(), shifted.end());
  for (std::size_t i = 0; i < short_stamps.size(); ++i) {
    const double t = short_stamps[i];
    const std::size_t j = sorted ? NearestSorted(shifted, t) : NearestBruteForce(shifted, t);
    if (std::abs(shifted[j] - t) <= max_diff) {
      short_indices->push_back(i);
      long_indices->push_back(j);
    }
  }
}

StatusOr<AssociatedTrajectories> AssociateTrajectories(const StampedTrajectory& ref,
                                                       const StampedTrajectory& est,
                                                       const AssociationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("association: " + error);
  if (Status s = ref.Validate(); !s.ok()) {
    return Status::InvalidArgument("reference: " + s.message());
  }
  if (Status s = est.Validate(); !s.ok()) {
    return Status::InvalidArgument("estimate: " + s.message());
  }
  if (!ref.IsStamped() || !est.IsStamped()) {
    return Status::InvalidArgument(
        "time association needs timestamps on both trajectories (pair unstamped ones by index)");
  }
  // evo: the estimate is the long side only when strictly longer.
  const bool est_longer = est.size() > ref.size();
  const StampedTrajectory& long_traj = est_longer ? est : ref;
  const StampedTrajectory& short_traj = est_longer ? ref : est;
  const double long_offset = est_longer ? options.offset : -options.offset;

  std::vector<std::size_t> short_indices, long_indices;
  MatchTimeIndices(short_traj.timestamps, long_traj.timestamps, options.max_diff, long_offset,
                   &short_indices, &long_indices);
  if (short_indices.empty()) {
    return Status::FailedPrecondition(
        "found no matching timestamps between reference and estimate with max. time diff " +
        FormatSeconds(options.max_diff) + " (s) and time offset " + FormatSeconds(options.offset) +
        " (s)");
  }
  AssociatedTrajectories out;
  if (est_longer) {
    out.ref_indices = std::move(short_indices);
    out.est_indices = std::move(long_indices);
  } else {
    out.ref_indices = std::move(long_indices);
    out.est_indices = std::move(short_indices);
  }
  out.ref = ref.Subset(out.ref_indices);
  out.est = est.Subset(out.est_indices);
  out.max_possible_matches = short_traj.size();
  return out;
}

StatusOr<AssociatedTrajectories> PairByIndex(const StampedTrajectory& ref,
                                             const StampedTrajectory& est) {
  if (Status s = ref.Validate(); !s.ok()) {
    return Status::InvalidArgument("reference: " + s.message());
  }
  if (Status s = est.Validate(); !s.ok()) {
    return Status::InvalidArgument("estimate: " + s.message());
  }
  if (ref.size() != est.size()) {
    return Status::InvalidArgument(
        "trajectories must have the same number of poses to pair by "
        "index (reference has " +
        std::to_string(ref.size()) + ", estimate has " + std::to_string(est.size()) + ")");
  }
  AssociatedTrajectories out;
  out.ref = ref;
  out.est = est;
  out.ref_indices.resize(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) out.ref_indices[i] = i;
  out.est_indices = out.ref_indices;
  out.max_possible_matches = ref.size();
  return out;
}

}  // namespace vantage
