#pragma once
// World statistics: what a camera that never turns sees of a world, frame by frame.
//
// For a world file, the robot drives its trajectory (moved by `offset`, as the Sim1 study does)
// and the gimbal holds its initial command for the whole run — the PAS camera (initial joint
// yaw 0 and a stabilised depression of 0.2 rad unless `yaw` / `pitch` say otherwise). The
// camera poses are the Simulator's own ground truth (robot on the terrain, vibration, gimbal
// mount and stabilisation), so they are exactly the poses a PAS run renders.
//
// Each frame's image (the simulator's intrinsics, 640x480 by default) is split into blocks of
// stride x stride pixels (the last row/column of blocks may be narrower). One ray through each
// block's centre is cast into the world (sim::RayCaster) and the block's area is credited to
// what the ray hits first: water, grass or textureless ground, an object (tree trunk or crown,
// stele), or out_of_range — nothing within the sensor's depth range (z_c <= max_range, the
// observer's frustum test; the sky is part of it). The shares of a frame sum to 1 exactly.
//
//   StatusOr<sim::WorldConfig> c = sim::LoadWorldConfig("configs/worlds/sim2.yaml");
//   WorldStatsOptions o;  o.offset = -0.6;
//   StatusOr<WorldStats> s = ComputeWorldStats(*c, o);
//   std::cout << WorldStatsText(*s);   // summary; WorldStatsCsv: one row per frame

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/frame.h"
#include "vantage/experiments/sim/raycast.h"
#include "vantage/common/enum_names.h"
#include "vantage/experiments/sim/world_config.h"

namespace vantage {

enum class ImageClass { kWater = 0, kGrass, kTextureless, kObject, kOutOfRange };
inline constexpr int kNumImageClasses = 5;
// "water", "grass", "textureless", "object", "out_of_range".
constexpr std::array<EnumName<ImageClass>, 5> EnumNames(ImageClass) {
  return {{{ImageClass::kWater, "water"},
           {ImageClass::kGrass, "grass"},
           {ImageClass::kTextureless, "textureless"},
           {ImageClass::kObject, "object"},
           {ImageClass::kOutOfRange, "out_of_range"}}};
}

// Share of the image on each class, indexed by ImageClass; sums to 1.
struct ImageShares {
  std::array<double, kNumImageClasses> share{};
  double operator[](ImageClass c) const { return share[static_cast<int>(c)]; }
  double Sum() const;
};

// The shares of one image taken from T_world_camera (optical frame: x right, y down, z
// forward), one ray per stride x stride block. stride >= 1.
ImageShares ComputeImageShares(const sim::RayCaster& caster, const CameraIntrinsics& camera,
                               const Eigen::Isometry3d& T_world_camera, int stride);

struct WorldStatsOptions {
  double offset = 0.0;                // trajectory offset Delta [m] (WorldConfig sign convention)
  double yaw = 0.0;                   // fixed gimbal joint yaw [rad] (0: forward)
  std::optional<double> pitch;        // fixed depression [rad]; default SimulatorOptions' 0.2
  int stride = 8;                     // [px]
  std::uint64_t seed = 1;             // simulator seed (robot vibration)
  double water_threshold = 0.5;       // "water fills the view": water share >= this
  bool IsValid(std::string* error) const;
};

struct WorldStatsFrame {
  int index = 0;
  double time = 0.0;        // [s]
  double arc_length = 0.0;  // [m] along the (offset) path
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();
  double camera_heading = 0.0;  // [rad] optical axis azimuth in the world
  ImageShares shares;
};

struct ClassSummary {
  double mean = 0.0, min = 0.0, max = 0.0;
};

struct WorldStatsSummary {
  int frames = 0;
  double path_length = 0.0;  // [m]
  std::array<ClassSummary, kNumImageClasses> classes{};
  double water_threshold = 0.5;
  double frames_water_above = 0.0;   // fraction of frames with water >= water_threshold
  double longest_water_stretch = 0.0;  // [m] of path with consecutive such frames
  double frames_without_grass = 0.0;   // fraction of frames with grass share < 1 %
};

struct WorldStats {
  std::string world;   // world name
  std::string source;  // world file
  WorldStatsOptions options;
  double pitch = 0.0;  // depression actually used [rad]
  std::vector<WorldStatsFrame> frames;
  WorldStatsSummary summary;
};

// Errors: invalid options, an offset that takes the path out of the world's bounds, world
// creation errors (all InvalidArgument, naming the key / file).
StatusOr<WorldStats> ComputeWorldStats(const sim::WorldConfig& config,
                                       const WorldStatsOptions& options);
WorldStatsSummary SummarizeWorldStats(const std::vector<WorldStatsFrame>& frames,
                                      double water_threshold);

std::string WorldStatsText(const WorldStats& stats);  // human-readable summary
// The summary (no per-frame rows) as one JSON object, written with nlohmann-json as run
// records are: world, source, offset, yaw, pitch, stride, seed, frames, path_length,
// shares.{water,...}.{mean,min,max}, water_threshold, frames_water_above,
// longest_water_stretch, frames_without_grass; numbers as vantage/experiments/json_number.h
// writes them (they read back to the same double).
std::string WorldStatsJson(const WorldStats& stats);
// Header: frame,time,arc_length,x,y,z,heading,water,grass,textureless,object,out_of_range
std::string WorldStatsCsv(const WorldStats& stats);

}  // namespace vantage
