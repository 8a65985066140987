// Every numeric value a user can set (YAML or --set) that a run rejects is rejected with a
// message naming the key it was given under: the options schema's range checks and its
// cross-field requirements (vantage/common/options.h), not a struct's IsValid, whose messages
// name C++ members ("sampling.sector_half_angle", in radians) a user never wrote.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "vantage/common/options.h"
#include "vantage/experiments/experiment.h"
#include "vantage/experiments/option_catalog.h"

namespace vantage {
namespace {

// Values around the usual boundaries (0, 1, negative, huge, odd, the declared bounds).
std::vector<std::string> Candidates(const OptionInfo& o) {
  std::vector<std::string> out = {"-1", "0", "1", "2", "3", "7", "1000000"};
  if (o.type == OptionType::kReal) {
    for (const char* v : {"-0.5", "0.001", "0.5", "1.5", "89.5", "90", "179.5", "360"}) out.push_back(v);
  }
  // The declared bounds themselves ("[lo, hi]" or "(lo, hi]"), which the range check accepts
  // (but an open one) and a check across keys may not.
  if (o.range.size() > 2) {
    const std::string inner = o.range.substr(1, o.range.size() - 2);
    const size_t comma = inner.find(", ");
    if (comma != std::string::npos) {
      for (const std::string& b : {inner.substr(0, comma), inner.substr(comma + 2)}) {
        if (b != "inf" && b != "-inf") out.push_back(b);
      }
    }
  }
  return out;
}

// The planner that reads a key (planner.name = iglov reads the shared keys too).
std::string PlannerReading(const std::string& key) {
  for (const char* p : {"usv", "mst"}) {
    if (key.rfind(std::string(p) + ".", 0) == 0) return p;
  }
  return "iglov";
}

// The solver whose family prefix a solver key carries ("solver.nlopt_..." -> nlopt-lbfgs).
std::vector<std::string> SolverFor(const std::string& key) {
  const std::vector<std::pair<std::string, std::string>> families = {
      {"solver.gd_", "gd"}, {"solver.nlopt_", "nlopt-lbfgs"}, {"solver.ceres_lm_", "ceres-lm"},
      {"solver.ceres_lbfgs_", "ceres-lbfgs"}, {"solver.sampling_", "sampling"}};
  for (const auto& [prefix, name] : families) {
    if (key.rfind(prefix, 0) == 0) return {"solver.name=" + name};
  }
  return {};
}

TEST(OptionErrors, EveryRejectedValueNamesItsKey) {
  int rejected = 0;
  for (const OptionInfo& o : DeclaredOptions()) {
    if (o.type != OptionType::kReal && o.type != OptionType::kInt) continue;
    for (const std::string& value : Candidates(o)) {
      std::vector<std::string> sets = {"planner.name=" + PlannerReading(o.key)};
      for (const std::string& s : SolverFor(o.key)) sets.push_back(s);
      sets.push_back(o.key + "=" + value);
      StatusOr<Config> config = LoadExperimentConfig("", sets);
      Status st = config.ok() ? ValidateExperimentConfig(*config) : config.status();
      if (st.ok()) continue;
      ++rejected;
      EXPECT_NE(st.message().find("'" + o.key + "'"), std::string::npos)
          << o.key << "=" << value << ": " << st.message();
    }
  }
  // The loop must have exercised the checks (the declared ranges reject -1 for most keys).
  EXPECT_GT(rejected, 50);
}

}  // namespace
}  // namespace vantage
