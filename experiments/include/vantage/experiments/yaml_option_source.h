#pragma once
// A YAML mapping as an OptionSource (vantage/common/options.h), for the readers of YAML files
// that are not layered Configs (world files). Nested mappings are flattened to dotted keys, as
// the Config does, so that one schema declares `terrain.amplitude` and reads
//
//   world:
//     terrain: {type: rough, amplitude: 0.1}
//
// from the source of the `world` mapping. Each value names its file and line, and the key
// path from the top of the file, in the schema's messages:
//
//   sim1.yaml:5: key 'world.terrain.amplitude': -1 is out of range [0, inf]
//
// Lists are not option values: a structural reader takes them with Node() and reads their
// elements (a list item that is a mapping through its own YamlOptionSource, a number through
// ReadYamlNumber). Every key read or taken is remembered; CheckAllUsed() then rejects the
// others (typos, a key of another object type) and a list where a single value belongs.
//
//   StatusOr<YamlOptionSource> world = YamlOptionSource::Create(root["world"], "world", file);
//   VANTAGE_RETURN_IF_ERROR(WorldSchema().Read(*world, &options));
//   std::optional<YAML::Node> regions = world->Node("regions");
//   VANTAGE_RETURN_IF_ERROR(world->CheckAllUsed());

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "vantage/common/options.h"
#include "vantage/common/status.h"

namespace vantage {

// "<source>:<line>" of a node (1-based line; yaml-cpp counts from 0).
inline std::string YamlWhere(const std::string& source, const YAML::Node& node) {
  return source + ":" + std::to_string(node.Mark().line + 1);
}

// A node in YAML flow form ("[1, 2]"), for messages.
inline std::string YamlFlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// The schema's message form for a problem the structure shows (a missing key, a list of the
// wrong length): InvalidArgument "<where>: key '<key>': <problem>".
inline Status YamlKeyError(const std::string& where, const std::string& key,
                           const std::string& problem) {
  return options_internal::Bad(OptionValue{key, "", where}, problem);
}

class YamlOptionSource final : public OptionSource {
 public:
  // `node` must be a mapping (a null node reads as an empty one); `path` is its key path in
  // the file ("world", "world.regions[0]"; "" for the top level), `source` the file name.
  static StatusOr<YamlOptionSource> Create(const YAML::Node& node, std::string path,
                                           std::string source) {
    YamlOptionSource s(node, std::move(path), std::move(source));
    if (!node.IsNull() && !node.IsMap()) {
      return YamlKeyError(YamlWhere(s.source_, node), s.path_.empty() ? "<top level>" : s.path_,
                          "expected a mapping");
    }
    if (node.IsMap()) s.Flatten(node, "");
    return s;
  }

  // A scalar value (key relative to this mapping, dotted for nested ones); a null value
  // (`key:` with nothing after it) counts as not set.
  std::optional<OptionValue> Get(const std::string& key) const override {
    asked_.insert(key);
    const auto it = leaves_.find(key);
    if (it == leaves_.end() || it->second.value.IsNull()) return std::nullopt;
    const YAML::Node& v = it->second.value;
    // A list where a value belongs: its flow text fails any number/boolean/name parse, and
    // CheckAllUsed() rejects it for text options.
    return OptionValue{KeyPath(key), v.IsScalar() ? v.Scalar() : YamlFlowText(v),
                       YamlWhere(source_, v)};
  }

  // The list or mapping at `key` for a structural reader (a mapping taken so is the reader's
  // to check, with all its keys); nullopt when absent or null.
  std::optional<YAML::Node> Node(const std::string& key) const {
    asked_.insert(key);
    taken_.insert(key);
    if (const auto it = leaves_.find(key); it != leaves_.end() && !it->second.value.IsNull()) {
      return it->second.value;
    }
    if (const auto it = maps_.find(key); it != maps_.end()) return it->second;
    return std::nullopt;
  }

  // Whether `key` is set (a value, list or mapping), without marking it read.
  bool Has(const std::string& key) const {
    const auto it = leaves_.find(key);
    return (it != leaves_.end() && !it->second.value.IsNull()) || maps_.count(key) != 0;
  }

  // An error about `key` at its line, or at this mapping's line when the key is absent.
  Status Error(const std::string& key, const std::string& problem) const {
    YAML::Node at = node_;
    if (const auto it = leaves_.find(key); it != leaves_.end()) {
      at = it->second.value;
    } else if (const auto m = maps_.find(key); m != maps_.end()) {
      at = m->second;
    }
    return YamlKeyError(YamlWhere(source_, at), KeyPath(key), problem);
  }
  Status Missing(const std::string& key) const { return Error(key, "missing required key"); }

