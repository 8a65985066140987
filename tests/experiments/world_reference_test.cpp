// The generated world-file reference (WorldFileOptionInfo, docs/simulation.md) against the
// loader itself: an unknown key in a block makes LoadWorldConfig list the keys it accepts
// there ("(valid: a, b, ...)"), and those must be exactly the keys the reference documents for
// that block (its own section plus the sections of mappings nested in it).
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/experiments/sim/world_config.h"

namespace vantage::sim {
namespace {

constexpr const char* kMarker = "zz_not_a_key";

// A valid world with every block; the marker replaces `@<name>` in the block to probe and is
// dropped everywhere else.
std::string World(const std::string& probe, bool region_disc) {
  const std::string region = region_disc ? "disc: {center: [3, 3], radius: 1}"
                                         : "polygon: [[0, 0], [1, 0], [1, 1]]";
  std::string yaml = std::string() +
                     "world:\n"
                     "  name: t\n"
                     "  bounds: {min: [-20, -20], max: [20, 20]}\n"
                     "  @world\n"
                     "  surfaces:\n"
                     "    grass: {keypoint_density: 3.0 @grass}\n"
                     "    textureless: {keypoint_density: 0.03 @textureless}\n"
                     "  terrain: {type: flat @terrain, hills: [{center: [0, 0] @hill}]}\n"
                     "  regions:\n"
                     "    - {name: a, surface: water, " + region + " @region}\n"
                     "  objects:\n"
                     "    - {type: tree, position: [5, 5] @tree}\n"
                     "    - {type: stele, position: [-5, 5] @stele}\n"
                     "trajectory:\n"
                     "  waypoints: [[0, 0], [10, 0]]\n"
                     "  @trajectory\n";
  for (const std::string name :
       {"world", "grass", "textureless", "terrain", "hill", "region", "tree", "stele", "trajectory"}) {
    const std::string tag = "@" + name;
    const bool block_line = name == "world" || name == "trajectory";
    const std::string with = name == probe ? (block_line ? std::string(kMarker) + ": 1"
                                                         : std::string(", ") + kMarker + ": 1")
                                           : "";
    for (size_t at = yaml.find(tag); at != std::string::npos; at = yaml.find(tag)) {
      // " @x" inside a flow mapping, "  @x\n" on a line of its own.
      const size_t from = block_line ? at : at - 1;
      const size_t to = at + tag.size();
      yaml.replace(from, to - from, with);
    }
  }
  return yaml;
}

// The keys the loader accepts in the probed block, from its error message.
std::set<std::string> LoaderKeys(const std::string& probe, bool region_disc = false) {
  const StatusOr<WorldConfig> c = LoadWorldConfigFromString(World(probe, region_disc), "probe.yaml");
  EXPECT_FALSE(c.ok()) << probe << ": the unknown key was accepted";
  if (c.ok()) return {};
  const std::string m = c.status().message();
  EXPECT_NE(m.find(std::string("unknown key '")), std::string::npos) << m;
  EXPECT_NE(m.find(kMarker), std::string::npos) << m;
  const size_t open = m.find("(valid: ");
  EXPECT_NE(open, std::string::npos) << m;
  if (open == std::string::npos) return {};
  std::set<std::string> keys;
  std::stringstream list(m.substr(open + 8, m.rfind(')') - open - 8));
  for (std::string k; std::getline(list, k, ',');) keys.insert(k.substr(k.find_first_not_of(' ')));
  return keys;
}

// The keys the reference documents for the block at `path`: its section's keys, and those of
// the mappings nested in it ("world.terrain" inside "world": "terrain.type", ...), not of list
// items ("world.terrain.hills[]"). `also` adds a section read in the same mapping (an object
// type's own keys).
std::set<std::string> ReferenceKeys(const std::string& path, const std::string& also = "") {
  std::set<std::string> keys;
  for (const WorldOptionSection& s : WorldFileOptionInfo()) {
    std::string prefix;
    if (s.path == path || s.path == also) {
      prefix = "";
    } else if (s.path.rfind(path + ".", 0) == 0 && s.path.find("[]", path.size()) == std::string::npos) {
      prefix = s.path.substr(path.size() + 1) + ".";
    } else {
      continue;
    }
    for (const WorldFileKey& k : s.keys) keys.insert(prefix + k.info.key);
  }
  return keys;
}

TEST(WorldReference, ListsExactlyTheKeysTheLoaderAccepts) {
  EXPECT_EQ(LoaderKeys("world"), ReferenceKeys("world"));
  EXPECT_EQ(LoaderKeys("grass"), ReferenceKeys("world.surfaces.grass"));
  EXPECT_EQ(LoaderKeys("textureless"), ReferenceKeys("world.surfaces.textureless"));
  EXPECT_EQ(LoaderKeys("terrain"), ReferenceKeys("world.terrain"));
  EXPECT_EQ(LoaderKeys("hill"), ReferenceKeys("world.terrain.hills[]"));
  EXPECT_EQ(LoaderKeys("tree"), ReferenceKeys("world.objects[]", "world.objects[] (type: tree)"));
  EXPECT_EQ(LoaderKeys("stele"), ReferenceKeys("world.objects[]", "world.objects[] (type: stele)"));
  EXPECT_EQ(LoaderKeys("trajectory"), ReferenceKeys("trajectory"));
  // A region is a disc or a polygon: the loader lists the keys of the shape it was given.
  std::set<std::string> region = LoaderKeys("region", false);
  const std::set<std::string> disc = LoaderKeys("region", true);
  region.insert(disc.begin(), disc.end());
  EXPECT_EQ(region, ReferenceKeys("world.regions[]"));
}

}  // namespace
}  // namespace vantage::sim
