// Planner registry (experiments/planner_factory.h): names, options, errors.
#include "vantage/experiments/planner_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include "vantage/experiments/experiment.h"

namespace vantage {
namespace {

// Iterates over the registry: a planner added with its one registration line is tested here
// without editing this file (no hard-coded count); the paper's five must be there.
TEST(PlannerFactory, CreatesEveryRegisteredPlanner) {
  const std::vector<std::string> names = PlannerNames();
  for (const char* paper : {"pas", "usv", "mst", "rsdt", "iglov"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), paper), names.end()) << paper;
  }
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "duplicate names";
  for (const std::string& n : names) {
    auto p = CreatePlanner(n);
    ASSERT_TRUE(p.ok()) << n << ": " << p.status().ToString();
    EXPECT_EQ((*p)->Name(), n);
  }
}

TEST(PlannerFactory, ParsesOptionsAndNamesBadKeys) {
  EXPECT_TRUE(CreatePlanner("iglov", {{"solver.name", "nlopt:LD_SLSQP"},
                                      {"polynomial.degree", "4"},
                                      {"polynomial.fit", "normal"},
                                      {"polynomial.best_point", "exact"},
                                      {"horizon.variables", "angle-radius"},
                                      {"horizon.constrain_gimbal", "true"},
                                      {"horizon.max_angle_change_deg", "15"},
                                      {"gain.normalization", "none"},
                                      {"sampling.delta_theta_deg", "10"}})
                  .ok());
  PlannerEnvironment seeded;
  seeded.seed = 9;
  EXPECT_TRUE(CreatePlanner("mst", {{"mst.num_samples", "50"}}, seeded).ok());
  auto unknown = CreatePlanner("rsdt", {{"polynomial.degree", "4"}});  // iglov-only key
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("'polynomial.degree'"), std::string::npos);
  auto bad = CreatePlanner("iglov", {{"horizon.lambda_smo", "abc"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("horizon.lambda_smo"), std::string::npos);
  auto choice = CreatePlanner("iglov", {{"polynomial.fit", "svd"}});
  ASSERT_FALSE(choice.ok());
  EXPECT_NE(choice.status().message().find("qr"), std::string::npos);
  // Degree too high for 19 samples per circle: validated by the planner.
  EXPECT_FALSE(CreatePlanner("iglov", {{"polynomial.degree", "19"}}).ok());
  EXPECT_EQ(CreatePlanner("iglov", {{"solver.name", "nope"}}).status().code(),
            StatusCode::kNotFound);
  EXPECT_EQ(CreatePlanner("astar").status().code(), StatusCode::kNotFound);
  // Solver parameters are read as solver.<family>_<key>: a known one is forwarded, an unknown
  // one is an error naming it.
  auto step = CreatePlanner("iglov", {{"solver.name", "gd"}, {"solver.gd_step", "0"}});
  ASSERT_FALSE(step.ok()) << "gd's IsValid rejects step 0";
  EXPECT_NE(step.status().message().find("step"), std::string::npos) << step.status().ToString();
  auto bogus = CreatePlanner("iglov", {{"solver.name", "gd"}, {"solver.gd_bogus_key", "1"}});
  ASSERT_FALSE(bogus.ok());
  EXPECT_NE(bogus.status().message().find("solver.gd_bogus_key"), std::string::npos);
}

TEST(PlannerFactory, HorizonConstraintsNeedASolverThatSupportsThem) {
  // Checked once at creation from the solver's declared capabilities, not by a rejected
  // (and silently replaced) solve in every cycle.
  for (const char* solver : {"gd", "nlopt-lbfgs", "ceres-lbfgs"}) {
    for (const std::pair<const char*, const char*>& option :
         {std::pair{"horizon.constrain_gimbal", "true"},
          std::pair{"horizon.max_angle_change_deg", "15"}}) {
      auto p = CreatePlanner("iglov", {{"solver.name", solver}, {option.first, option.second}});
      ASSERT_FALSE(p.ok()) << solver << " " << option.first;
      EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
      EXPECT_NE(p.status().message().find(std::string("'") + solver + "' does not"),
                std::string::npos)
          << p.status().message();
    }
    EXPECT_TRUE(CreatePlanner("iglov", {{"solver.name", solver}}).ok()) << solver;
  }
  for (const char* solver : {"nlopt:LD_SLSQP", "nlopt:LN_COBYLA", "sampling"}) {
    EXPECT_TRUE(
        CreatePlanner("iglov", {{"solver.name", solver}, {"horizon.constrain_gimbal", "true"}}).ok())
        << solver;
  }
}

TEST(PlannerFactory, OptionsThatSizeAllocationsAreRangeChecked) {
  // `vantage plan --set` reaches the factory directly: these must be errors, not an
  // out-of-memory exit (issue 16 item 3).
  const struct {
    const char* planner;
    const char* key;
    const char* value;
    const char* range;
  } cases[] = {
      {"iglov", "sampling.n_ap", "100000000", "[0, 100]"},
      {"mst", "mst.num_samples", "1000000000", "[1, 100000]"},
      {"usv", "usv.num_yaws", "0", "[1, 3600]"},
      {"iglov", "horizon.length", "101", "[1, 100]"},
      {"iglov", "polynomial.degree", "31", "[1, 30]"},
      {"rsdt", "sampling.n_sp", "1", "[2, 1000]"},
  };
  for (const auto& c : cases) {
    auto p = CreatePlanner(c.planner, {{c.key, c.value}});
    ASSERT_FALSE(p.ok()) << c.key;
    EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument) << c.key;
    const std::string m = p.status().message();
    EXPECT_NE(m.find(std::string("'") + c.key + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("out of range ") + c.range), std::string::npos) << m;
  }
  // The bounds themselves are allowed.
  EXPECT_TRUE(CreatePlanner("iglov", {{"horizon.length", "100"}}).ok());
  EXPECT_TRUE(CreatePlanner("mst", {{"mst.num_samples", "1"}}).ok());
}

