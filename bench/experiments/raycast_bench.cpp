// Ray caster cost: one 640x480 view of the forward (PAS) camera in Sim2 (rough terrain, water,
// the centre tree in view), one ray per stride x stride block — stride 1 is a full image (the
// future renderer), 8 is world-stats' default. Counter: rays per second.
//
//   build/release/bench/experiments/vantage_raycast_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "vantage/experiments/sim/raycast.h"
#include "vantage/experiments/sim/simulator.h"
#include "vantage/experiments/sim/world_config.h"
#include "vantage/experiments/world_stats.h"

namespace vantage::sim {
namespace {

struct View {
  std::unique_ptr<World> world;
  Eigen::Isometry3d T_world_camera;
};

const View& Sim2View() {
  static const View* view = [] {
    StatusOr<WorldConfig> c =
        LoadWorldConfig(std::string(VANTAGE_SOURCE_DIR) + "/configs/worlds/sim2.yaml");
    if (!c.ok()) {
      std::cerr << c.status().ToString() << "\n";
      std::abort();
    }
    WorldOptions o = c->world;
    o.grass.keypoint_density = o.textureless.keypoint_density = 0.0;
    for (ObjectSpec& s : o.objects) s.model.keypoint_density = 0.0;
    StatusOr<World> w = World::Create(o);
    if (!w.ok()) std::abort();
    auto world = std::make_unique<World>(std::move(*w));
    // The PAS camera 10 s into the run.
    StatusOr<Simulator> sim = Simulator::Create(world.get(), c->baseline, SimulatorOptions{});
    if (!sim.ok()) std::abort();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i <= 150; ++i) T = sim->NextFrame()->T_world_camera;
    return new View{std::move(world), T};
  }();
  return *view;
}

void BM_RaycastView(benchmark::State& state) {
  const View& v = Sim2View();
  const RayCaster caster(*v.world);
  const CameraIntrinsics cam;
  const int stride = static_cast<int>(state.range(0));
  const double rays = std::ceil(640.0 / stride) * std::ceil(480.0 / stride);
  for (auto _ : state) {
    ImageShares s = ComputeImageShares(caster, cam, v.T_world_camera, stride);
    benchmark::DoNotOptimize(s);
  }
  state.counters["rays"] = rays;
  state.counters["rays_per_second"] =
      benchmark::Counter(rays * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RaycastView)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage::sim

BENCHMARK_MAIN();
