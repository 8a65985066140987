#include <gtest/gtest.h>

#include <string>

#include "vantage/experiments/sim/world_config.h"

namespace vantage::sim {
namespace {

std::string WorldFile(const std::string& name) {
  return std::string(VANTAGE_SOURCE_DIR) + "/configs/worlds/" + name;
}

const char* kMinimal = R"(world:
  bounds: {min: [-10, -10], max: [10, 10]}
  terrain:
    type: rough
    amplitude: 0.1
trajectory:
  waypoints: [[0, 0], [5, 0]]
)";

// Replaces the first occurrence of `from` in the minimal config.
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void ExpectError(const std::string& yaml, const std::string& expected_fragment) {
  StatusOr<WorldConfig> c = LoadWorldConfigFromString(yaml, "test.yaml");
  ASSERT_FALSE(c.ok()) << yaml;
  EXPECT_NE(c.status().message().find(expected_fragment), std::string::npos)
      << "message: " << c.status().message() << "\nexpected: " << expected_fragment;
}

// Issue 16 item 8: yaml-cpp keeps both copies of a repeated key; the loader rejects it.
TEST(SimConfig, RepeatedKeyIsAnErrorNamingLineAndKey) {
  ExpectError(Edit("    amplitude: 0.1", "    amplitude: 0.1\n    amplitude: 0.3"),
              "test.yaml:6: key 'world.terrain.amplitude' is repeated (first at line 5)");
  ExpectError(std::string(kMinimal) + "trajectory:\n  waypoints: [[0, 0], [1, 0]]\n",
              "test.yaml:8: key 'trajectory' is repeated (first at line 6)");
}

TEST(SimConfig, MinimalConfigLoadsWithDefaults) {
  StatusOr<WorldConfig> c = LoadWorldConfigFromString(kMinimal, "test.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->world.name, "test");
  EXPECT_EQ(c->world.terrain.kind, TerrainKind::kRough);
  EXPECT_DOUBLE_EQ(c->world.terrain.amplitude, 0.1);
  EXPECT_DOUBLE_EQ(c->world.terrain.wavelength, TerrainOptions{}.wavelength);
  EXPECT_DOUBLE_EQ(c->world.grass.keypoint_density, DefaultGrassModel().keypoint_density);
  EXPECT_DOUBLE_EQ(c->baseline.Length(), 5.0);
}

// Every message names file, line and key path: the schema's form "file:line: key 'k': ..." for
// values, the options sources' "file:line: unknown key 'k' (valid: ...)" for unknown keys.
TEST(SimConfig, ErrorsNameFileLineAndKey) {
  ExpectError(Edit("    amplitude: 0.1", "    amplitud: 0.1"),
              "test.yaml:5: unknown key 'world.terrain.amplitud' (valid: amplitude, base_height, "
              "components, hills, type, wavelength)");
  ExpectError(Edit("  bounds: {min: [-10, -10], max: [10, 10]}\n", ""),
              "key 'world.bounds': missing required key");
  ExpectError(Edit("max: [10, 10]", "max: [10]"),
              "test.yaml:2: key 'world.bounds.max': expected a list of 2 numbers");
  ExpectError(Edit("[[0, 0], [5, 0]]", "[[0, 0], [50, 0]]"),
              "test.yaml:7: key 'trajectory.waypoints[1]': waypoint lies outside world.bounds");
  // The path runs along +x at y = 9.7; positive offsets go left (+y, the default side).
  ExpectError(Edit("[[0, 0], [5, 0]]", "[[0, 9.7], [5, 9.7]]\n  offsets: [0.1, 0.5]"),
              "test.yaml:8: key 'trajectory.offsets[1]': trajectory offset by 0.5 m: waypoint 0");
  ExpectError(std::string(kMinimal) + "extra: 1\n",
              "test.yaml:8: unknown key 'extra' (valid: trajectory, world)");
  ExpectError(Edit("  terrain:", "  surfaces: {grass: {density: 3}}\n  terrain:"),
              "test.yaml:3: key 'world.surfaces.grass.density': replaced by keypoint_density");
  ExpectError(Edit("  terrain:", "  surfaces: {water: {keypoint_density: 3}}\n  terrain:"),
              "test.yaml:3: key 'world.surfaces.water': water has no landmarks");
  ExpectError(
      Edit("  terrain:", "  surfaces: {grass: {keypoint_density: 3, texture: [0.9, 0.2]}}\n  terrain:"),
      "test.yaml:3: key 'world.surfaces.grass.texture': need min <= max");
  ExpectError(Edit("  terrain:",
                   "  objects:\n    - {type: tree, position: [0, 0], size: [1, 1, 1]}\n"
                   "  terrain:"),
              "test.yaml:4: unknown key 'world.objects[0].size' (valid: crown_radius, "
              "descriptor.prototypes, descriptor.spread, keypoint_density, name, position, "
              "texture, trunk_height, trunk_radius, type)");
  ExpectError(Edit("  terrain:", "  regions:\n    - {disc: {center: [0, 0], radius: 1}}\n  terrain:"),
              "test.yaml:4: key 'world.regions[0].surface': missing required key");
  ExpectError("world: [1, 2\n", "test.yaml:");  // YAML syntax error
}

// A wrong type, in every value type the world files have.
TEST(SimConfig, WrongTypesNameFileLineAndKey) {
  ExpectError(Edit("    amplitude: 0.1", "    amplitude: high"),
              "test.yaml:5: key 'world.terrain.amplitude': expected a real number, got 'high'");
  ExpectError(Edit("trajectory:\n", "trajectory:\n  closed: maybe\n"),
              "test.yaml:7: key 'trajectory.closed': expected a boolean, got 'maybe'");
  ExpectError(Edit("  terrain:", "  seed: -3\n  terrain:"),
              "test.yaml:3: key 'world.seed': expected a non-negative integer, got '-3'");
  ExpectError(Edit("    amplitude: 0.1", "    components: 2.5"),
              "test.yaml:5: key 'world.terrain.components': expected an integer, got '2.5'");
  ExpectError(Edit("    type: rough", "    type: bumpy"),
              "test.yaml:4: key 'world.terrain.type': 'bumpy' is not one of: flat, rough");
  ExpectError(Edit("  terrain:", "  background: object\n  terrain:"),
              "test.yaml:3: key 'world.background' = object: must be a ground class (grass, "
              "textureless or water)");
  ExpectError(Edit("trajectory:\n", "trajectory:\n  positive_offset_side: up\n"),
              "test.yaml:7: key 'trajectory.positive_offset_side': 'up' is not one of: left, right");
  ExpectError(Edit("  terrain:", "  objects:\n    - {type: bush, position: [0, 0]}\n  terrain:"),
              "test.yaml:4: key 'world.objects[0].type': 'bush' is not one of: tree, stele");
  // A list where a number belongs, a list where a name belongs, a value where a mapping does.
  ExpectError(Edit("    amplitude: 0.1", "    amplitude: [0.1]"),
              "test.yaml:5: key 'world.terrain.amplitude': expected a real number, got '[0.1]'");
  ExpectError(Edit("  terrain:", "  name: [a, b]\n  terrain:"),
              "test.yaml:3: key 'world.name': expected a single value, got '[a, b]'");
  ExpectError(Edit("  terrain:", "  surfaces: {grass: {descriptor: 5}}\n  terrain:"),
              "test.yaml:3: key 'world.surfaces.grass.descriptor': expected a mapping");
  ExpectError(Edit("max: [10, 10]", "max: [10, ten]"),
              "test.yaml:2: key 'world.bounds.max[1]': expected a real number, got 'ten'");
}

// Out of range: closed bounds, open bounds (> 0) and list elements, each with the range.
TEST(SimConfig, OutOfRangeNamesFileLineKeyAndRange) {
  ExpectError(Edit("    amplitude: 0.1", "    amplitude: -1"),
              "test.yaml:5: key 'world.terrain.amplitude': -1 is out of range [0, inf]");
  ExpectError(Edit("    amplitude: 0.1", "    wavelength: 0"),
              "test.yaml:5: key 'world.terrain.wavelength': 0 is out of range (0, inf]");
  ExpectError(Edit("    amplitude: 0.1", "    components: 65"),
              "test.yaml:5: key 'world.terrain.components': 65 is out of range [1, 64]");
  ExpectError(Edit("  terrain:",
                   "  regions:\n    - {surface: water, disc: {center: [0, 0], radius: 0}}\n"
                   "  terrain:"),
              "test.yaml:4: key 'world.regions[0].disc.radius': 0 is out of range (0, inf]");
  ExpectError(Edit("  terrain:",
                   "  surfaces:\n    textureless: {descriptor: {spread: 0.6}}\n  terrain:"),
              "test.yaml:4: key 'world.surfaces.textureless.descriptor.spread': 0.6 is out of "
              "range [0, 0.5]");
  ExpectError(Edit("  terrain:",
                   "  objects:\n    - {type: stele, position: [0, 0], size: [1, -1, 1]}\n"
                   "  terrain:"),
              "test.yaml:4: key 'world.objects[0].size[1]': -1 is out of range (0, inf]");
  ExpectError(Edit("  terrain:", "  surfaces: {grass: {texture: [0.5, 1.5]}}\n  terrain:"),
              "test.yaml:3: key 'world.surfaces.grass.texture[1]': 1.5 is out of range [0, 1]");
  ExpectError(Edit("    amplitude: 0.1",
                   "    amplitude: 0.1\n    hills:\n      - {center: [1, 2], radius: -2}"),
              "test.yaml:7: key 'world.terrain.hills[0].radius': -2 is out of range (0, inf]");
}

// Every key of every element, each set to a value other than its default, reads into its
// member (the expected values are the literals of the text).
TEST(SimConfig, EveryKeyReadsIntoItsMember) {
  const char* yaml = R"(world:
  name: every
  seed: 7
  bounds: {min: [-20, -15], max: [20, 15]}
  background: textureless
  surfaces:
    grass: {keypoint_density: 1.5, texture: [0.25, 0.75], descriptor: {prototypes: 3, spread: 0.125}}
    textureless: {keypoint_density: 0.5, texture: [0.0, 0.5], descriptor: {prototypes: 2, spread: 0.0625}}
  terrain: {type: rough, base_height: 0.5, amplitude: 0.2, wavelength: 5, components: 4,
            hills: [{center: [1, 2], height: -0.5, radius: 3}]}
  regions:
    - {name: pool, surface: water, priority: 2, disc: {center: [-3, 4], radius: 2.5}}
    - {name: pad, surface: grass, polygon: [[0, 0], [4, 0], [4, 4]]}
  objects:
    - {name: oak, type: tree, position: [5, 6], trunk_radius: 0.3, trunk_height: 3,
       crown_radius: 2, keypoint_density: 2.5, texture: [0.125, 0.875],
       descriptor: {prototypes: 5, spread: 0.375}}
    - {name: s1, type: stele, position: [-5, -6], size: [2, 0.5, 3], yaw: 0.25}
trajectory:
  closed: true
  positive_offset_side: right
  offsets: [0.5, -0.25]
  waypoints: [[-10, -5], [10, -5], [10, 5], [-10, 5]]
)";
  StatusOr<WorldConfig> c = LoadWorldConfigFromString(yaml, "every.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  const WorldOptions& w = c->world;
  EXPECT_EQ(w.name, "every");
  EXPECT_EQ(w.seed, 7u);
  EXPECT_EQ(w.bounds_min, Eigen::Vector2d(-20, -15));
  EXPECT_EQ(w.bounds_max, Eigen::Vector2d(20, 15));
  EXPECT_EQ(w.background, SurfaceClass::kTextureless);
  EXPECT_EQ(w.grass.keypoint_density, 1.5);
  EXPECT_EQ(w.grass.texture_min, 0.25);
  EXPECT_EQ(w.grass.texture_max, 0.75);
  EXPECT_EQ(w.grass.descriptor_prototypes, 3);
  EXPECT_EQ(w.grass.descriptor_spread, 0.125);
  EXPECT_EQ(w.textureless.keypoint_density, 0.5);
  EXPECT_EQ(w.textureless.texture_min, 0.0);
  EXPECT_EQ(w.textureless.texture_max, 0.5);
  EXPECT_EQ(w.textureless.descriptor_prototypes, 2);
  EXPECT_EQ(w.textureless.descriptor_spread, 0.0625);
  EXPECT_EQ(w.terrain.kind, TerrainKind::kRough);
  EXPECT_EQ(w.terrain.base_height, 0.5);
  EXPECT_EQ(w.terrain.amplitude, 0.2);
  EXPECT_EQ(w.terrain.wavelength, 5.0);
  EXPECT_EQ(w.terrain.components, 4);
  ASSERT_EQ(w.terrain.hills.size(), 1u);
  EXPECT_EQ(w.terrain.hills[0].center, Eigen::Vector2d(1, 2));
  EXPECT_EQ(w.terrain.hills[0].height, -0.5);
  EXPECT_EQ(w.terrain.hills[0].radius, 3.0);
  ASSERT_EQ(w.regions.size(), 2u);
  EXPECT_EQ(w.regions[0].name, "pool");
  EXPECT_EQ(w.regions[0].surface, SurfaceClass::kWater);
  EXPECT_EQ(w.regions[0].priority, 2);
  ASSERT_TRUE(w.regions[0].disc.has_value());
  EXPECT_EQ(w.regions[0].disc->center, Eigen::Vector2d(-3, 4));
  EXPECT_EQ(w.regions[0].disc->radius, 2.5);
  EXPECT_EQ(w.regions[1].name, "pad");
  EXPECT_EQ(w.regions[1].surface, SurfaceClass::kGrass);
  EXPECT_EQ(w.regions[1].priority, 0);
  EXPECT_FALSE(w.regions[1].disc.has_value());
  EXPECT_EQ(w.regions[1].polygon,
            (std::vector<Eigen::Vector2d>{{0, 0}, {4, 0}, {4, 4}}));
  ASSERT_EQ(w.objects.size(), 2u);
  const ObjectSpec& oak = w.objects[0];
  EXPECT_EQ(oak.name, "oak");
  EXPECT_EQ(oak.kind, ObjectKind::kTree);
  EXPECT_EQ(oak.position, Eigen::Vector2d(5, 6));
  EXPECT_EQ(oak.trunk_radius, 0.3);
  EXPECT_EQ(oak.trunk_height, 3.0);
  EXPECT_EQ(oak.crown_radius, 2.0);
  EXPECT_EQ(oak.model.keypoint_density, 2.5);
  EXPECT_EQ(oak.model.texture_min, 0.125);
  EXPECT_EQ(oak.model.texture_max, 0.875);
  EXPECT_EQ(oak.model.descriptor_prototypes, 5);
  EXPECT_EQ(oak.model.descriptor_spread, 0.375);
  const ObjectSpec& stele = w.objects[1];
  EXPECT_EQ(stele.name, "s1");
  EXPECT_EQ(stele.kind, ObjectKind::kStele);
  EXPECT_EQ(stele.position, Eigen::Vector2d(-5, -6));
  EXPECT_EQ(stele.size, Eigen::Vector3d(2, 0.5, 3));
  EXPECT_EQ(stele.yaw, 0.25);
  EXPECT_EQ(stele.model.keypoint_density, DefaultObjectModel().keypoint_density);
  EXPECT_TRUE(c->baseline.closed());
  EXPECT_EQ(c->positive_offset_side, OffsetSide::kRight);
  EXPECT_EQ(c->offsets, (std::vector<double>{0.5, -0.25}));
  EXPECT_EQ(c->baseline.waypoints().size(), 4u);
  EXPECT_EQ(c->baseline.waypoints()[2], Eigen::Vector2d(10, 5));
}

TEST(SimConfig, MissingFileIsAnIoError) {
  StatusOr<WorldConfig> c = LoadWorldConfig("/nonexistent/world.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kIoError);
  EXPECT_NE(c.status().message().find("/nonexistent/world.yaml"), std::string::npos);
}

TEST(SimConfig, ShippedWorldsLoadAndMatchThePaperDescriptions) {
  StatusOr<WorldConfig> s1 = LoadWorldConfig(WorldFile("sim1.yaml"));
  ASSERT_TRUE(s1.ok()) << s1.status().ToString();
  EXPECT_EQ(s1->offsets, (std::vector<double>{0.6, 0.3, 0.0, -0.3, -0.6}));
  StatusOr<World> w1 = World::Create(s1->world);
  ASSERT_TRUE(w1.ok());
  // Positive offsets move towards the grass: the offset path's midpoints are farther from the
  // pools, and every offset path stays on grass.
  for (double d : s1->offsets) {
    StatusOr<Polyline> p = s1->TrajectoryWithOffset(d);
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    for (double s = 0; s < p->Length(); s += 0.5)
      EXPECT_EQ(w1->SurfaceAt(p->Sample(s).position), SurfaceClass::kGrass);
  }
  const Eigen::Vector2d probe = s1->baseline.Sample(10.0).position;  // bottom edge
  const Eigen::Vector2d out = s1->TrajectoryWithOffset(0.6)->Sample(10.0).position;
  EXPECT_NEAR(out.y() - probe.y(), -0.6, 1e-9);  // away from the pools (at y ~ 0)

  StatusOr<WorldConfig> s2 = LoadWorldConfig(WorldFile("sim2.yaml"));
  ASSERT_TRUE(s2.ok()) << s2.status().ToString();
  EXPECT_NEAR(s2->baseline.Length(), 100.0, 1.0);
  EXPECT_EQ(s2->world.terrain.kind, TerrainKind::kRough);
  ASSERT_EQ(s2->world.objects.size(), 1u);
  EXPECT_EQ(s2->world.objects[0].kind, ObjectKind::kTree);
  EXPECT_NEAR(s2->world.objects[0].position.norm(), 0.0, 1e-12);

  StatusOr<WorldConfig> me = LoadWorldConfig(WorldFile("mapping_eval.yaml"));
  ASSERT_TRUE(me.ok()) << me.status().ToString();
  EXPECT_DOUBLE_EQ(me->baseline.Length(), 6.0);
  StatusOr<World> w3 = World::Create(me->world);
  ASSERT_TRUE(w3.ok());
  EXPECT_EQ(w3->SurfaceAt({3, 2}), SurfaceClass::kGrass);         // left of +x motion
  EXPECT_EQ(w3->SurfaceAt({3, -2}), SurfaceClass::kTextureless);  // right
}

}  // namespace
}  // namespace vantage::sim
