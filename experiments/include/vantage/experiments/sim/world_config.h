#pragma once
// World files (configs/worlds/*.yaml): a world plus the robot's baseline trajectory.
//
// Schema (every key with its default: WorldFileOptionInfo() below, rendered into
// docs/simulation.md by `vantage options --markdown --world`):
//
//   world:
//     name: sim1
//     seed: 1
//     bounds: {min: [-25, -18], max: [25, 18]}
//     background: grass                      # grass | textureless | water
//     surfaces:
//       grass: {keypoint_density: 7.5, texture: [0.5, 1.0]}
//       textureless: {keypoint_density: 0.03, texture: [0.05, 0.3]}
//     terrain: {type: rough, base_height: 0, amplitude: 0.15, wavelength: 6, components: 6,
//               hills: [{center: [0, 5], height: 1, radius: 1.5}]}
//     regions:
//       - {name: pool_w, surface: water, priority: 1, disc: {center: [-6, 0], radius: 5}}
//       - {name: pad, surface: textureless, polygon: [[0, 0], [4, 0], [4, 4]]}
//     objects:
//       - {name: oak, type: tree, position: [0, 0], trunk_radius: 0.25, trunk_height: 2.5,
//          crown_radius: 1.8, keypoint_density: 7.5, texture: [0.6, 1.0]}
//       - {name: s1, type: stele, position: [3, 3], size: [1, 0.3, 2], yaw: 0.5}
//   trajectory:
//     closed: true
//     positive_offset_side: right            # side that a positive offset Delta moves to
//     offsets: [0.6, 0.3, 0, -0.3, -0.6]     # the study's offsets (optional)
//     waypoints: [[-13, -6.5], [13, -6.5], ...]
//
// The scalar keys of each element (world, surfaces, terrain, hill, region, object, trajectory)
// are declared once in an options schema (vantage/common/options.h) and read through
// YamlOptionSource; the lists are walked around them. Errors (wrong type, out-of-range value,
// missing required key, a trajectory or offset trajectory leaving the bounds) are
// InvalidArgument Status values naming file, line and key path, in the schema's form
//   "sim1.yaml:12: key 'world.terrain.amplitude': -1 is out of range [0, inf]"
// and an unknown key as the options sources say it
//   "sim1.yaml:12: unknown key 'world.terrain.amplitud' (valid: amplitude, base_height, ...)";
// YAML syntax errors and repeated keys are ParseErrors (LoadYaml).
//
//   StatusOr<WorldConfig> c = LoadWorldConfig("configs/worlds/sim1.yaml");
//   StatusOr<World> w = World::Create(c->world);
//   StatusOr<Polyline> path = c->TrajectoryWithOffset(-0.6);

#include <array>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/options.h"
#include "vantage/common/status.h"
#include "vantage/experiments/sim/trajectory.h"
#include "vantage/experiments/sim/world.h"

namespace vantage::sim {

// The names world files give the enums (vantage/common/enum_names.h; the schema reads them).
constexpr std::array<EnumName<ObjectKind>, 2> EnumNames(ObjectKind) {
  return {{{ObjectKind::kTree, "tree"}, {ObjectKind::kStele, "stele"}}};
}
constexpr std::array<EnumName<OffsetSide>, 2> EnumNames(OffsetSide) {
  return {{{OffsetSide::kLeft, "left"}, {OffsetSide::kRight, "right"}}};
}

struct WorldConfig {
  std::string source;  // file name (or the name given to LoadWorldConfigFromString)
  WorldOptions world;
  Polyline baseline;
  OffsetSide positive_offset_side = OffsetSide::kLeft;
  std::vector<double> offsets;  // [m]

  // The baseline moved by delta towards positive_offset_side; error if it leaves the bounds.
  StatusOr<Polyline> TrajectoryWithOffset(double delta) const;
};

StatusOr<WorldConfig> LoadWorldConfig(const std::string& path);
// `source_name` stands in for the file name in error messages.
StatusOr<WorldConfig> LoadWorldConfigFromString(const std::string& yaml,
                                                const std::string& source_name);

// One key of a world file as the generated reference shows it.
struct WorldFileKey {
  // The key relative to its block (e.g. "descriptor.spread"); the default is the member
  // initializer the loader starts from. For a list: the type and range of its numbers.
  OptionInfo info;
  std::string list;          // a list's shape as written ("[x, y]", "[[x, y], ...]"); empty: scalar
  std::string default_note;  // shown instead of the default: "required", or what the loader sets
};

// One YAML block of a world file: the mapping at `path` ("world", "world.terrain",
// "world.terrain.hills[]" for each item of that list, "world.objects[] (type: tree)" for the
// items of one type) and the keys the loader reads there, scalars from the block's options
// schema (Describe()), lists from the loader's structure.
struct WorldOptionSection {
  std::string path;
  std::vector<WorldFileKey> keys;
};

// Every block and key LoadWorldConfig reads, in file order.
//   for (const auto& s : WorldFileOptionInfo()) for (const auto& k : s.keys) ... k.info.key
std::vector<WorldOptionSection> WorldFileOptionInfo();

// Error if any vertex of `path` lies outside the world bounds (the path is piecewise linear and
// the bounds convex, so checking vertices suffices).
Status CheckPathInBounds(const Polyline& path, const WorldOptions& world, const std::string& what);

}  // namespace vantage::sim
