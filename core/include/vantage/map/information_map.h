#pragma once
// InformationMap: the voxel map of SLAM map points and its information layers (paper Sec. III).
//
// Maths (equation numbers count the paper's equations in order of appearance):
//  * Voxels of edge `resolution` (default 0.4 m, Table I) hold the SLAM map points that fall in
//    them; N_i^D is the number of points in voxel V_i. Voxels are addressed by VoxelKey, the
//    same 16-bit-per-axis key OctoMap's OcTreeKey uses at depth 16, so layers export as .ot.
//  * Fisher information (Eq. 2-5): the bearing model g = p^c/‖p^c‖ of the voxel centre p_i^w
//    seen from the camera; FIM I_i = J_gᵀ Q⁻¹ J_g, J_g = ∂g/∂ξ^wc. The scalar I_i^F is a
//    criterion of the FIM (T-opt: trace, the paper's choice), see vantage/map/fisher.h.
//  * Distribution uniformity (Eq. 6-8): over the 27 voxels S_ne of the 3×3×3 neighbourhood of
//    V_i (empty voxels count 0), μ_i = mean N^D, σ_i = population std N^D,
//    I_i^D = μ_i (1 + e^{-σ_i}). Maintained incrementally as counts change.
//  * Fused (Eq. 9): I(χ, p_i) = I_i^D · I_i^F(χ, p_i).
//
// Points have stable ids (SLAM map-point ids). Insert/Move/Remove are O(1) amortised in the
// map size: they touch only the affected voxel and its 26 neighbours (at most 8 storage bricks).
// Queries (Count, Distribution, Fisher, Weighted) are O(1): one hash lookup and arithmetic.
// Const member functions keep no mutable state and may run concurrently; updates need
// exclusive access. A moved-from map may only be assigned to or destroyed.
// Details, modelling choices and defaults: docs/information_map.md.
//
// Usage:
//   vantage::InformationMapOptions opt;            // resolution 0.4 m, T-opt, isotropic noise
//   auto map = vantage::InformationMap::Create(opt);
//   if (!map.ok()) return map.status();
//   map->Insert(17, {1.0, 2.0, 0.1});
//   map->ForEachVoxelWithin({1, 2, 0}, 0.8, [&](const VoxelView& v) {
//     double info = map->Weighted(camera, v.key);
//   });

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/map/fisher.h"
#include "vantage/common/options.h"

namespace vantage {

using PointId = std::uint64_t;

// Voxel address: OctoMap's key layout at tree depth 16, per axis
//   k = floor(coord · (1/resolution)) + 2^15,   k ∈ [0, 2^16 − 1],
// computed exactly as octomap::OcTreeBaseImpl::coordToKey (which multiplies by the inverse
// resolution), so a VoxelKey converts to an octomap::OcTreeKey field by field. The voxel centre
// is (k − 2^15 + 0.5) · resolution (octomap's keyToCoord).
struct VoxelKey {
  std::uint16_t x = 0, y = 0, z = 0;
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
};

enum class InformationLayer {
  kFisher,        // I^F, Eq. 5 (Fig. 6 Layer 1)
  kDistribution,  // I^D, Eq. 8 (Layer 2)
  kWeighted,      // I = I^D · I^F, Eq. 9 (Layer 3)
};
constexpr std::array<EnumName<InformationLayer>, 3> EnumNames(InformationLayer) {
  return {{{InformationLayer::kFisher, "fisher"},
           {InformationLayer::kDistribution, "distribution"},
           {InformationLayer::kWeighted, "weighted"}}};
}

struct InformationMapOptions {
  // Voxel edge length [m]. Table I: 0.4 m.
  double resolution = 0.4;
  // Fisher-information model (noise model and optimality criterion).
  FisherOptions fisher;
  // The keys map.* (with FisherOptions'); IsValid checks the same declarations (on
  // failure *error names the key).
  static const OptionSchema<InformationMapOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

// Key offset 2^15 (octomap's tree_max_val at depth 16) and neighbourhood size N_ne = 27 (Eq. 6).
inline constexpr int kVoxelKeyOffset = 32768;
inline constexpr int kNeighbourhoodSize = 27;
// Per-voxel point cap: keeps the neighbourhood sums S1 = Σ N^D in int32 and 27·S2 − S1² (the
// exact variance numerator, S2 = Σ (N^D)²) in int64. Insert/Move into a full voxel fail.
inline constexpr int kMaxPointsPerVoxel = 50'000'000;

// Read-only view of one occupied voxel, passed to iteration callbacks.
struct VoxelView {
  VoxelKey key;
  Eigen::Vector3d center;
  int count = 0;              // N^D: points in the voxel
  double distribution = 0.0;  // I^D (Eq. 8)
};

class InformationMap {
 public:
  static StatusOr<InformationMap> Create(const InformationMapOptions& options);

