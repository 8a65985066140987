// Full planning cycle of iglov (Table I parameters) and of the baselines rsdt, mst, usv on
// generated terrain maps of 1e4, 1e5 and 1e6 occupied voxels.
//
//   build/release/bench/planning/vantage_planning_bench --benchmark_format=json
//
// Map: one layer of 0.4 m voxels on a square around the robot (side √N voxels), each voxel
// holding 1..4 points (seeded), so I^D varies; the robot sits at the centre, drives along +x
// and sees its next 6 positions 0.3 m apart.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "vantage/map/information_map.h"
#include "vantage/planning/planners.h"
#include "vantage/solvers/logging.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

constexpr std::uint64_t kMapSeed = 42;
constexpr int kMaxPointsPerVoxel = 4;
constexpr double kStepLength = 0.3;  // [m] between predicted positions
constexpr int kHorizon = 6;

std::shared_ptr<InformationMap> MakeTerrain(long num_voxels) {
  auto map = InformationMap::Create({});
  if (!map.ok()) return nullptr;
  const double res = map->resolution();
  const long side = static_cast<long>(std::llround(std::sqrt(static_cast<double>(num_voxels))));
  std::mt19937_64 rng(kMapSeed);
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

PlanningInput Input(const InformationMap* map) {
  PlanningInput in;
  in.map = map;
  for (int t = 1; t <= kHorizon; ++t) in.future_base_positions.emplace_back(kStepLength * t, 0, 0);
  in.base_velocity = {3.0, 0.0, 0.0};
  return in;
}

void RunPlanner(benchmark::State& state, std::shared_ptr<InformationMap> map,
                std::unique_ptr<Planner> planner) {
  const PlanningInput in = Input(map.get());
  PlanStatus status = PlanStatus::kFailed;
  for (auto _ : state) {
    PlanResult r = planner->Plan(in);
    status = r.status;
    benchmark::DoNotOptimize(r);
  }
  if (status != PlanStatus::kOk) state.SkipWithError(PlanStatusName(status));
  state.counters["voxels"] = static_cast<double>(map->num_voxels());
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  using namespace vantage;
  InitLogging(argv[0]);
  benchmark::Initialize(&argc, argv);
  for (long n : {10000L, 100000L, 1000000L}) {
    std::shared_ptr<InformationMap> map = MakeTerrain(n);
    if (!map) return 1;
    const std::string suffix = "/voxels:" + std::to_string(n);
    for (const char* solver : {"gd", "nlopt-lbfgs"}) {
      benchmark::RegisterBenchmark((std::string("iglov-") + solver + suffix).c_str(),
                                   [map, solver](benchmark::State& s) {
                                     auto sv = CreateSolver(solver);
                                     if (!sv.ok())
                                       return s.SkipWithError(sv.status().ToString().c_str());
                                     auto p = CreateIglovPlanner({}, std::move(*sv));
                                     if (!p.ok())
                                       return s.SkipWithError(p.status().ToString().c_str());
                                     RunPlanner(s, map, std::move(*p));
                                   })
          ->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("rsdt" + suffix).c_str(), [map](benchmark::State& s) {
      RunPlanner(s, map, std::move(*CreateRsdtPlanner({})));
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("mst" + suffix).c_str(), [map](benchmark::State& s) {
      RunPlanner(s, map, std::move(*CreateMstPlanner({})));
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("usv" + suffix).c_str(), [map](benchmark::State& s) {
      RunPlanner(s, map, std::move(*CreateUsvPlanner({})));
    })->Unit(benchmark::kMicrosecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
