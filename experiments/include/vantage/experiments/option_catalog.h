#pragma once
// The catalogue of every declared option (vantage/common/options.h): the planners' and the
// solvers' schemas. LoadExperimentConfig declares them in the Config (so that keys without a
// YAML default may be set), and `vantage options --markdown` renders them as the reference
// section of docs/configs.md (a ctest checks that the committed file is current);
// `vantage options --markdown --world` renders the world file's keys (sim::WorldFileOptionInfo)
// in the same tables as the reference section of docs/simulation.md.
//
// Usage:
//   for (const OptionInfo& o : vantage::DeclaredOptions()) std::cout << o.key << "\n";
//   std::string md = vantage::OptionsReference(*LoadExperimentConfig("", {}));
//   std::string world_md = vantage::WorldFileReference();

#include <string>
#include <vector>

#include "vantage/common/options.h"
#include "vantage/experiments/config.h"

namespace vantage {

// Every declaration, each key once, in declaration order.
std::vector<OptionInfo> DeclaredOptions();

// Markdown tables of DeclaredOptions(), one per top-level section ("sampling", "solver", ...).
// The default column is the value of `defaults` (configs/defaults.yaml) where it has the key,
// and the Options struct's member initializer (marked) where it does not.
std::string OptionsReference(const Config& defaults);

// Markdown tables of sim::WorldFileOptionInfo(), one per world-file block ("world",
// "world.terrain.hills[]", ...). The default column is the member initializer the loader starts
// from, or the key's note ("required", "the file name's stem").
std::string WorldFileReference();

}  // namespace vantage
