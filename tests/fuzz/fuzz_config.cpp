// libFuzzer target: the YAML config loader (experiments/src/config.cpp, called, not changed):
// the input is merged as a layer over the schema (configs/defaults.yaml), as a scenario or
// sweep file would be, then resolved, hashed and read back.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "vantage/experiments/config.h"

namespace {

const vantage::Config& Defaults() {
  static const vantage::Config defaults = [] {
    std::ifstream in(std::string(VANTAGE_SOURCE_DIR) + "/configs/defaults.yaml");
    std::stringstream text;
    text << in.rdbuf();
    vantage::StatusOr<vantage::Config> c = vantage::Config::FromYaml(text.str(), "<defaults>");
    if (!c.ok()) __builtin_trap();
    return *c;
  }();
  return defaults;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The schema layer itself from arbitrary text.
  (void)vantage::Config::FromYaml(text, "fuzz-schema");
  vantage::Config config = Defaults();
  if (config.MergeYaml(text, "fuzz").ok()) {
    const std::string yaml = config.ToYaml();
    (void)config.Hash();
    for (const auto& [key, entry] : config.entries()) (void)config.Where(key);
    // The resolved YAML must load again (the runner saves it with every run).
    vantage::StatusOr<vantage::Config> again = vantage::Config::FromYaml(yaml, "resolved");
    if (!again.ok()) __builtin_trap();
  }
  // --set style assignments from the first line.
  const std::string_view first = text.substr(0, text.find('\n'));
  (void)config.Set(first);
  return 0;
}
