// world-stats: image shares against hand computations, and the shipped worlds against the
// targets stated in their YAML comments (configs/worlds/sim1.yaml, sim2.yaml).
#include "vantage/experiments/world_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <numbers>

namespace vantage {
namespace {

using sim::SurfaceClass;

sim::WorldConfig LoadWorld(const std::string& name) {
  StatusOr<sim::WorldConfig> c =
      sim::LoadWorldConfig(std::string(VANTAGE_SOURCE_DIR) + "/configs/worlds/" + name);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(*c);
}

WorldStats Stats(const sim::WorldConfig& c, double offset, double yaw = 0.0, int stride = 16) {
  WorldStatsOptions o;
  o.offset = offset;
  o.yaw = yaw;
  o.stride = stride;
  StatusOr<WorldStats> s = ComputeWorldStats(c, o);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return std::move(*s);
}

// Camera at height h looking straight down (optical z = -world z, x right = world x).
Eigen::Isometry3d DownwardCamera(double h) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, -1, 0);
  R.col(2) = Eigen::Vector3d(0, 0, -1);
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0, 0, h);
  return T;
}

TEST(WorldStats, DownwardCameraOverADiscSeesTheAreaRatio) {
  sim::WorldOptions o;
  o.grass.keypoint_density = o.textureless.keypoint_density = 0.0;
  sim::Region pool;
  pool.surface = SurfaceClass::kWater;
  pool.disc = sim::Disc{Eigen::Vector2d(0.2, -0.1), 0.5};
  o.regions = {pool};
  StatusOr<sim::World> w = sim::World::Create(o);
  ASSERT_TRUE(w.ok());
  const sim::RayCaster caster(*w);
  const CameraIntrinsics cam;  // 640x480, fx 465.6, fy 625.2
  // From h = 2 m the footprint is 2 h cx / fx by 2 h cy / fy; the disc lies inside it.
  const double h = 2.0;
  const double footprint = (2 * h * 320.0 / 465.6) * (2 * h * 240.0 / 625.2);  // 4.2216 m^2
  const double expected = std::numbers::pi * 0.25 / footprint;                 // 0.18604
  for (int stride : {1, 2, 4}) {
    const ImageShares s = ComputeImageShares(caster, cam, DownwardCamera(h), stride);
    EXPECT_NEAR(s[ImageClass::kWater], expected, 0.004 * stride) << stride;
    EXPECT_NEAR(s[ImageClass::kGrass], 1.0 - expected, 0.004 * stride) << stride;
    EXPECT_DOUBLE_EQ(s[ImageClass::kOutOfRange], 0.0);
    EXPECT_NEAR(s.Sum(), 1.0, 1e-12);
  }
  // The sensor range (10 m depth) below the camera height: nothing in range.
  const ImageShares high = ComputeImageShares(caster, cam, DownwardCamera(10.5), 8);
  EXPECT_DOUBLE_EQ(high[ImageClass::kOutOfRange], 1.0);
  // A stride that does not divide the image (7 px): the partial blocks still sum to 1.
  EXPECT_NEAR(ComputeImageShares(caster, cam, DownwardCamera(h), 7).Sum(), 1.0, 1e-12);
}

// Mapping evaluation: the camera 0.7 m above y = 0 looks along the grass/textureless border,
// which projects onto the image's centre column. Ground deeper than 10 m starts where
// 10 (y cos p + sin p) = 0.7 (y = (v - cy) / fy, depression p = 0.2): v* = 157.9, so the top
// 157.9 / 480 = 32.9 % is out of range and each ground class takes half of the rest, 33.55 %.
TEST(WorldStats, MappingEvalSplitsTheGroundInHalves) {
  const WorldStats s = Stats(LoadWorld("mapping_eval.yaml"), 0.0, 0.0, 4);
  ASSERT_GT(s.frames.size(), 80u);
  const double v_star = 240.0 + 625.2 * (0.07 - std::sin(0.2)) / std::cos(0.2);
  const double oor = v_star / 480.0;
  const WorldStatsSummary& m = s.summary;
  EXPECT_NEAR(m.classes[static_cast<int>(ImageClass::kOutOfRange)].mean, oor, 0.01);
  EXPECT_NEAR(m.classes[static_cast<int>(ImageClass::kGrass)].mean, 0.5 * (1 - oor), 0.01);
  EXPECT_NEAR(m.classes[static_cast<int>(ImageClass::kTextureless)].mean, 0.5 * (1 - oor), 0.01);
  EXPECT_DOUBLE_EQ(m.classes[static_cast<int>(ImageClass::kWater)].max, 0.0);
  // Turned left (yaw +pi/2) the camera sees grass only; right, textureless only.
  const WorldStats left = Stats(LoadWorld("mapping_eval.yaml"), 0.0, std::numbers::pi / 2);
  EXPECT_NEAR(left.summary.classes[static_cast<int>(ImageClass::kGrass)].min, 1 - oor, 0.01);
  const WorldStats right = Stats(LoadWorld("mapping_eval.yaml"), 0.0, -std::numbers::pi / 2);
  EXPECT_NEAR(right.summary.classes[static_cast<int>(ImageClass::kGrass)].max, 0.0, 1e-12);
}

