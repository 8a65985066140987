// The option declarations against configs/defaults.yaml (issue 13): every declared key the
// YAML defines has the declared type, and the YAML default equals the Options struct's member
// initializer, except for the keys listed (deliberate differences, each with its reason).
#include "vantage/experiments/option_catalog.h"

#include <gtest/gtest.h>

#include <set>

#include "vantage/experiments/experiment.h"
#include "vantage/experiments/planner_options.h"
#include "vantage/solvers/gd.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

// Keys whose value as the runs' YAML default reads it differs from the struct's default.
template <typename S>
std::set<std::string> DefaultsThatDiffer(const OptionSchema<S>& schema, const OptionSource& yaml,
                                         const std::string& prefix = "") {
  S from_yaml;
  const Status st = schema.Read(yaml, &from_yaml);
  EXPECT_TRUE(st.ok()) << st.ToString();
  const std::vector<OptionInfo> a = schema.Describe(prefix);
  const std::vector<OptionInfo> b = schema.Describe(prefix, from_yaml);
  std::set<std::string> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].default_text != b[i].default_text) out.insert(a[i].key);
  }
  return out;
}

TEST(OptionCatalog, YamlDefaultsHaveTheDeclaredTypes) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  std::set<std::string> keys;
  for (const OptionInfo& o : DeclaredOptions()) {
    EXPECT_TRUE(keys.insert(o.key).second) << "declared twice: " << o.key;
    const Config::Entry* e = c->Find(o.key);
    if (e == nullptr) continue;  // no YAML default: the member initializer
    switch (o.type) {
      case OptionType::kBool: EXPECT_EQ(e->type, Config::Type::kBool) << o.key; break;
      case OptionType::kInt: EXPECT_EQ(e->type, Config::Type::kInt) << o.key; break;
      case OptionType::kReal: EXPECT_EQ(e->type, Config::Type::kReal) << o.key; break;
      case OptionType::kString: EXPECT_EQ(e->type, Config::Type::kString) << o.key; break;
    }
  }
  // A declared key without a YAML default is settable, and then validated by its declaration.
  StatusOr<Config> set = LoadExperimentConfig("", {"solver.gd_step=0.02"});
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_EQ(set->Find("solver.gd_step")->text, "0.02");
  EXPECT_EQ(set->Where("solver.gd_step"), "--set");
  StatusOr<Config> typo = LoadExperimentConfig("", {"solver.gd_stpe=0.02"});
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.status().message().find("did you mean 'solver.gd_step'"), std::string::npos)
      << typo.status().message();
  // ... and absent from the resolved text until set (run ids of existing configs unchanged).
  EXPECT_EQ(c->ToYaml().find("gd_step"), std::string::npos);
}

TEST(OptionCatalog, YamlDefaultsEqualTheStructDefaults) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  // polynomial.best_point_window: the struct searches the whole circle (∞); the YAML's 100
  // sample spacings is as much for any n_sp <= 100 (docs/configs.md).
  EXPECT_EQ(DefaultsThatDiffer(IglovOptions::Schema(), *c),
            (std::set<std::string>{"polynomial.best_point_window"}));
  EXPECT_TRUE(DefaultsThatDiffer(UsvOptions::Schema(), *c).empty());
  EXPECT_TRUE(DefaultsThatDiffer(MstOptions::Schema(), *c).empty());
  const PrefixedOptionSource gd(*c, std::string(kSolverOptionKeyPrefix) + SolverOptionPrefix("gd"));
  EXPECT_TRUE(DefaultsThatDiffer(GradientDescentSolver::Options::Schema(), gd).empty());
}

TEST(OptionCatalog, ReferenceListsEveryDeclaration) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok());
  const std::string md = OptionsReference(*c);
  for (const OptionInfo& o : DeclaredOptions()) {
    EXPECT_NE(md.find("| `" + o.key + "` |"), std::string::npos) << o.key;
  }
  EXPECT_NE(md.find("| `solver.gd_step` | real | `0.01` (no YAML default) |"), std::string::npos);
  EXPECT_NE(md.find("| `horizon.length` | integer | `6` | [1, 100] |"), std::string::npos);
}

}  // namespace
}  // namespace vantage
