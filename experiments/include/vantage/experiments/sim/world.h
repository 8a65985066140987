#pragma once
// A simulated world: terrain, surface regions, objects and the landmarks they carry.
//
// Ground landmarks. Each ground surface class c (grass, textureless) has a density rho_c
// [points / m^2]. For each class we draw N_c ~ Poisson(rho_c * A) points uniformly in the world
// bounds (area A) and keep those whose surface class (highest-priority region containing the
// point, else the background class) is c. This is an exact homogeneous Poisson process of
// intensity rho_c restricted to the class-c area, so expected counts are rho_c * area_c for any
// region shape. Water has no landmarks by definition (a featureless, specular surface).
// Landmarks sit on the terrain, z = h(x, y), with the terrain normal.
//
// Object landmarks. A tree is a vertical trunk cylinder plus a spherical crown; a stele is an
// upright box. Points are spread uniformly over the shape's surface (density per m^2 of
// surface), with the outward normal. The same shapes occlude rays (see RayOccluded).
//
// Each landmark gets a texture strength in [0, 1] drawn uniformly from its class's range; the
// camera model turns it into a detection probability. Everything derives from `seed` through
// independent sub-streams, so adding an object does not move the grass landmarks.
//
//   StatusOr<World> w = World::Create(options);
//   for (const Landmark& l : w->landmarks()) ...
//   w->ForEachLandmarkNear(center_xy, 10.0, [&](const Landmark& l) { ... });

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/sim/terrain.h"

namespace vantage::sim {

enum class SurfaceClass { kGrass, kTextureless, kWater, kObject };
const char* SurfaceClassName(SurfaceClass c);
// "grass", "textureless", "water" (not "object").
std::optional<SurfaceClass> ParseGroundSurfaceClass(const std::string& name);

// Landmark model of one class: Poisson density and the texture-strength range.
struct SurfaceModel {
  double density = 0.0;      // [points / m^2]
  double texture_min = 0.0;  // texture strength range, 0 <= min <= max <= 1
  double texture_max = 1.0;
  bool IsValid(std::string* error) const;
};

// Defaults. Grass: 20 points/m^2 puts ~1400 landmarks into the ground footprint (~70 m^2
// within 10 m depth) of a camera 0.7 m high looking ~0.2 rad down, of which ~300 are detected
// (ORB-SLAM2 typically tracks a few hundred map points of its 1000 features); strong
// texture. Textureless ground: 0.3 points/m^2 (cracks, stains) with weak texture: ~20 in view,
// ~2 detected, far below a 30-inlier tracking threshold.
inline SurfaceModel DefaultGrassModel() {
  return {20.0, 0.5, 1.0};
}
inline SurfaceModel DefaultTexturelessModel() {
  return {0.3, 0.05, 0.3};
}

struct Disc {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 1.0;
};

// A ground region: a disc or a simple polygon (either orientation) with a surface class.
// Where regions overlap, the highest priority wins; equal priorities: the later one wins.
struct Region {
  std::string name;
  SurfaceClass surface = SurfaceClass::kWater;
  int priority = 0;
  std::optional<Disc> disc;              // exactly one of disc / polygon
  std::vector<Eigen::Vector2d> polygon;  // >= 3 vertices
  bool Contains(const Eigen::Vector2d& p) const;
  bool IsValid(std::string* error) const;
};

enum class ObjectKind { kTree, kStele };

struct ObjectSpec {
  std::string name;
  ObjectKind kind = ObjectKind::kTree;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // base on the terrain at this (x, y)
  // Tree: trunk cylinder and a crown sphere centred at trunk_height + crown_radius * 0.7
  // (the crown overlaps the trunk top). Defaults: a small deciduous tree.
  double trunk_radius = 0.25;  // [m]
  double trunk_height = 2.5;   // [m]
  double crown_radius = 1.8;   // [m]
  // Stele: upright box (width along its local x, depth along y, height), rotated by yaw.
  Eigen::Vector3d size = Eigen::Vector3d(1.0, 0.3, 2.0);  // [m]
  double yaw = 0.0;                                       // [rad]
  // Surface landmark model: bark/leaves/carved stone are feature rich.
  SurfaceModel model{20.0, 0.6, 1.0};
  bool IsValid(std::string* error) const;
};

struct Landmark {
  std::uint64_t id = 0;  // 1-based, dense: landmarks()[id - 1]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward unit surface normal
  double texture = 1.0;                               // [0, 1]
  SurfaceClass surface = SurfaceClass::kGrass;
  int object_index = -1;  // index into objects(), -1 for ground landmarks
};

struct WorldOptions {
  std::string name = "world";
  std::uint64_t seed = 1;
  Eigen::Vector2d bounds_min = Eigen::Vector2d(-10.0, -10.0);  // [m]
  Eigen::Vector2d bounds_max = Eigen::Vector2d(10.0, 10.0);
  SurfaceClass background = SurfaceClass::kGrass;
  SurfaceModel grass = DefaultGrassModel();
  SurfaceModel textureless = DefaultTexturelessModel();
  TerrainOptions terrain;
  std::vector<Region> regions;
  std::vector<ObjectSpec> objects;
  // Hand-placed landmarks (tests, tools; not read from YAML), appended after the generated
  // ones. Their id and object_index are assigned by World::Create; normals are normalised.
  std::vector<Landmark> fixed_landmarks;
  // Landmark spatial index cell [m]; 2 m keeps a 10 m range query to ~ 100 cells.
  double index_cell_size = 2.0;
  // Guard against configs that would allocate absurd landmark counts.
  std::size_t max_landmarks = 5'000'000;

  bool IsValid(std::string* error) const;
};

class World {
 public:
  static StatusOr<World> Create(const WorldOptions& options);

  const WorldOptions& options() const { return options_; }
  const HeightField& terrain() const { return terrain_; }
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const Landmark* FindLandmark(std::uint64_t id) const;

  // Surface class of the ground at (x, y) (regions by priority, else the background).
  SurfaceClass SurfaceAt(const Eigen::Vector2d& xy) const;
  bool InBounds(const Eigen::Vector2d& xy) const;

  // Calls f for every landmark whose (x, y) lies within `radius` of `center_xy`, in id order
  // within each index cell and cells in row-major order (deterministic).
  void ForEachLandmarkNear(const Eigen::Vector2d& center_xy, double radius,
                           const std::function<void(const Landmark&)>& f) const;

  // True if the segment from `from` to `to` passes below the terrain or through an object
  // (tree trunk, crown, stele) before reaching `to`; the last `end_margin` metres are not
  // tested so a landmark on a surface does not occlude itself. Terrain: a conservative march
  // (sphere tracing on the height field): at clearance c = z_ray - h the next crossing is at
  // least c / (MaxSlope |d_xy| + |d_z|) ahead; steps are at least `min_step` [m], so terrain
  // features narrower than min_step may be missed (the approximation). Only the part of the
  // segment below MaxHeight() is marched.
  bool RayOccluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double min_step,
                   double end_margin) const;

 private:
  World() = default;
  void BuildIndex();

  WorldOptions options_;
  HeightField terrain_;
  std::vector<Landmark> landmarks_;
  std::vector<double> object_base_heights_;  // terrain height under each object
  // Spatial index: cell (i, j) holds landmark indices; cells_[j * cols_ + i].
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace vantage::sim