TEST(PlannerFactory, IglovPresets) {
  for (const char* preset : {"paper", "release", "release_fixed"}) {
    auto p = CreatePlanner("iglov", {{"planner.preset", preset}});
    ASSERT_TRUE(p.ok()) << preset << ": " << p.status().ToString();
    EXPECT_EQ((*p)->Name(), "iglov");
  }
  auto bad = CreatePlanner("iglov", {{"planner.preset", "github"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'planner.preset'"), std::string::npos)
      << bad.status().ToString();
  EXPECT_NE(bad.status().message().find("paper, release, release_fixed"), std::string::npos)
      << bad.status().ToString();
  EXPECT_FALSE(CreatePlanner("rsdt", {{"planner.preset", "release"}}).ok()) << "iglov-only key";
}

TEST(PlannerFactory, IglovConfigKeysAreValidatedWithTheirKeyAndValues) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"planner.preset=github", "paper, release, release_fixed"},
      {"map.block=rotation", "full, position"},
      {"map.fisher=octomap", "paper, release, release_uncertainty"},
      {"gain.penalty=per_step", "per_sample, per_circle, global"},
      {"horizon.objective=scaled", "raw, normalized"},
      {"solver.gd_line_search=wolfe", "fixed, armijo"},
      {"sampling.theta_max_deg=200", "180"},
  };
  for (const auto& [set, allowed] : bad) {
    StatusOr<Config> c = LoadExperimentConfig("", {set});
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    const Status s = ValidateExperimentConfig(*c);
    ASSERT_FALSE(s.ok()) << set;
    const std::string key = set.substr(0, set.find('='));
    EXPECT_NE(s.message().find("'" + key + "'"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(allowed), std::string::npos) << s.message();
  }
  // gd's keys reach the solver (and only gd's: another solver ignores them).
  StatusOr<Config> gd = LoadExperimentConfig("", {"solver.gd_max_iterations=0"});
  ASSERT_TRUE(gd.ok());
  const Status g = ValidateExperimentConfig(*gd);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.message().find("max_iterations"), std::string::npos) << g.message();
  StatusOr<Config> other =
      LoadExperimentConfig("", {"solver.gd_max_iterations=0", "solver.name=nlopt-lbfgs"});
  ASSERT_TRUE(other.ok());
  EXPECT_TRUE(ValidateExperimentConfig(*other).ok());
  // Every solver parameter is settable as solver.<family>_<key> and reaches only its solver.
  const struct {
    std::vector<std::string> set;
    bool ok;
  } solver_keys[] = {
      {{"solver.gd_step=0"}, false},  // gd's IsValid: step > 0
      {{"solver.gd_step=0.02", "solver.gd_line_search=armijo"}, true},
      {{"solver.gd_step=0", "solver.name=nlopt-lbfgs"}, true},
      {{"solver.name=nlopt-lbfgs", "solver.nlopt_max_evaluations=0"}, false},
      {{"solver.name=nlopt:LN_BOBYQA", "solver.nlopt_max_evaluations=0"}, false},
      {{"solver.name=ceres-lm", "solver.ceres_lm_max_iterations=0"}, false},
      {{"solver.name=sampling", "solver.sampling_cem_samples=1"}, false},
      {{"solver.name=sampling", "solver.sampling_cem_samples=8"}, true},
  };
  for (const auto& c : solver_keys) {
    StatusOr<Config> cfg = LoadExperimentConfig("", c.set);
    ASSERT_TRUE(cfg.ok()) << c.set.back() << ": " << cfg.status().ToString();
    const Status s = ValidateExperimentConfig(*cfg);
    EXPECT_EQ(s.ok(), c.ok) << c.set.back() << ": " << s.ToString();
  }
  // θ_max below Δθ: the schema's requirement, named by both keys as written, where θ_max was set.
  StatusOr<Config> narrow = LoadExperimentConfig("", {"sampling.theta_max_deg=5"});
  ASSERT_TRUE(narrow.ok());
  const Status n = ValidateExperimentConfig(*narrow);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.message().find("--set: keys 'sampling.theta_max_deg' = 5, 'sampling.delta_theta_deg' = 20"),
            std::string::npos)
      << n.message();
  for (const char* good : {"planner.preset=release", "planner.preset=release_fixed",
                           "map.block=position", "map.fisher=release",
                           "map.fisher=release_uncertainty", "sampling.theta_max_deg=60",
                           "gain.penalty=global", "horizon.objective=normalized",
                           "solver.gd_line_search=armijo"}) {
    StatusOr<Config> c = LoadExperimentConfig("", {good});
    ASSERT_TRUE(c.ok());
    EXPECT_TRUE(ValidateExperimentConfig(*c).ok()) << good;
  }
}

}  // namespace
}  // namespace vantage
