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

#include "terrain_map.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/planners.h"
#include "vantage/solvers/logging.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

constexpr double kStepLength = 0.3;  // [m] between predicted positions
constexpr int kHorizon = 6;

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
  if (status != PlanStatus::kOk) state.SkipWithError(std::string(vantage::Name(status)).c_str());
  state.counters["voxels"] = static_cast<double>(map->num_voxels());
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  using namespace vantage;
  InitLogging(argv[0]);
  benchmark::Initialize(&argc, argv);
  for (long n : {10000L, 100000L, 1000000L}) {
    std::shared_ptr<InformationMap> map = bench::MakeTerrainMap(n);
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
