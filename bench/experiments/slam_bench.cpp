// ProcessFrame cost on typical frames of a synthetic ground world: tracking only, and
// tracking + keyframe insertion + local bundle adjustment on every frame.
//
//   build/release/bench/experiments/vantage_slam_bench --benchmark_format=json

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "slam_synthetic_world.h"
#include "vantage/experiments/slam/rgbd_slam.h"
#include "vantage/solvers/logging.h"

namespace vantage {
namespace {

constexpr double kFramePeriod = 1.0 / 15.0;  // [s]
constexpr double kSpeed = 1.0;               // [m/s]
constexpr int kSequenceFrames = 120;         // frames rendered per density
constexpr double kHeight = 1.0;              // [m]
constexpr double kPitch = 0.5;               // [rad]

const slam_test::SyntheticRun& Sequence(double density) {
  static std::vector<std::pair<double, std::unique_ptr<slam_test::SyntheticRun>>> cache;
  for (const auto& [d, run] : cache) {
    if (d == density) return *run;
  }
  const auto landmarks = slam_test::MakeGroundLandmarks({{-2.0, 16.0, -9.0, 9.0, density}},
                                                        /*height_jitter=*/0.15, /*seed=*/1);
  slam_test::RenderNoise noise;
  noise.pixel_sigma = 0.5;
  noise.depth_sigma_coefficient = 1.425e-3;
  noise.wrong_association_fraction = 0.02;
  auto run = std::make_unique<slam_test::SyntheticRun>(slam_test::RenderRun(
      landmarks, CameraIntrinsics{},
      slam_test::ForwardDrive(kSequenceFrames, kSpeed * kFramePeriod, kHeight, kPitch), noise,
      kFramePeriod, 2));
  cache.emplace_back(density, std::move(run));
  return *cache.back().second;
}

// range(0): landmark density [1/m²]; range(1): 1 = keyframe + BA on every frame, 0 = never
// (after the first), 2 = the default keyframe policy.
// range(2): local BA window size (keyframes).
void BM_ProcessFrame(benchmark::State& state) {
  const slam_test::SyntheticRun& run = Sequence(static_cast<double>(state.range(0)));
  SlamOptions options;
  options.ba_window_size = static_cast<int>(state.range(2));
  options.initial_pose = run.true_poses.front();
  if (state.range(1) == 0) {
    options.keyframe_min_inliers = 0;
    options.keyframe_tracked_ratio = 0.0;
    options.keyframe_max_translation = 1e9;
    options.keyframe_max_rotation = 1e9;
    options.keyframe_max_interval = 1 << 30;
  } else if (state.range(1) == 1) {
    options.keyframe_max_interval = 1;
    options.keyframe_min_interval = 1;
  }
  // Without keyframes the map is only the first frame's: restart before the camera leaves it.
  constexpr std::size_t kTrackingOnlyFrames = 15;
  const std::size_t sequence_end =
      state.range(1) == 0 ? std::min(kTrackingOnlyFrames, run.frames.size()) : run.frames.size();
  std::unique_ptr<RgbdSlam> slam;
  std::size_t next = sequence_end;
  double features = 0.0;
  double keyframes = 0.0;
  double frames = 0.0;
  for (auto _ : state) {
    if (next == sequence_end) {
      state.PauseTiming();
      slam = std::make_unique<RgbdSlam>(options, CameraIntrinsics{});
      const bool initialised = slam->ProcessFrame(run.frames[0]).ok();
      next = 1;
      state.ResumeTiming();
      if (!initialised) {
        state.SkipWithError("initialisation failed");
        break;
      }
    }
    StatusOr<TrackResult> r = slam->ProcessFrame(run.frames[next++]);
    if (!r.ok() || r->status != TrackStatus::kOk) {
      state.SkipWithError("tracking failed");
      break;
    }
    features += r->num_features;
    keyframes += r->is_keyframe;
    frames += 1.0;
    benchmark::DoNotOptimize(r->pose);
  }
  state.counters["features"] = benchmark::Counter(features / std::max(frames, 1.0));
  state.counters["keyframe_share"] = benchmark::Counter(keyframes / std::max(frames, 1.0));
}
BENCHMARK(BM_ProcessFrame)
    ->ArgsProduct({{10, 20, 40}, {0, 1, 2}, {SlamOptions{}.ba_window_size}})
    ->ArgNames({"density", "keyframes", "window"})
    ->Unit(benchmark::kMillisecond);
// The window-size trade-off on the typical (~800 features) frame.
BENCHMARK(BM_ProcessFrame)
    ->ArgsProduct({{20}, {1, 2}, {3, 7}})
    ->ArgNames({"density", "keyframes", "window"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  vantage::InitLogging(argv[0]);  // glog, which Ceres logs through
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
