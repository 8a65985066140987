// ProcessFrame cost of the RGB-D SLAM on a synthetic ground world (~1000 features per frame
// at the default density), split into tracking-only frames and keyframe frames (tracking +
// keyframe insertion + point culling + local BA), and the average over the run.
//
//   build/release/bench/experiments/vantage_slam_bench --benchmark_format=json
//
// One benchmark iteration processes a whole sequence with a fresh estimator; the counters
// are per frame, in thread CPU time (the machine may be shared). Budget: a 1500-frame closed-loop run at ≥ 5× real time at 15 Hz for
// simulator + SLAM + planner together leaves the SLAM well under ~8 ms per frame.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>
#include <vector>

#include "slam_synthetic_world.h"
#include "vantage/experiments/slam/rgbd_slam.h"
#include "vantage/solvers/logging.h"

namespace vantage {
namespace {

constexpr double kFramePeriod = 1.0 / 15.0;  // [s]
constexpr double kSpeed = 1.0;               // [m/s]
constexpr int kSequenceFrames = 150;         // frames rendered per density (10 s)
constexpr double kHeight = 1.0;              // [m]
constexpr double kPitch = 0.5;               // [rad]

const slam_test::SyntheticRun& Sequence(double density) {
  static std::vector<std::pair<double, std::unique_ptr<slam_test::SyntheticRun>>> cache;
  for (const auto& [d, run] : cache) {
    if (d == density) return *run;
  }
  const auto landmarks = slam_test::MakeGroundLandmarks({{-2.0, 20.0, -9.0, 9.0, density}},
                                                        /*height_jitter=*/0.15, /*seed=*/1);
  slam_test::RenderNoise noise;
  noise.pixel_sigma = 0.5;
  noise.depth_sigma_coefficient = 1.425e-3;
  noise.outlier_fraction = 0.02;
  auto run = std::make_unique<slam_test::SyntheticRun>(slam_test::RenderRun(
      landmarks, CameraIntrinsics{},
      slam_test::ForwardDrive(kSequenceFrames, kSpeed * kFramePeriod, kHeight, kPitch), noise,
      kFramePeriod, 2));
  cache.emplace_back(density, std::move(run));
  return *cache.back().second;
}

// CPU time of this thread: the machine may be shared, and the SLAM runs on one thread.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// range(0): landmark density [1/m²]; range(1): SlamOptions::ba_max_local_keyframes;
// range(2): SlamOptions::ba_max_fixed_keyframes; range(3): ba_refine_iterations.
void BM_SlamSequence(benchmark::State& state) {
  const slam_test::SyntheticRun& run = Sequence(static_cast<double>(state.range(0)));
  SlamOptions options;
  options.ba_max_local_keyframes = static_cast<int>(state.range(1));
  options.ba_max_fixed_keyframes = static_cast<int>(state.range(2));
  options.ba_refine_iterations = static_cast<int>(state.range(3));
  options.initial_pose = run.true_poses.front();
  double tracking_s = 0.0, keyframe_s = 0.0;
  double tracking_frames = 0.0, keyframe_frames = 0.0, features = 0.0;
  for (auto _ : state) {
    RgbdSlam slam(options, CameraIntrinsics{});
    for (const Frame& frame : run.frames) {
      const double start = ThreadCpuSeconds();
      StatusOr<TrackResult> r = slam.ProcessFrame(frame);
      const double seconds = ThreadCpuSeconds() - start;
      if (!r.ok() || r->status != TrackStatus::kOk) {
        state.SkipWithError("tracking failed");
        return;
      }
      features += r->num_features;
      if (r->is_keyframe) {
        keyframe_s += seconds;
        keyframe_frames += 1.0;
      } else {
        tracking_s += seconds;
        tracking_frames += 1.0;
      }
      benchmark::DoNotOptimize(r->pose);
    }
  }
  const double frames = tracking_frames + keyframe_frames;
  state.counters["features"] = features / std::max(frames, 1.0);
  state.counters["keyframe_share"] = keyframe_frames / std::max(frames, 1.0);
  state.counters["tracking_ms"] = 1e3 * tracking_s / std::max(tracking_frames, 1.0);
  state.counters["keyframe_ms"] = 1e3 * keyframe_s / std::max(keyframe_frames, 1.0);
  state.counters["average_ms"] = 1e3 * (tracking_s + keyframe_s) / std::max(frames, 1.0);
}
const SlamOptions kDefaults;
BENCHMARK(BM_SlamSequence)
    ->ArgsProduct({{15, 30, 60},
                   {kDefaults.ba_max_local_keyframes},
                   {kDefaults.ba_max_fixed_keyframes},
                   {kDefaults.ba_refine_iterations}})
    ->ArgNames({"density", "ba_local", "ba_fixed", "ba_refine"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
// The local-BA size trade-off on the typical (1000 features) frame.
BENCHMARK(BM_SlamSequence)
    ->ArgsProduct({{30}, {3, 5, 10}, {2, 5}, {5, 10}})
    ->ArgNames({"density", "ba_local", "ba_fixed", "ba_refine"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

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
