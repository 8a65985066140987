// The pieces of one planning step (paper Sec. IV-B/C), each on its own:
//  * BM_SampleGridGain/voxels:N — Eq. 10 sampling + Eq. 12 gain of all (N_AP+1)(N_SP+1) = 209
//    samples of one step (Table I), with a fresh on-demand local grid each time (as a planner's
//    first step of a cycle), on the same one-layer terrain as vantage_planning_bench
//    (terrain_map.h);
//  * BM_PolynomialFit/method/degree:n — Eq. 13-16, one circle's least-squares fit (19 samples,
//    the factorisation shared by all circles is built outside the loop, as the planner does);
//  * BM_BestPoint/method — Eq. 17-18 on one fitted degree-6 circle.
//
//   build/release/bench/planning/vantage_model_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "terrain_map.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/gain.h"
#include "vantage/planning/polynomial.h"
#include "vantage/planning/sampling.h"

namespace vantage {
namespace {

constexpr std::uint64_t kSeed = 42;

const InformationMap& Terrain(long num_voxels) {
  static std::vector<std::pair<long, std::shared_ptr<InformationMap>>> cache;
  for (const auto& [n, map] : cache) {
    if (n == num_voxels) return *map;
  }
  auto map = bench::MakeTerrainMap(num_voxels);
  if (!map) std::abort();
  cache.emplace_back(num_voxels, std::move(map));
  return *cache.back().second;
}

void BM_SampleGridGain(benchmark::State& state) {
  const InformationMap& map = Terrain(state.range(0));
  const SamplingOptions sampling;
  const GainOptions gain;
  const Eigen::Vector3d camera(0.0, 0.0, 1.5);
  // The planners' region: outer circle + d_n + the terrain-height search radius.
  const double radius =
      sampling.max_radius() + gain.neighborhood_radius + gain.surface_search_radius;
  LocalInformation local;
  for (auto _ : state) {
    local.ResetOnDemand(map, camera, radius);
    SampleGrid grid = EvaluateSampleGrid(local, camera, 0.0, 0.0, sampling, gain);
    benchmark::DoNotOptimize(grid.gains.data());
  }
  state.counters["samples"] = sampling.num_circles() * sampling.points_per_circle();
  state.counters["voxels"] = static_cast<double>(map.num_voxels());
}
BENCHMARK(BM_SampleGridGain)
    ->ArgName("voxels")
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMicrosecond);

// A gain profile like Eq. 12's: a bump times the motion factor, plus seeded noise.
std::vector<double> ProfileValues(const std::vector<double>& theta) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> noise(0.0, 0.05);
  std::vector<double> v;
  for (double t : theta) {
    v.push_back(std::exp(-2.0 * (t - 0.7) * (t - 0.7)) * (1.0 - std::abs(t) / std::numbers::pi) +
                noise(rng));
  }
  return v;
}

std::vector<double> SampleAngles() {
  const SamplingOptions sampling;
  std::vector<double> theta;
  for (int j = 0; j < sampling.points_per_circle(); ++j) theta.push_back(sampling.Angle(j));
  return theta;
}

void BM_PolynomialFit(benchmark::State& state, PolynomialFitMethod method) {
  const std::vector<double> theta = SampleAngles();
  const std::vector<double> values = ProfileValues(theta);
  PolynomialFitOptions options;
  options.degree = static_cast<int>(state.range(0));
  options.method = method;
  auto fitter = PolynomialFitter::Create(theta, options);
  if (!fitter.ok()) return state.SkipWithError(fitter.status().ToString().c_str());
  for (auto _ : state) {
    auto f = fitter->Fit(values);
    if (!f.ok()) return state.SkipWithError(f.status().ToString().c_str());
    benchmark::DoNotOptimize(f->Value(0.0));
  }
}
BENCHMARK_CAPTURE(BM_PolynomialFit, qr, PolynomialFitMethod::kScaledQr)
    ->ArgName("degree")
    ->DenseRange(2, 10, 2);
BENCHMARK_CAPTURE(BM_PolynomialFit, normal_equations, PolynomialFitMethod::kNormalEquations)
    ->ArgName("degree")
    ->DenseRange(2, 10, 2);

void BM_BestPoint(benchmark::State& state, BestPointMethod method) {
  const std::vector<double> theta = SampleAngles();
  const std::vector<double> values = ProfileValues(theta);
  auto f = Polynomial1d::Fit(theta, values, {});
  if (!f.ok()) return state.SkipWithError(f.status().ToString().c_str());
  BestPointOptions options;
  options.method = method;
  for (auto _ : state) {
    const BestPoint b = MaximizeOnInterval(*f, -std::numbers::pi, std::numbers::pi, 0.7, options);
    benchmark::DoNotOptimize(b.value);
  }
}
BENCHMARK_CAPTURE(BM_BestPoint, gradient_ascent, BestPointMethod::kGradientAscent);
BENCHMARK_CAPTURE(BM_BestPoint, exact_roots, BestPointMethod::kExactRoots);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