TEST(WorldStats, SharesOfEveryFrameSumToOne) {
  for (const char* name : {"sim1.yaml", "sim2.yaml", "mapping_eval.yaml"}) {
    const WorldStats s = Stats(LoadWorld(name), 0.0);
    ASSERT_FALSE(s.frames.empty());
    for (const WorldStatsFrame& f : s.frames) {
      ASSERT_NEAR(f.shares.Sum(), 1.0, 1e-12) << name << " frame " << f.index;
      for (double v : f.shares.share) ASSERT_GE(v, 0.0);
    }
    // 15 Hz at 1 m/s: one frame per 1/15 m of path.
    EXPECT_NEAR(static_cast<double>(s.frames.size()), 15.0 * s.summary.path_length, 2.0) << name;
  }
}

// Target (configs/worlds/sim1.yaml): the mean water share of the forward camera rises with
// every 0.3 m step of Δ towards the pools, by at least 2 percentage points, and reaches 20 %
// at Δ = -0.6.
TEST(WorldStats, Sim1WaterShareGrowsAsTheOffsetDecreases) {
  const sim::WorldConfig c = LoadWorld("sim1.yaml");
  ASSERT_EQ(c.offsets, (std::vector<double>{0.6, 0.3, 0.0, -0.3, -0.6}));
  double previous = -1.0;
  for (double d : c.offsets) {
    const double water = Stats(c, d).summary.classes[static_cast<int>(ImageClass::kWater)].mean;
    RecordProperty("sim1_water_mean_" + std::to_string(d), std::to_string(water));
    if (previous >= 0.0) {
      EXPECT_GE(water, previous + 0.02) << "offset " << d;
    }
    previous = water;
  }
  EXPECT_GE(previous, 0.20);
  // Turned outwards (right, yaw -pi/2) the camera finds grass in every frame.
  const WorldStats right = Stats(c, -0.6, -std::numbers::pi / 2);
  EXPECT_GE(right.summary.classes[static_cast<int>(ImageClass::kGrass)].min, 0.3);
}

// Target (configs/worlds/sim2.yaml): water fills at least half of the forward camera's image in
// at least 15 % of the frames, while a camera turned to either side still has >= 10 % grass in
// every frame.
TEST(WorldStats, Sim2WaterFillsTheForwardViewButNotTheSideViews) {
  const sim::WorldConfig c = LoadWorld("sim2.yaml");
  const WorldStats fwd = Stats(c, 0.0);
  RecordProperty("sim2_frames_water_above_half", std::to_string(fwd.summary.frames_water_above));
  EXPECT_GE(fwd.summary.frames_water_above, 0.15);
  EXPECT_GE(fwd.summary.classes[static_cast<int>(ImageClass::kWater)].max, 0.5);
  for (double yaw : {std::numbers::pi / 2, -std::numbers::pi / 2}) {
    const WorldStats side = Stats(c, 0.0, yaw);
    EXPECT_GE(side.summary.classes[static_cast<int>(ImageClass::kGrass)].min, 0.10) << yaw;
    EXPECT_EQ(side.summary.frames_without_grass, 0.0) << yaw;
  }
}

TEST(WorldStats, TheV1WorldsStayLoadable) {
  // The worlds before issue 11 are kept by name (old results reproducible).
  for (const char* name : {"sim1_v1.yaml", "sim2_v1.yaml"}) {
    const WorldStats s = Stats(LoadWorld(name), 0.0, 0.0, 32);
    EXPECT_GT(s.frames.size(), 1000u) << name;
  }
}

