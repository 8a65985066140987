#pragma once
// Time association of two stamped trajectories, with evo's semantics
// (evo.core.sync.associate_trajectories, nearest-time method).
//
// Let S be the trajectory with fewer poses and L the other one (on equal sizes, S is the
// estimate and L the reference, as in evo where traj_2 = est is "short" unless strictly
// longer). The offset is added to the estimate's stamps: L's stamps are shifted by +offset when
// L is the estimate and by −offset when L is the reference. For every pose i of S in order,
//     j*(i) = argmin_j |(s_L,j ± offset) − s_S,i|      (first index on ties, as np.argmin)
// and the pair (i, j*) is kept iff that minimum is ≤ max_diff (inclusive). The result is not
// one-to-one: one pose of L may pair with several of S. Duplicate stamps in L simply resolve to
// their first occurrence. The associated trajectories keep their original (unshifted) stamps.
//
// Cost: O(|S| log |L|) when L's stamps are non-decreasing (binary search with exact argmin
// tie semantics), O(|S|·|L|) otherwise (evo accepts unsorted files, so do we).
//
// Unstamped trajectories (KITTI) are paired by index instead; sizes must agree.
//
//   AssociationOptions opt;  // max_diff 0.01 s, offset 0 s
//   StatusOr<AssociatedTrajectories> a = AssociateTrajectories(ref, est, opt);
//   // a->ref.size() == a->est.size() == number of matched poses

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {

struct AssociationOptions {
  // Largest accepted |Δt| in seconds, inclusive. evo's default --t_max_diff.
  double max_diff = 0.01;
  // Constant added to the estimate's stamps before matching (evo's --t_offset), seconds.
  double offset = 0.0;

  // max_diff finite and ≥ 0, offset finite.
  bool IsValid(std::string* error) const;
};

struct AssociatedTrajectories {
  StampedTrajectory ref;  // matched reference poses, pair k is (ref.poses[k], est.poses[k])
  StampedTrajectory est;
  std::vector<std::size_t> ref_indices;  // index of pair k in the input reference
  std::vector<std::size_t> est_indices;  // index of pair k in the input estimate
  // min(|ref|, |est|): evo's "max. possible matching timestamps".
  std::size_t max_possible_matches = 0;
};

// The index lists (into short_stamps, into long_stamps) of the nearest-stamp matches defined
// above, with `long_offset` added to every long stamp first. Stamps must be finite.
void MatchTimeIndices(std::span<const double> short_stamps, std::span<const double> long_stamps,
                      double max_diff, double long_offset, std::vector<std::size_t>* short_indices,
                      std::vector<std::size_t>* long_indices);

// Both trajectories stamped and valid. kFailedPrecondition when nothing matches (message gives
// max_diff and offset, like evo's SyncException).
StatusOr<AssociatedTrajectories> AssociateTrajectories(const StampedTrajectory& ref,
                                                       const StampedTrajectory& est,
                                                       const AssociationOptions& options);

// Pairs pose k with pose k (KITTI). kInvalidArgument when the sizes differ.
StatusOr<AssociatedTrajectories> PairByIndex(const StampedTrajectory& ref,
                                             const StampedTrajectory& est);

}  // namespace vantage
