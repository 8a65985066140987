// Simulator cost: one 15 Hz camera frame of Sim2 (rough grass; counters: landmarks generated,
// in the frustum and pyramid range, detected, kept) including the 100 Hz robot/gimbal steps in between, the observer alone, and
// a whole 100 m Sim2 run (1496 frames, 99.7 s of simulated time).
//
//   build/release/bench/experiments/vantage_sim_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "vantage/experiments/sim/simulator.h"
#include "vantage/experiments/sim/world_config.h"

namespace vantage::sim {
namespace {

struct Sim2 {
  WorldConfig config;
  std::unique_ptr<World> world;
};

const Sim2& LoadSim2() {
  static const Sim2* sim2 = [] {
    StatusOr<WorldConfig> c =
        LoadWorldConfig(std::string(VANTAGE_SOURCE_DIR) + "/configs/worlds/sim2.yaml");
    if (!c.ok()) {
      std::cerr << c.status().ToString() << "\n";
      std::abort();
    }
    StatusOr<World> w = World::Create(c->world);
    if (!w.ok()) {
      std::cerr << w.status().ToString() << "\n";
      std::abort();
    }
    return new Sim2{std::move(*c), std::make_unique<World>(std::move(*w))};
  }();
  return *sim2;
}

void BM_Sim2Frame(benchmark::State& state) {
  const Sim2& s = LoadSim2();
  std::unique_ptr<Simulator> sim;
  double generated = 0, in_frustum = 0, detected = 0, kept = 0, frames = 0;
  for (auto _ : state) {
    if (!sim || sim->Done()) {
      state.PauseTiming();
      sim = std::make_unique<Simulator>(
          std::move(*Simulator::Create(s.world.get(), s.config.baseline, SimulatorOptions{})));
      state.ResumeTiming();
    }
    StatusOr<SimulatedFrame> f = sim->NextFrame();
    benchmark::DoNotOptimize(f);
    generated += f->observation.summary.generated;
    in_frustum += f->observation.summary.in_frustum;
    detected += f->observation.summary.detected;
    kept += f->observation.summary.kept;
    ++frames;
  }
  state.counters["generated"] = generated / frames;
  state.counters["in_frustum"] = in_frustum / frames;
  state.counters["detected"] = detected / frames;
  state.counters["kept"] = kept / frames;
}
BENCHMARK(BM_Sim2Frame)->Unit(benchmark::kMillisecond);

void BM_ObserveSim2(benchmark::State& state) {
  const Sim2& s = LoadSim2();
  StatusOr<Simulator> sim = Simulator::Create(s.world.get(), s.config.baseline, SimulatorOptions{});
  StatusOr<SimulatedFrame> f = sim->NextFrame();
  for (int k = 0; k < 30; ++k) f = sim->NextFrame();  // a pose 2 s into the run
  int index = 0;
  for (auto _ : state) {
    Observation o = sim->observer().Observe(*s.world, f->T_world_camera, f->twist, index++, 0.0);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_ObserveSim2)->Unit(benchmark::kMillisecond);

void BM_Sim2FullRun(benchmark::State& state) {
  const Sim2& s = LoadSim2();
  double simulated_seconds = 0.0;
  int frames = 0;
  for (auto _ : state) {
    StatusOr<Simulator> sim =
        Simulator::Create(s.world.get(), s.config.baseline, SimulatorOptions{});
    frames = 0;
    while (!sim->Done()) {
      StatusOr<SimulatedFrame> f = sim->NextFrame();
      benchmark::DoNotOptimize(f);
      ++frames;
    }
    simulated_seconds = sim->Duration();
  }
  state.counters["frames"] = frames;
  state.counters["simulated_seconds"] = simulated_seconds;
}
BENCHMARK(BM_Sim2FullRun)->Unit(benchmark::kSecond)->Iterations(1);

void BM_CreateSim2World(benchmark::State& state) {
  const Sim2& s = LoadSim2();
  for (auto _ : state) {
    StatusOr<World> w = World::Create(s.config.world);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_CreateSim2World)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage::sim

BENCHMARK_MAIN();
