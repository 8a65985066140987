#pragma once
// Deterministic synthetic SLAM point sets for demos and benchmarks.
//
// The scene follows the paper's Simulation 1 (Fig. 9a): a feature-rich grass plane with
// textureless "pools" where SLAM finds hardly any features, plus optional object clusters
// (bushes, trees) standing on the plane:
//  * ground points: uniform over the rectangle [−size_x/2, size_x/2] × [−size_y/2, size_y/2] at
//    height N(0, ground_height_std²) (grass), thinned by rejection to `sparse_density_ratio`
//    of the dense density inside the sparse discs;
//  * cluster points (a fraction `cluster_fraction` of all points): isotropic Gaussian blobs of
//    std `cluster_std` around `num_clusters` centres drawn uniformly on the plane (outside the
//    sparse discs) at height `cluster_height`.
// Same options (and seed) → identical points, in the same order (std::mt19937_64; no
// std::random_device). The order is the generation order (not spatially sorted).
//
// Usage:
//   vantage::PointCloudGeneratorOptions o;  // 200k points, 40 m × 40 m, two pools, 6 clusters
//   o.seed = 7;
//   StatusOr<std::vector<vantage::GeneratedPoint>> points = vantage::GeneratePointCloud(o);

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage {

// A disc on the ground plane (x, y) [m].
struct GroundDisc {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 1.0;
};

struct PointCloudGeneratorOptions {
  std::uint64_t seed = 1;
  // Total number of points (ground + clusters).
  std::size_t num_points = 200'000;
  // Plane extent [m], centred at the origin.
  double size_x = 40.0;
  double size_y = 40.0;
  // Std of the ground points' height (grass roughness) [m].
  double ground_height_std = 0.05;
  // Textureless regions (the paper's pools). Default: two pools, as in Simulation 1.
  std::vector<GroundDisc> sparse_regions = {{Eigen::Vector2d(-8.0, -4.0), 6.0},
                                            {Eigen::Vector2d(9.0, 7.0), 5.0}};
  // Point density inside the sparse regions relative to the grass (in [0, 1]).
  double sparse_density_ratio = 0.02;
  // Object clusters: count, share of all points (in [0, 1]), spatial std [m], centre height [m].
  int num_clusters = 6;
  double cluster_fraction = 0.1;
  double cluster_std = 0.5;
  double cluster_height = 1.0;
  bool IsValid(std::string* error) const;
};

enum class PointRegion { kDense, kSparse, kCluster };

struct GeneratedPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  PointRegion region = PointRegion::kDense;
};

// InvalidArgument for invalid options; FailedPrecondition if the rejection sampler cannot
// place the ground points (e.g. the whole plane is sparse with density ratio 0).
StatusOr<std::vector<GeneratedPoint>> GeneratePointCloud(const PointCloudGeneratorOptions& options);

}  // namespace vantage
