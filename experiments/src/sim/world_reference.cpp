// The generated reference of the world file's keys (WorldFileOptionInfo): the blocks'
// schemas plus the list keys the loader reads itself (world_config.cpp).
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/experiments/sim/world_config.h"
#include "world_schemas.h"

namespace vantage::sim {

using namespace internal;

namespace {

std::vector<WorldFileKey> Keys(const std::vector<OptionInfo>& infos) {
  std::vector<WorldFileKey> out;
  for (const OptionInfo& i : infos) out.push_back({i, "", ""});
  return out;
}

// Moves the keys under `prefix` out of *keys, the prefix stripped.
std::vector<WorldFileKey> TakePrefixed(std::vector<WorldFileKey>* keys, const std::string& prefix) {
  std::vector<WorldFileKey> taken, kept;
  for (WorldFileKey& k : *keys) {
    if (k.info.key.rfind(prefix, 0) == 0) {
      k.info.key.erase(0, prefix.size());
      taken.push_back(std::move(k));
    } else {
      kept.push_back(std::move(k));
    }
  }
  *keys = std::move(kept);
  return taken;
}

// The keys of `keys` that `common` does not have (a type's own keys).
std::vector<WorldFileKey> Without(const std::vector<WorldFileKey>& keys,
                                  const std::vector<WorldFileKey>& common) {
  std::vector<WorldFileKey> out;
  for (const WorldFileKey& k : keys) {
    bool shared = false;
    for (const WorldFileKey& c : common) shared = shared || c.info.key == k.info.key;
    if (!shared) out.push_back(k);
  }
  return out;
}

// The classes a ground key may name (the schemas' Require): its enum's names but `object`.
void SetGroundChoices(std::vector<WorldFileKey>* keys, const std::string& key) {
  std::string choices;
  for (const auto& entry : EnumNames(SurfaceClass{})) {
    if (IsGround(entry.value)) choices += (choices.empty() ? "" : " | ") + std::string(entry.name);
  }
  for (WorldFileKey& k : *keys) {
    if (k.info.key == key) k.info.choices = choices;
  }
}

void SetNote(std::vector<WorldFileKey>* keys, const std::string& key, const std::string& note) {
  for (WorldFileKey& k : *keys) {
    if (k.info.key == key) k.default_note = note;
  }
}

// "[a, b, ...]" as a world file writes it.
std::string ListText(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) out += (out.size() > 1 ? ", " : "") + options_internal::FormatReal(v);
  return out + "]";
}

// A key the loader reads as a list (ReadNumbers, ReadItems, ...): `elements` is the range of
// its numbers, `default_text` the member initializer as written.
WorldFileKey ListKey(const std::string& key, const std::string& shape, const OptionSpec& elements,
                     const std::string& unit, const std::string& doc,
                     const std::string& default_text, const std::string& note = "") {
  OptionInfo i;
  i.key = key;
  i.type = OptionType::kReal;
  i.default_text = default_text;
  if (std::isfinite(elements.lo) || std::isfinite(elements.hi)) {
    i.range = options_internal::RangeText(elements);
  }
  i.unit = unit;
  i.doc = doc;
  return {i, shape, note};
}

// A list of mappings, each item a block of its own (`item_path`).
WorldFileKey ItemsKey(const std::string& key, const std::string& item_path,
                      const std::string& what) {
  return ListKey(key, "[{...}, ...]", kAnyNumber, "", what + ", each a `" + item_path + "` block",
                 "[]");
}

WorldFileKey TextureKey(const SurfaceModel& m) {
  return ListKey("texture", "[min, max]", kUnitNumber, "",
                 "texture strength range (detection probability factor), min <= max",
                 ListText({m.texture_min, m.texture_max}));
}

}  // namespace

