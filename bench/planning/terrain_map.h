#pragma once
// The generated terrain of the planning benchmarks: one layer of 0.4 m voxels on a square of
// side round(√N) voxels centred on the origin, each voxel holding 1..4 points (seeded), so I^D
// varies from voxel to voxel. Shared by vantage_planning_bench and vantage_model_bench.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "vantage/map/information_map.h"

namespace vantage::bench {

inline std::shared_ptr<InformationMap> MakeTerrainMap(long num_voxels, std::uint64_t seed = 42) {
  constexpr int kMaxPointsPerVoxel = 4;
  auto map = InformationMap::Create({});
  if (!map.ok()) return nullptr;
  const double res = map->resolution();
  const long side = std::lround(std::sqrt(static_cast<double>(num_voxels)));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> count(1, kMaxPointsPerVoxel);
  PointId id = 0;
  for (long i = 0; i < side; ++i) {
    for (long j = 0; j < side; ++j) {
      const double x = (static_cast<double>(i - side / 2) + 0.5) * res;
      const double y = (static_cast<double>(j - side / 2) + 0.5) * res;
      const int n = count(rng);
      for (int k = 0; k < n; ++k) {
        if (!map->Insert(id++, {x + 0.05 * k, y, 0.1 + 0.05 * k}).ok()) return nullptr;
      }
    }
  }
  return std::make_shared<InformationMap>(std::move(*map));
}

}  // namespace vantage::bench
