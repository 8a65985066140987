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
// LocalInformation holds the voxels near the robot in a dense local grid for one planning
// cycle, so that the ~200 samples of every horizon step are evaluated by array look-ups; cells
// are fetched from the map either all at once (Gather) or a terrain column at a time on first
// use (OnDemand, what rsdt, mst and iglov use: one column look-up yields the column's occupied
// voxels, so the empty cells of a thin terrain band cost nothing). It caches the Eq. 9 weights
// per camera position; not thread-safe.
//
// Usage:
//   auto local = vantage::LocalInformation::OnDemand(map, camera, radius);
//   vantage::SampleGrid grid = vantage::EvaluateSampleGrid(local, camera, yaw, ground_z,
//                                                          sampling, gain);
//   vantage::NormalizeGains(gain, {&grid});

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/map/fisher.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/sampling.h"
#include "vantage/common/options.h"

namespace vantage {

enum class GainNormalization { kNone, kMaxInformation };
constexpr std::array<EnumName<GainNormalization>, 2> EnumNames(GainNormalization) {
  return {{{GainNormalization::kNone, "none"}, {GainNormalization::kMaxInformation, "max"}}};
}
// Which information "I" λ_d = κ·I/π reads (ablation, config gain.penalty):
//   kPerSample: the sample's own S_{i,j} (default): g = S·(1 − κ|θ|/π) — scales only
//               information already mapped, so an unmapped direction never wins;
//   kPerCircle: the mean S over the sample's circle: g = S − κ·mean_j(S_{i,j})·|θ|/π;
//   kGlobal:    the mean S over every sample of the cycle (all horizon steps; one grid for
//               rsdt): g = S − κ·mean(S)·|θ|/π.
// The last two can be negative (the penalty no longer vanishes with S).
enum class PenaltyReading { kPerSample, kPerCircle, kGlobal };
constexpr std::array<EnumName<PenaltyReading>, 3> EnumNames(PenaltyReading) {
  return {{{PenaltyReading::kPerSample, "per_sample"},
           {PenaltyReading::kPerCircle, "per_circle"},
           {PenaltyReading::kGlobal, "global"}}};
}

struct GainOptions {
  // d_n [m]: radius of the neighbourhood S_np. The paper gives no value; two voxel edges of
  // Table I's 0.4 m voxels.
  double neighborhood_radius = 0.8;
  // κ in λ_d = κ·(Σ I)/π.
  double motion_penalty = 1.0;
  PenaltyReading penalty_reading = PenaltyReading::kPerSample;
  GainNormalization normalization = GainNormalization::kMaxInformation;
  // Horizontal search radius of the terrain height [m] (one voxel edge).
  double surface_search_radius = 0.4;
  // Which information a voxel contributes to S_{i,j} (and to the usv/mst/pas scores): the
  // paper's fused I = I^D·I^F (Eq. 9, default), or one of Fig. 6's single layers (I^F only,
  // I^D only) for ablations such as the Fig. 7 map evaluation.
  InformationLayer layer = InformationLayer::kWeighted;
  // The keys gain.*; IsValid checks the same declarations.
  static const OptionSchema<GainOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

class LocalInformation {
 public:
  // Eager: every occupied voxel of `map` whose centre is within `radius` of `center` (one
  // InformationMap::ForEachVoxelWithin query). Does not keep a reference to the map.
  static LocalInformation Gather(const InformationMap& map, const Eigen::Vector3d& center,
                                 double radius);
  // Lazy: the same box of cells, fetched from the map a column at a time on first use (one
  // column look-up, then one look-up per occupied voxel of the column inside the box) — far
  // cheaper than Gather when the queries touch a thin terrain band of a large box. Keeps a
  // pointer to `map`, which must outlive it (and must not change while this is in use).
  // Within the box (not only the ball) every cell is visible.
  static LocalInformation OnDemand(const InformationMap& map, const Eigen::Vector3d& center,
                                   double radius);
  // OnDemand in place, reusing this object's buffers (planners keep one across cycles).
  void ResetOnDemand(const InformationMap& map, const Eigen::Vector3d& center, double radius);

