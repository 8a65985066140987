#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vantage/experiments/sim/simulator.h"
#include "vantage/experiments/sim/world_config.h"

namespace vantage::sim {
namespace {

// ORB-SLAM2's Tracking::StereoInitialization (RGB-D too) needs more keypoints than this.
constexpr double kOrbSlam2InitialisationFeatures = 500.0;

struct Scenario {
  WorldConfig config;
  World world;
};

Scenario Load(const std::string& name) {
  StatusOr<WorldConfig> c =
      LoadWorldConfig(std::string(VANTAGE_SOURCE_DIR) + "/configs/worlds/" + name);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  StatusOr<World> w = World::Create(c->world);
  EXPECT_TRUE(w.ok());
  return {std::move(*c), std::move(*w)};
}

TEST(SimSimulator, SameSeedGivesBitIdenticalFramesAndPoses) {
  const Scenario sc = Load("sim2.yaml");
  SimulatorOptions o;
  o.seed = 17;
  StatusOr<Simulator> a = Simulator::Create(&sc.world, sc.config.baseline, o);
  StatusOr<Simulator> b = Simulator::Create(&sc.world, sc.config.baseline, o);
  o.seed = 18;
  StatusOr<Simulator> c = Simulator::Create(&sc.world, sc.config.baseline, o);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  bool any_difference_to_c = false;
  for (int k = 0; k < 40; ++k) {
    if (k == 20) {  // a gimbal command mid-run, applied identically
      a->CommandGimbal(0.6, 0.3);
      b->CommandGimbal(0.6, 0.3);
      c->CommandGimbal(0.6, 0.3);
    }
    StatusOr<SimulatedFrame> fa = a->NextFrame(), fb = b->NextFrame(), fc = c->NextFrame();
    ASSERT_TRUE(fa.ok() && fb.ok() && fc.ok());
    const Frame& x = fa->observation.frame;
    const Frame& y = fb->observation.frame;
    ASSERT_EQ(x.features.size(), y.features.size());
    if (k < 20) {  // not during the slew (motion blur)
      EXPECT_GT(x.features.size(), 30u);
    }
    for (std::size_t i = 0; i < x.features.size(); ++i) {
      EXPECT_EQ(x.features[i].descriptor, y.features[i].descriptor);
      EXPECT_EQ(x.features[i].pixel, y.features[i].pixel);
      EXPECT_EQ(x.features[i].depth, y.features[i].depth);
    }
    EXPECT_EQ(x.gimbal_yaw, y.gimbal_yaw);
    EXPECT_EQ(x.gimbal_pitch, y.gimbal_pitch);
    EXPECT_EQ(fa->T_world_camera.matrix(), fb->T_world_camera.matrix());
    any_difference_to_c = any_difference_to_c ||
                          fc->observation.frame.features.size() != x.features.size() ||
                          fc->T_world_camera.matrix() != fa->T_world_camera.matrix();
  }
  EXPECT_TRUE(any_difference_to_c);
}

TEST(SimSimulator, FrameTimesCountAndGimbalFollowsCommands) {
  const Scenario sc = Load("mapping_eval.yaml");
  SimulatorOptions o;
  StatusOr<Simulator> sim = Simulator::Create(&sc.world, sc.config.baseline, o);
  ASSERT_TRUE(sim.ok());
  int frames = 0;
  sim->CommandGimbal(0.8, 0.25);
  double last_yaw = 0.0;
  while (!sim->Done()) {
    StatusOr<SimulatedFrame> f = sim->NextFrame();
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->observation.frame.index, frames);
    EXPECT_DOUBLE_EQ(f->observation.frame.time, frames / 15.0);
    // Ground truth consistency: camera = base * mount * gimbal.
    const Eigen::Isometry3d expected = Gimbal::CameraPose(
        f->T_world_base, sim->gimbal().MountPose(), f->gimbal.yaw, f->gimbal.pitch);
    EXPECT_NEAR((expected.matrix() - f->T_world_camera.matrix()).norm(), 0.0, 1e-12);
    // The encoder reports the joint angle quantised to 2π / 2^14.
    const double step = 2.0 * std::numbers::pi / 16384.0;
    EXPECT_NEAR(f->observation.frame.gimbal_yaw, f->gimbal.yaw, 0.5 * step + 1e-12);
    EXPECT_NEAR(std::remainder(f->observation.frame.gimbal_yaw / step, 1.0), 0.0, 1e-9);
    last_yaw = f->gimbal.yaw;
    ++frames;
  }
  EXPECT_EQ(frames, 91);  // t = 0, 1/15, ..., 6 s
  EXPECT_NEAR(last_yaw, 0.8, 1e-6);
  EXPECT_FALSE(sim->NextFrame().ok());
}

TEST(SimSimulator, StabilisationReducesCameraPitchSwingOnRoughTerrain) {
  const Scenario sc = Load("sim2.yaml");
  auto swing = [&](bool stabilize) {
    SimulatorOptions o;
    o.gimbal.stabilize_pitch = stabilize;
    o.observer.max_features = 10;  // poses only
    StatusOr<Simulator> sim = Simulator::Create(&sc.world, sc.config.baseline, o);
    EXPECT_TRUE(sim.ok());
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int k = 0; k < 300; ++k) {
      StatusOr<SimulatedFrame> f = sim->NextFrame();
      const double elevation = std::asin(f->T_world_camera.linear().col(2).z());
      if (k < 15) continue;
      sum += elevation;
      sum2 += elevation * elevation;
      ++n;
    }
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  const double off = swing(false), on = swing(true);
  EXPECT_GT(off, 0.01);  // the rough terrain swings a body-fixed camera by > 0.5°
  EXPECT_LT(on, 0.25 * off);
}

// Mean features per frame over the first `frames` frames with a fixed gimbal command.
double MeanFeatures(const Scenario& sc, const Polyline& path, double yaw, int frames) {
  SimulatorOptions o;
  o.initial_yaw = yaw;
  StatusOr<Simulator> sim = Simulator::Create(&sc.world, path, o);
  EXPECT_TRUE(sim.ok());
  double total = 0.0;
  int n = 0;
  for (; n < frames && !sim->Done(); ++n)
    total += static_cast<double>(sim->NextFrame()->observation.frame.features.size());
  return total / n;
}

// The worlds reproduce the paper's premises where a fixed camera's keypoint count can show
// them: in the mapping evaluation a camera turned left (grass) sees far more than one turned
// right (textureless ground), too few there to initialise. Sim1's premise (the inward offset
// sees more water, WorldStats.Sim1WaterShareGrowsAsTheOffsetDecreases) no longer shows in the
// count: ORB's budget binds on grass, so the forward views of both offsets, at most a third
// water, fill it alike (calibrated against the image backend, docs/slam.md); the counts are
// recorded, and both must stay near the budget.
TEST(SimSimulator, PaperWorldsHaveTheirFeatureAsymmetry) {
  const Scenario s1 = Load("sim1.yaml");
  StatusOr<Polyline> inner = s1.config.TrajectoryWithOffset(-0.6);
  StatusOr<Polyline> outer = s1.config.TrajectoryWithOffset(0.6);
  ASSERT_TRUE(inner.ok() && outer.ok());
  const double near_pools = MeanFeatures(s1, *inner, 0.0, 150);
  const double near_grass = MeanFeatures(s1, *outer, 0.0, 150);
  RecordProperty("sim1_features_inner", std::to_string(near_pools));
  RecordProperty("sim1_features_outer", std::to_string(near_grass));
  const double budget = ObserverOptions{}.max_features;
  EXPECT_GT(std::min(near_pools, near_grass), 0.8 * budget) << near_pools << " vs " << near_grass;

  const Scenario me = Load("mapping_eval.yaml");
  const double left = MeanFeatures(me, me.config.baseline, 0.6, 60);
  const double right = MeanFeatures(me, me.config.baseline, -0.6, 60);
  RecordProperty("mapping_features_left", std::to_string(left));
  RecordProperty("mapping_features_right", std::to_string(right));
  EXPECT_GT(left, 5.0 * right) << left << " vs " << right;
  // Under a fifth of ORB-SLAM2's 500 keypoints for initialisation (the grass ahead at the
  // image's left edge gives most of these).
  EXPECT_LT(right, 0.2 * kOrbSlam2InitialisationFeatures);
}

TEST(SimSimulator, RejectsPathsOutsideTheWorld) {
  const Scenario sc = Load("mapping_eval.yaml");
  StatusOr<Polyline> far = Polyline::Create({{0, 0}, {40, 0}}, false);
  ASSERT_TRUE(far.ok());
  StatusOr<Simulator> sim = Simulator::Create(&sc.world, *far, SimulatorOptions{});
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.status().message().find("leaves the world bounds"), std::string::npos);
  SimulatorOptions bad;
  bad.camera_rate = 0.0;
  sim = Simulator::Create(&sc.world, sc.config.baseline, bad);
  ASSERT_FALSE(sim.ok());
  EXPECT_EQ(sim.status().message(), "simulator: key 'camera.rate' = 0 is out of range [1, 100]");
  // Within the key's range but above the gimbal's control rate of this struct.
  bad = SimulatorOptions{};
  bad.gimbal.control_rate = 50.0;
  bad.camera_rate = 60.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "key 'camera.rate' = 60: must not exceed the gimbal's control rate (one frame "
                 "per step)");
  bad = SimulatorOptions{};
  bad.robot.wheelbase = -1.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "RobotOptions::wheelbase and track_width must be finite and > 0");
}

}  // namespace
}  // namespace vantage::sim