  // "world.terrain.amplitude" for "terrain.amplitude" in the `world` mapping.
  std::string KeyPath(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& source() const { return source_; }

  // The first key neither read nor taken, as MapOptionSource says it: "<file>:<line>: unknown
  // key 'world.terrain.amplitud' (valid: amplitude, base_height, ...)" (the keys asked for in
  // the same mapping, nested ones dotted); a value where a mapping belongs is "expected a mapping", a list read as
  // a value "expected a single value".
  Status CheckAllUsed() const {
    for (const auto& [key, leaf] : leaves_) {
      if (InTakenMapping(key)) continue;  // the structural reader's
      if (asked_.count(key) != 0) {
        if (taken_.count(key) == 0 && !leaf.value.IsNull() && !leaf.value.IsScalar()) {
          return Error(key, "expected a single value, got '" + YamlFlowText(leaf.value) + "'");
        }
        continue;
      }
      const std::string parent = Parent(key);
      std::set<std::string> valid;
      bool is_parent = false;  // a value where a mapping of asked keys belongs
      for (const std::string& a : asked_) {
        if (a.rfind(key + ".", 0) == 0) is_parent = true;
        if (parent.empty()) {
          valid.insert(a);
        } else if (a.rfind(parent + ".", 0) == 0) {
          valid.insert(a.substr(parent.size() + 1));
        }
      }
      if (is_parent) return Error(key, "expected a mapping");
      std::string list;
      for (const std::string& v : valid) list += (list.empty() ? "" : ", ") + v;
      return Status::InvalidArgument(YamlWhere(source_, leaf.key) + ": unknown key '" +
                                     KeyPath(key) + "' (valid: " + list + ")");
    }
    // An empty mapping no key is asked under (its leaves, if any, were checked above).
    for (const auto& [key, map] : maps_) {
      if (InTakenMapping(key) || taken_.count(key) != 0) continue;
      bool known = false;
      for (const std::string& a : asked_) known = known || a.rfind(key + ".", 0) == 0;
      if (!known) {
        return Status::InvalidArgument(YamlWhere(source_, map) + ": unknown key '" +
                                       KeyPath(key) + "'");
      }
    }
    return Status::Ok();
  }

 private:
  // yaml-cpp's Node assignment is not noexcept (it may allocate); Leaf is only copied while
  // flattening, under the loader's own error handling.
  struct Leaf {  // NOLINT(bugprone-exception-escape)
    YAML::Node key;    // for the line of an unknown key
    YAML::Node value;  // scalar, list or null
  };

  YamlOptionSource(const YAML::Node& node, std::string path, std::string source)
      : node_(node), path_(std::move(path)), source_(std::move(source)) {}

  void Flatten(const YAML::Node& map, const std::string& prefix) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = prefix + it->first.Scalar();
      if (it->second.IsMap()) {
        maps_[key] = it->second;
        Flatten(it->second, key + ".");
      } else {
        leaves_[key] = Leaf{it->first, it->second};
      }
    }
  }

  bool InTakenMapping(const std::string& key) const {
    for (std::string p = Parent(key); !p.empty(); p = Parent(p)) {
      if (taken_.count(p) != 0 && maps_.count(p) != 0) return true;
    }
    return false;
  }

  static std::string Parent(const std::string& key) {
    const std::size_t dot = key.rfind('.');
    return dot == std::string::npos ? "" : key.substr(0, dot);
  }

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::map<std::string, Leaf> leaves_;       // flattened keys → scalars, lists, nulls
  std::map<std::string, YAML::Node> maps_;   // flattened keys of nested mappings
  mutable std::set<std::string> asked_;      // read (Get) or taken (Node)
  mutable std::set<std::string> taken_;      // taken as structure (Node)
};

// One number of a list (`key` its path, e.g. "world.bounds.min[1]"), read, range-checked and
// reported as the option `spec` declares (spec.key is ignored).
inline Status ReadYamlNumber(const YAML::Node& n, const std::string& key, OptionSpec spec,
                             const std::string& source, double* out) {
  struct Number {
    double value = 0.0;
  };
  spec.key = key;
  const OptionSchema<Number> schema = OptionSchema<Number>().Add(spec, &Number::value);
  const std::map<std::string, std::string> values{
      {key, n.IsScalar() ? n.Scalar() : YamlFlowText(n)}};
  Number v{*out};
  VANTAGE_RETURN_IF_ERROR(schema.Read(MapOptionSource(values, YamlWhere(source, n)), &v));
  *out = v.value;
  return Status::Ok();
}

}  // namespace vantage