  // No occupied voxel (Gather), or none fetched so far (OnDemand).
  bool empty() const { return centers_.empty(); }
  std::size_t num_voxels() const { return centers_.size(); }

  // Layer whose values the queries below sum (default kWeighted, Eq. 9). Kept across
  // ResetOnDemand; changing it invalidates the cached per-voxel values.
  void SetLayer(InformationLayer layer);
  InformationLayer layer() const { return layer_; }

  // Σ of the layer's information (default I = I^D·I^F(camera), Eq. 9) over the local voxels
  // within `radius` of p.
  double NeighborhoodInformation(const Eigen::Vector3d& camera, const Eigen::Vector3d& p,
                                 double radius) const;
  // Σ of the layer's information over the occupied local cells of the vertical column through
  // the cell containing p, from `below` cells under it to `above` cells over it (the
  // release's S_np, vantage/planning/iglov_release.h). 0 outside the local box.
  double ColumnInformation(const Eigen::Vector3d& camera, const Eigen::Vector3d& p, int above,
                           int below) const;
  // Highest occupied voxel centre z within horizontal distance `radius` of (x, y).
  std::optional<double> SurfaceHeight(double x, double y, double radius) const;
  // The layer's information (default I^D·I^F(camera)) of every local voxel:
  // f(center, information). OnDemand: only the voxels fetched so far.
  void ForEachWeighted(const Eigen::Vector3d& camera,
                       const std::function<void(const Eigen::Vector3d&, double)>& f) const;

 private:
  static constexpr int kEmpty = -1;

  // Per local column: its cells are stored contiguously along z (index (y·nx + x)·nz + z), and
  // [z_lo, z_hi] bounds its occupied cells (z_lo > z_hi: none in the box).
  struct Column {
    bool known = false;  // fetched (OnDemand) or gathered
    int z_lo = 0, z_hi = -1;
    double top = 0.0;  // highest occupied voxel-centre z of the whole map column, NaN if none
  };

  void MakeBox(const InformationMap& map, const Eigen::Vector3d& center, double radius, bool known);
  int ColumnIndex(int x, int y) const { return y * dims_[0] + x; }
  int CellIndex(int x, int y, int z) const { return ColumnIndex(x, y) * dims_[2] + z; }
  // The column (x, y), fetched from the map first if needed (OnDemand).
  const Column& FetchColumn(int x, int y) const;
  void AddVoxel(int x, int y, int z, const Eigen::Vector3d& center, double distribution) const;
  double Weight(int voxel, const Eigen::Vector3d& camera) const;
  // Weight split in two for inner loops: make `camera` the cached one (once per query), then
  // the layer value of a voxel for it.
  void SelectCamera(const Eigen::Vector3d& camera) const;
  double CachedWeight(int voxel) const;

  const InformationMap* map_ = nullptr;  // OnDemand only
  InformationLayer layer_ = InformationLayer::kWeighted;
  FisherOptions fisher_;
  double resolution_ = 0.0;
  int key_origin_[3] = {0, 0, 0};                     // map key of local cell (0, 0, 0)
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // centre of local cell (0, 0, 0)
  int dims_[3] = {0, 0, 0};
  mutable std::vector<int> cells_;  // voxel index or kEmpty
  mutable std::vector<Column> columns_;
  mutable std::vector<Eigen::Vector3d> centers_;
  mutable std::vector<double> distribution_;  // I^D
  mutable std::vector<double> weighted_;      // cached layer value for camera_
  mutable std::vector<std::uint32_t> weight_stamp_;
  mutable std::uint32_t stamp_ = 0;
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

// Recomputes every grid's gains from its information with options' λ_d reading (kGlobal: the
// mean over all the grids together). EvaluateSampleGrid applies it to its own grid; planners
// with several grids (iglov) apply it to all of them before normalising.
void ApplyMotionPenalty(const GainOptions& options, std::span<SampleGrid* const> grids);

// Applies options.normalization jointly to the grids (one scale for all). Returns the scale
// (1 for kNone; 0 if every information sum is 0).
double NormalizeGains(const GainOptions& options, std::span<SampleGrid* const> grids);

}  // namespace vantage
