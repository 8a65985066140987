// GainOptions::layer / LocalInformation::SetLayer: the Eq. 12 neighbourhood sum of each
// information layer (Fig. 6) against direct InformationMap::Fisher / Distribution / Weighted
// queries on a hand-built map.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vantage/map/information_map.h"
#include "vantage/planning/gain.h"
#include "vantage/planning/sampling.h"

namespace vantage {
namespace {

constexpr double kVoxel = 0.4;

// A small uneven patch: voxel (i, j) of a 6×6 ground layer holds 1 + (i·j mod 4) points, plus a
// raised block, so I^D, I^F and their product rank the voxels differently.
InformationMap MakeMap(std::vector<VoxelKey>* keys) {
  auto map = InformationMap::Create({});
  EXPECT_TRUE(map.ok());
  PointId id = 0;
  for (int i = -3; i < 3; ++i) {
    for (int j = -3; j < 3; ++j) {
      const int n = 1 + ((i + 3) * (j + 3)) % 4;
      for (int k = 0; k < n; ++k) {
        EXPECT_TRUE(
            map->Insert(id++, {(i + 0.5) * kVoxel + 0.01 * k, (j + 0.5) * kVoxel, 0.1}).ok());
      }
    }
  }
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(map->Insert(id++, {0.2, 0.6, 0.5 + 0.01 * k}).ok());
  map->ForEachVoxel([&](const VoxelView& v) { keys->push_back(v.key); });
  return std::move(*map);
}

// Σ over the occupied voxels whose centre is within r of p, by direct map queries.
double DirectSum(const InformationMap& map, const std::vector<VoxelKey>& keys,
                 InformationLayer layer, const Eigen::Vector3d& camera, const Eigen::Vector3d& p,
                 double r) {
  double sum = 0.0;
  for (const VoxelKey& k : keys) {
    if ((map.CenterOf(k) - p).norm() > r) continue;
    switch (layer) {
      case InformationLayer::kFisher:
        sum += map.Fisher(camera, k);
        break;
      case InformationLayer::kDistribution:
        sum += map.Distribution(k);
        break;
      case InformationLayer::kWeighted:
        sum += map.Weighted(camera, k);
        break;
    }
  }
  return sum;
}

TEST(GainLayer, NeighborhoodSumOfEachLayerMatchesDirectQueries) {
  std::vector<VoxelKey> keys;
  const InformationMap map = MakeMap(&keys);
  ASSERT_GT(keys.size(), 30u);
  const Eigen::Vector3d camera(-2.5, 0.3, 1.2);
  const double r = 0.9;  // the points below have no voxel centre at exactly r (no ties)
  const std::vector<Eigen::Vector3d> points = {
      {0.0, 0.0, 0.2}, {0.3, 0.5, 0.3}, {-0.7, 0.9, 0.1}, {1.1, -0.9, 0.2}};
  const InformationLayer layers[] = {InformationLayer::kFisher, InformationLayer::kDistribution,
                                     InformationLayer::kWeighted};
  LocalInformation eager = LocalInformation::Gather(map, camera, 4.0);
  LocalInformation lazy = LocalInformation::OnDemand(map, camera, 4.0);
  EXPECT_EQ(eager.layer(), InformationLayer::kWeighted);  // the paper's Eq. 9 by default
  for (const Eigen::Vector3d& p : points) {
    double sums[3];
    for (int l = 0; l < 3; ++l) {
      eager.SetLayer(layers[l]);
      lazy.SetLayer(layers[l]);
      const double direct = DirectSum(map, keys, layers[l], camera, p, r);
      ASSERT_GT(direct, 0.0);
      EXPECT_NEAR(eager.NeighborhoodInformation(camera, p, r), direct, 1e-12 * direct)
          << vantage::Name(layers[l]);
      EXPECT_NEAR(lazy.NeighborhoodInformation(camera, p, r), direct, 1e-12 * direct)
          << vantage::Name(layers[l]);
      sums[l] = direct;
    }
    // The layers are genuinely different quantities here.
    EXPECT_GT(std::abs(sums[0] - sums[2]), 1e-6 * sums[2]);
    EXPECT_GT(std::abs(sums[1] - sums[2]), 1e-6 * sums[2]);
  }
  // Switching back and forth invalidates the cached values (same camera throughout).
  eager.SetLayer(InformationLayer::kDistribution);
  const double d = eager.NeighborhoodInformation(camera, points[0], r);
  eager.SetLayer(InformationLayer::kFisher);
  const double f = eager.NeighborhoodInformation(camera, points[0], r);
  EXPECT_NEAR(d, DirectSum(map, keys, InformationLayer::kDistribution, camera, points[0], r),
              1e-12 * d);
  EXPECT_NEAR(f, DirectSum(map, keys, InformationLayer::kFisher, camera, points[0], r), 1e-12 * f);
}

TEST(GainLayer, SampleGridUsesTheOptionsLayer) {
  std::vector<VoxelKey> keys;
  const InformationMap map = MakeMap(&keys);
  const Eigen::Vector3d camera(-2.2, 0.0, 0.8);
  SamplingOptions sampling;
  sampling.min_radius = 1.0;
  sampling.radius_step = 0.4;
  sampling.num_anchor_points = 3;
  GainOptions gain;
  gain.normalization = GainNormalization::kNone;
  for (InformationLayer layer :
       {InformationLayer::kFisher, InformationLayer::kDistribution, InformationLayer::kWeighted}) {
    gain.layer = layer;
    LocalInformation local = LocalInformation::OnDemand(map, camera, 5.0);
    local.SetLayer(gain.layer);
    const SampleGrid grid = EvaluateSampleGrid(local, camera, 0.0, 0.0, sampling, gain);
    int nonzero = 0;
    for (size_t k = 0; k < grid.points.size(); ++k) {
      const double direct =
          DirectSum(map, keys, layer, camera, grid.points[k], gain.neighborhood_radius);
      EXPECT_NEAR(grid.information[k], direct, 1e-12 * std::max(1.0, direct))
          << vantage::Name(layer) << " sample " << k;
      nonzero += direct > 0.0;
    }
    EXPECT_GT(nonzero, 5) << vantage::Name(layer);
  }
}

}  // namespace
}  // namespace vantage