std::vector<WorldOptionSection> WorldFileOptionInfo() {
  const WorldOptions w;
  std::vector<WorldFileKey> world = Keys(WorldSchema().Describe("", w));
  std::vector<WorldFileKey> grass = TakePrefixed(&world, "surfaces.grass.");
  std::vector<WorldFileKey> textureless = TakePrefixed(&world, "surfaces.textureless.");
  std::vector<WorldFileKey> terrain = TakePrefixed(&world, "terrain.");
  SetNote(&world, "name", "the file name's stem");  // Parse sets it before reading
  SetGroundChoices(&world, "background");
  world.push_back(ListKey("bounds.min", "[x, y]", kAnyNumber, "m",
                          "lower corner of the world; landmarks exist only inside the bounds",
                          "", "required"));
  world.push_back(ListKey("bounds.max", "[x, y]", kAnyNumber, "m",
                          "upper corner, > bounds.min in both coordinates", "", "required"));
  world.push_back(ItemsKey("regions", "world.regions[]", "ground regions"));
  world.push_back(ItemsKey("objects", "world.objects[]", "trees and steles"));
  grass.push_back(TextureKey(w.grass));
  textureless.push_back(TextureKey(w.textureless));
  terrain.push_back(ItemsKey("hills", "world.terrain.hills[]", "Gaussian bumps"));

  const Hill hill;
  std::vector<WorldFileKey> hills = Keys(HillSchema().Describe("", hill));
  hills.insert(hills.begin(), ListKey("center", "[x, y]", kAnyNumber, "m", "peak position", "",
                                      "required"));

  const Region region;
  const Disc disc;
  std::vector<WorldFileKey> regions = Keys(RegionSchema().Describe("", region));
  SetNote(&regions, "surface", "required");
  SetGroundChoices(&regions, "surface");
  regions.push_back(ListKey("disc.center", "[x, y]", kAnyNumber, "m", "disc centre", "",
                            "required with disc"));
  for (WorldFileKey& k : Keys(DiscSchema().Describe("", disc))) {
    k.default_note = "required with disc";
    regions.push_back(std::move(k));
  }
  regions.push_back(ListKey("polygon", "[[x, y], ...]", kAnyNumber, "m",
                            ">= 3 vertices, either orientation (even-odd inside test)", "",
                            "instead of disc"));

  const ObjectSpec object;
  std::vector<WorldFileKey> common = Keys(ObjectTypeSchema().Describe("", object));
  SetNote(&common, "type", "required");
  const std::vector<WorldFileKey> shared = Keys(ObjectCommonSchema().Describe("", object));
  common.insert(common.end(), shared.begin(), shared.end());
  common.insert(common.begin() + 2, ListKey("position", "[x, y]", kAnyNumber, "m",
                                            "base centre, on the terrain", "", "required"));
  common.push_back(TextureKey(object.model));
  const std::vector<WorldFileKey> tree = Without(Keys(TreeSchema().Describe("", object)), common);
  std::vector<WorldFileKey> stele = Without(Keys(SteleSchema().Describe("", object)), common);
  stele.insert(stele.begin(),
               ListKey("size", "[width, depth, height]", kPositiveNumber, "m",
                       "box extent along its local x and y, and its height",
                       ListText({object.size.x(), object.size.y(), object.size.z()})));

  const TrajectoryShape shape;
  const WorldConfig config;
  std::vector<WorldFileKey> trajectory = Keys(TrajectoryShapeSchema().Describe("", shape));
  const std::vector<WorldFileKey> side = Keys(TrajectorySideSchema().Describe("", config));
  trajectory.insert(trajectory.end(), side.begin(), side.end());
  trajectory.insert(trajectory.begin(),
                    ListKey("waypoints", "[[x, y], ...]", kAnyNumber, "m",
                            "the baseline polyline: >= 2 points inside the bounds, no repeated "
                            "consecutive point",
                            "", "required"));
  trajectory.push_back(ListKey("offsets", "[delta, ...]", kAnyNumber, "m",
                               "the study's offsets; each offset path must stay inside the bounds",
                               "[]"));

  return {{"world", world},
          {"world.surfaces.grass", grass},
          {"world.surfaces.textureless", textureless},
          {"world.terrain", terrain},
          {"world.terrain.hills[]", hills},
          {"world.regions[]", regions},
          {"world.objects[]", common},
          {"world.objects[] (type: tree)", tree},
          {"world.objects[] (type: stele)", stele},
          {"trajectory", trajectory}};
}

}  // namespace vantage::sim
