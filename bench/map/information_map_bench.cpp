// Benchmarks of the information map (issue 2 "Speed"): incremental insertion, Move, Remove,
// the fused-information query (Eq. 9) at 1e4/1e5/1e6 occupied voxels, ForEachVoxelWithin.
// Run: bench/map/vantage_map_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "vantage/experiments/point_cloud_generator.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

constexpr std::uint64_t kSeed = 1;
const Eigen::Vector3d kCamera(0.3, -0.2, 1.5);

// Generated scene (grass plane, pools, clusters) of n points, in generation order.
const std::vector<Eigen::Vector3d>& ScenePoints(std::size_t n) {
  static std::map<std::size_t, std::vector<Eigen::Vector3d>> cache;
  auto [it, inserted] = cache.try_emplace(n);
  if (inserted) {
    PointCloudGeneratorOptions o;
    o.num_points = n;
    o.seed = kSeed;
    const StatusOr<std::vector<GeneratedPoint>> generated = GeneratePointCloud(o);
    if (!generated.ok()) std::abort();
    for (const GeneratedPoint& p : *generated) it->second.push_back(p.position);
  }
  return it->second;
}

InformationMap NewMap() {
  return InformationMap::Create(InformationMapOptions{}).value();
}

InformationMap BuildMap(const std::vector<Eigen::Vector3d>& points) {
  InformationMap map = NewMap();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!map.Insert(i, points[i]).ok()) std::abort();
  }
  return map;
}

// Inserting a whole generated scene into an empty map: points/s.
void BM_Insert(benchmark::State& state) {
  const auto& points = ScenePoints(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    InformationMap map = NewMap();
    state.ResumeTiming();
    for (std::size_t i = 0; i < points.size(); ++i) {
      benchmark::DoNotOptimize(map.Insert(i, points[i]));
    }
    state.PauseTiming();
    benchmark::DoNotOptimize(map.num_voxels());
    { InformationMap discard = std::move(map); }  // destruction not timed
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
  state.counters["voxels"] = static_cast<double>(BuildMap(points).num_voxels());
}
BENCHMARK(BM_Insert)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

// Moving random points by a bundle-adjustment-like random step (std 0.2 m; often changes the
// voxel) in a 2e5-point scene: moves/s.
void BM_Move(benchmark::State& state) {
  const auto& points = ScenePoints(200'000);
  InformationMap map = BuildMap(points);
  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::normal_distribution<double> step(0.0, 0.2);
  std::vector<std::pair<PointId, Eigen::Vector3d>> moves(1 << 16);
  for (auto& m : moves) {
    m.first = pick(rng);
    m.second = points[m.first] + Eigen::Vector3d(step(rng), step(rng), step(rng));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& m = moves[k++ & (moves.size() - 1)];
    benchmark::DoNotOptimize(map.Move(m.first, m.second));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Move);

// Removing every point of a 1e5-point scene (random order): removals/s.
void BM_Remove(benchmark::State& state) {
  const auto& points = ScenePoints(100'000);
  std::vector<PointId> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(kSeed));
  for (auto _ : state) {
    state.PauseTiming();
    InformationMap map = BuildMap(points);
    state.ResumeTiming();
    for (PointId id : order) benchmark::DoNotOptimize(map.Remove(id));
    state.PauseTiming();
    { InformationMap discard = std::move(map); }
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
}
BENCHMARK(BM_Remove)->Unit(benchmark::kMillisecond);

// Map with exactly m occupied voxels (one point each on a square grid of the plane).
struct GridMap {
  InformationMap map = NewMap();
  std::vector<VoxelKey> queries;  // 2^20 occupied keys drawn uniformly at random
};
constexpr std::size_t kNumQueries = std::size_t{1} << 20;
const GridMap& Grid(std::int64_t m) {
  static std::vector<std::pair<std::int64_t, std::unique_ptr<GridMap>>> cache;
  for (const auto& [size, grid] : cache) {
    if (size == m) return *grid;
  }
  auto grid = std::make_unique<GridMap>();
  const auto side = static_cast<std::int64_t>(std::ceil(std::sqrt(static_cast<double>(m))));
  const double r = grid->map.resolution();
  grid->map.Reserve(static_cast<std::size_t>(m), static_cast<std::size_t>(m));
  std::vector<VoxelKey> keys;
  for (std::int64_t i = 0; i < m; ++i) {
    const Eigen::Vector3d p((i % side - side / 2 + 0.5) * r, (i / side - side / 2 + 0.5) * r,
                            0.5 * r);
    if (!grid->map.Insert(static_cast<PointId>(i), p).ok()) std::abort();
    keys.push_back(*grid->map.KeyOf(p));
  }
  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<std::size_t> pick(0, keys.size() - 1);
  for (std::size_t q = 0; q < kNumQueries; ++q) grid->queries.push_back(keys[pick(rng)]);
  cache.emplace_back(m, std::move(grid));
  return *cache.back().second;
}

// Fused information I = I^D · I^F (Eq. 9) of one random occupied voxel: ns/query.
void BM_WeightedQuery(benchmark::State& state) {
  const GridMap& grid = Grid(state.range(0));
  std::size_t k = 0;
  for (auto _ : state) {
    const VoxelKey& key = grid.queries[k++ & (kNumQueries - 1)];
    benchmark::DoNotOptimize(grid.map.Weighted(kCamera, key));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["voxels"] = static_cast<double>(grid.map.num_voxels());
}
BENCHMARK(BM_WeightedQuery)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// S_np of Eq. 12: all voxels within 0.8 m of a random point of a 2e5-point scene.
void BM_ForEachVoxelWithin(benchmark::State& state) {
  const auto& points = ScenePoints(200'000);
  const InformationMap map = BuildMap(points);
  std::mt19937_64 rng(kSeed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::vector<Eigen::Vector3d> centres(1024);
  for (auto& c : centres) c = points[pick(rng)];
  std::size_t k = 0, visited = 0;
  for (auto _ : state) {
    double sum = 0.0;
    map.ForEachVoxelWithin(centres[k++ & 1023], 0.8, [&](const VoxelView& v) {
      sum += map.Weighted(kCamera, v);
      ++visited;
    });
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["voxels_per_query"] =
      static_cast<double>(visited) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ForEachVoxelWithin);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
