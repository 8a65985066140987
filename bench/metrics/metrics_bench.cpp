// Association + APE on TUM fr2/desk: 20957 ground-truth poses vs 2893 estimated poses.
// Files are read once per benchmark, outside the timed loop (I/O is not the metric's cost).
//
//   build/release/bench/metrics/vantage_metrics_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <string>

#include "vantage/metrics/evaluation.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {

struct Fr2Desk {
  StampedTrajectory ref;
  StampedTrajectory est;
  bool ok = false;
};

Fr2Desk LoadFr2Desk(benchmark::State& state) {
  const std::string dir = std::string(VANTAGE_TEST_DATA_DIR) + "/trajectories/";
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(dir + "fr2_desk_groundtruth.txt");
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(dir + "fr2_desk_ORB.txt");
  Fr2Desk data;
  if (!ref.ok() || !est.ok()) {
    state.SkipWithError((!ref.ok() ? ref.status() : est.status()).ToString().c_str());
    return data;
  }
  data.ref = std::move(*ref);
  data.est = std::move(*est);
  data.ok = true;
  return data;
}

void RunApe(benchmark::State& state, AlignmentType alignment) {
  const Fr2Desk data = LoadFr2Desk(state);
  if (!data.ok) return;
  EvaluationOptions options;
  options.alignment.type = alignment;
  std::size_t matched = 0;
  for (auto _ : state) {
    StatusOr<Evaluation> ev =
        EvaluateApe(data.ref, data.est, options, PoseRelation::kTranslationPart);
    if (!ev.ok()) {
      state.SkipWithError(ev.status().ToString().c_str());
      return;
    }
    matched = ev->num_matched;
    benchmark::DoNotOptimize(ev->result.stats.rmse);
  }
  state.counters["ref_poses"] = static_cast<double>(data.ref.size());
  state.counters["est_poses"] = static_cast<double>(data.est.size());
  state.counters["matched"] = static_cast<double>(matched);
}

void BM_Fr2DeskAssociateApe(benchmark::State& state) {
  RunApe(state, AlignmentType::kNone);
}
void BM_Fr2DeskAssociateSe3Ape(benchmark::State& state) {
  RunApe(state, AlignmentType::kSe3);
}
void BM_Fr2DeskAssociateSim3Ape(benchmark::State& state) {
  RunApe(state, AlignmentType::kSim3);
}

void BM_Fr2DeskAssociateOnly(benchmark::State& state) {
  const Fr2Desk data = LoadFr2Desk(state);
  if (!data.ok) return;
  for (auto _ : state) {
    StatusOr<AssociatedTrajectories> a =
        AssociateTrajectories(data.ref, data.est, AssociationOptions{});
    benchmark::DoNotOptimize(a.ok());
  }
}

BENCHMARK(BM_Fr2DeskAssociateApe)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fr2DeskAssociateSe3Ape)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fr2DeskAssociateSim3Ape)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fr2DeskAssociateOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