  InformationMap(InformationMap&&) noexcept;
  InformationMap& operator=(InformationMap&&) noexcept;
  ~InformationMap();

  // Point updates. Insert fails for a duplicate id or non-finite / out-of-range position,
  // Move and Remove for an unknown id; on failure the map is unchanged.
  Status Insert(PointId id, const Eigen::Vector3d& position);
  Status Move(PointId id, const Eigen::Vector3d& position);
  Status Remove(PointId id);
  void Clear();
  // Pre-allocates for about this many points and occupied voxels (optional; avoids rehashing).
  void Reserve(std::size_t num_points, std::size_t num_voxels);

  const InformationMapOptions& options() const;
  double resolution() const;
  std::size_t num_points() const;
  std::size_t num_voxels() const;  // occupied voxels (count > 0)

  // Key of the voxel containing p; nullopt if p is non-finite or outside the key range.
  std::optional<VoxelKey> KeyOf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d CenterOf(const VoxelKey& key) const;
  std::optional<Eigen::Vector3d> PointPosition(PointId id) const;

  int Count(const VoxelKey& key) const;  // 0 for an empty voxel
  // I^D, Eq. 8, from the neighbourhood sums maintained incrementally: μ = S1/27,
  // σ = sqrt(27·S2 − S1²)/27 (population std, exact integer numerator). The layers are defined
  // on the map's voxels V_i, i.e. occupied ones: 0 for an empty voxel.
  double Distribution(const VoxelKey& key) const;
  // I^F of the voxel seen from camera position `camera` (Eq. 5). Purely geometric (the voxel
  // centre seen from the camera), so also defined for an empty voxel.
  double Fisher(const Eigen::Vector3d& camera, const VoxelKey& key) const;
  // I = I^D · I^F (Eq. 9); 0 for an empty voxel.
  double Weighted(const Eigen::Vector3d& camera, const VoxelKey& key) const;
  double Layer(InformationLayer layer, const Eigen::Vector3d& camera, const VoxelKey& key) const;
  // Eq. 9 for a voxel handed to an iteration callback: v.distribution · I^F(camera, v.center),
  // without a second lookup (equal to Weighted(camera, v.key)).
  double Weighted(const Eigen::Vector3d& camera, const VoxelView& v) const;

  // Calls f for every occupied voxel whose centre lies within `radius` of `center`
  // (S_np of Eq. 12). Cost proportional to min(cells and bricks of the ball's bounding box,
  // cells of the stored bricks). Order: deterministic for a given sequence of updates (bricks
  // of the box z, y, x then cells z, y, x; ForEachVoxel order when scanning the stored bricks
  // is cheaper). Nothing for a non-finite center or a negative / non-finite radius.
  void ForEachVoxelWithin(const Eigen::Vector3d& center, double radius,
                          const std::function<void(const VoxelView&)>& f) const;
  // Calls f for every occupied voxel (order unspecified but deterministic for a given
  // sequence of updates). Implementation: voxels are stored in bricks of 8×8×2 cells; the
  // order is brick-array order (bricks are appended when first occupied and a released brick's
  // slot is reused last-in-first-out), cells x-fastest within a brick.
  void ForEachVoxel(const std::function<void(const VoxelView&)>& f) const;

  // z keys of the occupied voxels of the key column (kx, ky), in no particular order (empty if
  // none): one hash look-up. The span is valid until the next update of the map.
  std::span<const std::uint16_t> ColumnKeys(std::uint16_t kx, std::uint16_t ky) const;

  // Highest occupied voxel-centre z within horizontal distance `radius` of (x, y); nullopt if
  // none. Used to put view-landing-points on the terrain.
  std::optional<double> SurfaceHeight(double x, double y, double radius) const;

 private:
  struct Impl;
  explicit InformationMap(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
