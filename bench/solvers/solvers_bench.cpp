// Time per solve of each solver on the IGLOV-shaped receding-horizon problem (L = 6 angle
// blocks, paper Eq. 20-22; tests/solvers/test_problems.h), started from the single-step best
// points as in the paper. Counters: final objective, evaluations, solver_iterations.
//   vantage_solvers_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "test_problems.h"
#include "vantage/solvers/logging.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

void BM_SolveIglovHorizon(benchmark::State& state, const std::string& name,
                          const SolverParams& params) {
  const testing::IglovHorizon h = testing::MakeIglovHorizon(6);
  StatusOr<std::unique_ptr<Solver>> solver = CreateSolver(name, params);
  if (!solver.ok()) {
    state.SkipWithError(solver.status().ToString().c_str());
    return;
  }
  SolverSummary summary;
  for (auto _ : state) {
    std::vector<double> x = h.single_step_best;
    summary = (*solver)->Solve(h.graph, x);
    benchmark::DoNotOptimize(x.data());
  }
  if (!summary.IsUsable()) state.SkipWithError(summary.BriefReport().c_str());
  state.counters["final_objective"] = summary.final_objective;
  state.counters["initial_objective"] = summary.initial_objective;
  state.counters["evaluations"] = summary.evaluations;
  state.counters["solver_iterations"] = summary.iterations;
}

void RegisterAll() {
  std::vector<std::pair<std::string, SolverParams>> configs;
  for (const std::string& name : SolverNames()) configs.emplace_back(name, SolverParams{});
  configs.emplace_back("gd", SolverParams{{"max_iterations", "5000"}});
  configs.emplace_back("ceres-lbfgs", SolverParams{{"direction", "bfgs"}});
  configs.emplace_back("ceres-lbfgs", SolverParams{{"direction", "ncg"}});
  configs.emplace_back("ceres-lm", SolverParams{{"trust_region", "dogleg"}});
  for (const char* alg : {"LD_SLSQP", "LD_MMA", "LN_BOBYQA", "LN_COBYLA", "GN_DIRECT_L"}) {
    configs.emplace_back(std::string("nlopt:") + alg, SolverParams{});
  }
  for (const auto& [name, params] : configs) {
    std::string label = "SolveIglovHorizonL6/" + name;
    for (const auto& [k, v] : params) label += "/" + k + "=" + v;
    benchmark::RegisterBenchmark(label.c_str(), BM_SolveIglovHorizon, name, params)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  vantage::InitLogging(argv[0]);
  vantage::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