TEST(WorldStats, BadOptionsAreClearErrors) {
  const sim::WorldConfig c = LoadWorld("sim1.yaml");
  WorldStatsOptions o;
  o.offset = std::nan("");
  StatusOr<WorldStats> s = ComputeWorldStats(c, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("offset must be finite"), std::string::npos);
  o.offset = 0.0;
  o.stride = 0;
  EXPECT_FALSE(ComputeWorldStats(c, o).ok());
  // Sim1's corners have a 2.5 m radius: an inward offset of 3 m folds the loop.
  o.stride = 8;
  o.offset = -3.0;
  s = ComputeWorldStats(c, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("offset -3.000 m folds the trajectory"), std::string::npos)
      << s.status().message();
  o.offset = -2.0;  // within the corner radius: fine
  EXPECT_TRUE(ComputeWorldStats(c, o).ok());
  // An offset that moves the path out of the world bounds names the file and the offset.
  const sim::WorldConfig me = LoadWorld("mapping_eval.yaml");
  WorldStatsOptions far;
  far.offset = 4.0;
  sim::WorldConfig narrow = me;
  narrow.world.bounds_max.y() = 2.0;
  s = ComputeWorldStats(narrow, far);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("mapping_eval.yaml: offset 4.000 m"), std::string::npos)
      << s.status().message();
}

TEST(WorldStats, CsvHasOneRowPerFrame) {
  const WorldStats s = Stats(LoadWorld("mapping_eval.yaml"), 0.0, 0.0, 32);
  const std::string csv = WorldStatsCsv(s);
  EXPECT_EQ(csv.rfind("frame,time,arc_length,x,y,z,heading,water,grass,textureless,object,"
                      "out_of_range\n",
                      0),
            0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            s.frames.size() + 1);
}

// The JSON summary read back with an independent parser: every field equals the struct's
// value exactly (numbers are written so that they read back to the same double).
TEST(WorldStats, JsonReadsBackToTheSummary) {
  const WorldStats s = Stats(LoadWorld("mapping_eval.yaml"), 0.25, 0.1, 32);
  const WorldStatsSummary& m = s.summary;
  const nlohmann::json j = nlohmann::json::parse(WorldStatsJson(s));
  EXPECT_EQ(j.at("world").get<std::string>(), "mapping_eval");
  EXPECT_EQ(j.at("source").get<std::string>(), s.source);
  EXPECT_EQ(j.at("offset").get<double>(), 0.25);
  EXPECT_EQ(j.at("yaw").get<double>(), 0.1);
  EXPECT_EQ(j.at("pitch").get<double>(), s.pitch);
  EXPECT_EQ(j.at("stride").get<int>(), 32);
  EXPECT_EQ(j.at("seed").get<std::uint64_t>(), s.options.seed);
  EXPECT_EQ(j.at("frames").get<int>(), static_cast<int>(s.frames.size()));
  EXPECT_EQ(j.at("path_length").get<double>(), m.path_length);
  ASSERT_EQ(j.at("shares").size(), static_cast<std::size_t>(kNumImageClasses));
  for (int k = 0; k < kNumImageClasses; ++k) {
    const nlohmann::json& c = j.at("shares").at(std::string(vantage::Name(static_cast<ImageClass>(k))));
    EXPECT_EQ(c.at("mean").get<double>(), m.classes[k].mean) << k;
    EXPECT_EQ(c.at("min").get<double>(), m.classes[k].min) << k;
    EXPECT_EQ(c.at("max").get<double>(), m.classes[k].max) << k;
  }
  // The grass share of this world is neither 0 nor 1: a non-integral number is checked too.
  EXPECT_GT(m.classes[static_cast<int>(ImageClass::kGrass)].mean, 0.1);
  EXPECT_EQ(j.at("water_threshold").get<double>(), m.water_threshold);
  EXPECT_EQ(j.at("frames_water_above").get<double>(), m.frames_water_above);
  EXPECT_EQ(j.at("longest_water_stretch").get<double>(), m.longest_water_stretch);
  EXPECT_EQ(j.at("frames_without_grass").get<double>(), m.frames_without_grass);
  EXPECT_EQ(j.size(), 14u);  // no other fields
}

// A world name with quotes, a backslash and a control character stays valid JSON.
TEST(WorldStats, JsonEscapesNames) {
  WorldStats s;
  s.world = "a \"b\" \\ c\td";
  const nlohmann::json j = nlohmann::json::parse(WorldStatsJson(s));
  EXPECT_EQ(j.at("world").get<std::string>(), s.world);
}

}  // namespace
}  // namespace vantage
