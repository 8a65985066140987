#pragma once
// Information gain of view-landing-points (paper Sec. IV-B, Eq. 11-12).
//
//   g_{i,j} = Σ_{v ∈ S_np} I(χ^wc, p_v) − λ_d·|θ_{i,j}|                               (Eq. 12)
// S_np: the occupied voxels whose centre lies within d_n of the landing point p_{i,j};
// I = I^D·I^F the fused (distribution-weighted Fisher) information of Eq. 9 seen from the
// camera χ^wc. The paper defines λ_d := I/π "for balancing the two terms into the same
// magnitude". We implement λ_d = κ·(Σ_{S_np} I)/π with the SAME sample's information sum, i.e.
//   g_{i,j} = S_{i,j}·(1 − κ|θ_{i,j}|/π),        S_{i,j} = Σ_{v ∈ S_np} I(χ^wc, p_v):
// the penalty scales the gain linearly to 0 at |θ| = π (κ = 1, the default); κ = 0 disables it.
// Normalisation (option): kMaxInformation divides every gain of a planning cycle by the largest
// S over all its samples (all horizon steps), so gains lie in [0, 1]. This changes no single-step
// argmax but fixes the scale of λ_info·½F² against λ_smo·‖Δ²p‖² [m²] in Eq. 20; with kNone the
// information term dominates by orders of magnitude (raw S ~ 10²-10³).
//
// Landing-point height: the terrain height at (x, y) is the highest occupied voxel centre within
// horizontal distance `surface_search_radius` (InformationMap::SurfaceHeight semantics, over
// the locally gathered voxels); where the map has none, the robot's ground plane (the
// horizontal plane through the base origin; base frame x forward, z up, origin on the ground).
//
// LocalInformation gathers the occupied voxels near the robot ONCE per planning cycle (one
// InformationMap::ForEachVoxelWithin query) into a dense local grid, so that the ~200 samples
// of every horizon step are evaluated by array look-ups instead of map queries. It caches
// the Eq. 9 weights per camera position; it is not thread-safe.
//
// Usage:
//   auto local = vantage::LocalInformation::Gather(map, camera, radius);
//   vantage::SampleGrid grid = vantage::EvaluateSampleGrid(local, camera, yaw, ground_z,
//                                                          sampling, gain);
//   vantage::NormalizeGains(gain, {&grid});

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/map/fisher.h"
#include "vantage/planning/sampling.h"

namespace vantage {

class InformationMap;

enum class GainNormalization { kNone, kMaxInformation };
const char* GainNormalizationName(GainNormalization n);

struct GainOptions {
  // d_n [m]: radius of the neighbourhood S_np. The paper gives no value; two voxel edges of
  // Table I's 0.4 m voxels.
  double neighborhood_radius = 0.8;
  // κ in λ_d = κ·(Σ I)/π.
  double motion_penalty = 1.0;
  GainNormalization normalization = GainNormalization::kMaxInformation;
  // Horizontal search radius of the terrain height [m] (one voxel edge).
  double surface_search_radius = 0.4;
  bool IsValid(std::string* error) const;
};

class LocalInformation {
 public:
  // The occupied voxels of `map` whose centre is within `radius` of `center`.
  static LocalInformation Gather(const InformationMap& map, const Eigen::Vector3d& center,
                                 double radius);

  bool empty() const { return centers_.empty(); }
  std::size_t num_voxels() const { return centers_.size(); }

  // Σ of I = I^D·I^F(camera) (Eq. 9) over the gathered voxels within `radius` of p.
  double NeighborhoodInformation(const Eigen::Vector3d& camera, const Eigen::Vector3d& p,
                                 double radius) const;
  // Highest gathered voxel centre z within horizontal distance `radius` of (x, y).
  std::optional<double> SurfaceHeight(double x, double y, double radius) const;
  // I^D·I^F(camera) of every gathered voxel: f(center, weighted information).
  void ForEachWeighted(const Eigen::Vector3d& camera,
                       const std::function<void(const Eigen::Vector3d&, double)>& f) const;

 private:
  void SetCamera(const Eigen::Vector3d& camera) const;
  int CellIndex(int x, int y, int z) const { return (z * dims_[1] + y) * dims_[0] + x; }

  FisherOptions fisher_;
  double resolution_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // centre of local cell (0, 0, 0)
  int dims_[3] = {0, 0, 0};
  std::vector<int> cells_;       // dense grid: voxel index or -1
  std::vector<int> column_top_;  // per (x, y): highest occupied local z index or -1
  std::vector<Eigen::Vector3d> centers_;
  std::vector<double> distribution_;  // I^D
  mutable std::vector<double> weighted_;
  mutable Eigen::Vector3d camera_ =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Terrain height at (x, y) or `ground_height` where the map has no voxel (see above).
double LandingHeight(const LocalInformation& local, double x, double y, double ground_height,
                     const GainOptions& options);

// The Eq. 10 samples around one camera position with their Eq. 12 gains.
struct SampleGrid {
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
  double motion_yaw = 0.0;
  int num_circles = 0;
  int points_per_circle = 0;
  std::vector<double> radii;            // r_i
  std::vector<double> angles;           // θ_j
  std::vector<Eigen::Vector3d> points;  // [circle·points_per_circle + sample]
  std::vector<double> information;      // S_{i,j} (scaled like the gains after normalisation)
  std::vector<double> gains;            // g_{i,j}

  int Index(int circle, int sample) const { return circle * points_per_circle + sample; }
  // Index of the largest gain (first on ties).
  int BestIndex() const;
  double MaxInformation() const;
};

SampleGrid EvaluateSampleGrid(const LocalInformation& local, const Eigen::Vector3d& camera,
                              double motion_yaw, double ground_height,
                              const SamplingOptions& sampling, const GainOptions& options);

// Applies options.normalization jointly to the grids (one scale for all). Returns the scale
// (1 for kNone; 0 if every information sum is 0).
double NormalizeGains(const GainOptions& options, std::span<SampleGrid* const> grids);

}  // namespace vantage
