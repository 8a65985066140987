#include "vantage/experiments/planner_factory.h"

#include <array>
#include <numbers>
#include <set>

#include "vantage/experiments/planner_options.h"
#include "vantage/planning/planners.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

// The paper's solver (Eq. 23-25).
constexpr const char* kDefaultSolver = "gd";

template <typename O>
std::vector<OptionInfo> Describe() {
  return O::Schema().Describe();
}

StatusOr<std::unique_ptr<Planner>> MakePas(const OptionSource& src, const PlannerEnvironment& env) {
  PasOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(PasOptions::Schema(), src, env, &o));
  return CreatePasPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeUsv(const OptionSource& src, const PlannerEnvironment& env) {
  UsvOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(UsvOptions::Schema(), src, env, &o));
  return CreateUsvPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeMst(const OptionSource& src, const PlannerEnvironment& env) {
  MstOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(MstOptions::Schema(), src, env, &o));
  return CreateMstPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeRsdt(const OptionSource& src, const PlannerEnvironment& env) {
  RsdtOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(RsdtOptions::Schema(), src, env, &o));
  return CreateRsdtPlanner(o);
}

// The horizon solver: `solver.name` and its options `solver.<family>_<key>`.
struct IglovSolverChoice {
  std::string name = kDefaultSolver;
};
const OptionSchema<IglovSolverChoice>& IglovSolverSchema() {
  static const OptionSchema<IglovSolverChoice> s = OptionSchema<IglovSolverChoice>().Add(
      {.key = "solver.name", .doc = "IGLOV horizon solver: a registry name (docs/solvers.md)"},
      &IglovSolverChoice::name);
  return s;
}

StatusOr<std::unique_ptr<Planner>> MakeIglov(const OptionSource& src, const PlannerEnvironment& env) {
  IglovOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(IglovOptions::Schema(), src, env, &o));
  IglovSolverChoice solver_choice;
  VANTAGE_RETURN_IF_ERROR(IglovSolverSchema().Read(src, &solver_choice));
  const PrefixedOptionSource solver_options(src, std::string(kSolverOptionKeyPrefix) +
                                                     SolverOptionPrefix(solver_choice.name));
  auto solver = CreateSolver(solver_choice.name, solver_options);
  if (!solver.ok()) return solver.status();
  return CreateIglovPlanner(o, std::move(*solver));
}

std::vector<OptionInfo> DescribeIglov() {
  std::vector<OptionInfo> out = IglovOptions::Schema().Describe();
  for (OptionInfo& i : IglovSolverSchema().Describe()) out.push_back(std::move(i));
  return out;
}

using PlannerMaker = StatusOr<std::unique_ptr<Planner>> (*)(const OptionSource&,
                                                             const PlannerEnvironment&);
struct PlannerEntry {
  const char* name;
  PlannerMaker make;
  std::vector<OptionInfo> (*describe)();
};

// The registry: one line per planner (docs/recipes.md).
const std::array<PlannerEntry, 5> kPlanners = {{
    {"pas", &MakePas, &Describe<PasOptions>},
    {"usv", &MakeUsv, &Describe<UsvOptions>},
    {"mst", &MakeMst, &Describe<MstOptions>},
    {"rsdt", &MakeRsdt, &Describe<RsdtOptions>},
    {"iglov", &MakeIglov, &DescribeIglov},
}};

}  // namespace

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : kPlanners) names.emplace_back(e.name);
  return names;
}

StatusOr<std::unique_ptr<Planner>> CreatePlanner(std::string_view name, const OptionSource& options,
                                                 const PlannerEnvironment& environment) {
  for (const PlannerEntry& e : kPlanners) {
    if (name == e.name) return e.make(options, environment);
  }
  std::string names;
  for (const std::string& n : PlannerNames()) names += (names.empty() ? "" : ", ") + n;
  return Status::NotFound("unknown planner '" + std::string(name) + "' (known: " + names + ")");
}

StatusOr<std::unique_ptr<Planner>> CreatePlanner(std::string_view name, const PlannerParams& params,
                                                 const PlannerEnvironment& environment) {
  const MapOptionSource source(params, "planner '" + std::string(name) + "'");
  auto planner = CreatePlanner(name, source, environment);
  if (!planner.ok()) return planner;
  VANTAGE_RETURN_IF_ERROR(source.CheckAllUsed());
  return planner;
}

Status CheckPlannerOptions(const OptionSource& options) {
  // Every planner's options: the largest structs cover the shared keys.
  IglovOptions iglov;
  VANTAGE_RETURN_IF_ERROR(IglovOptions::Schema().Read(options, &iglov));
  UsvOptions usv;
  VANTAGE_RETURN_IF_ERROR(UsvOptions::Schema().Read(options, &usv));
  MstOptions mst;
  return MstOptions::Schema().Read(options, &mst);
}

std::vector<OptionInfo> PlannerOptionInfo(std::string_view planner) {
  for (const PlannerEntry& e : kPlanners) {
    if (planner == e.name) return e.describe();
  }
  return {};
}

std::vector<OptionInfo> PlannerOptionInfo() {
  std::vector<OptionInfo> out;
  std::set<std::string> seen;
  for (const PlannerEntry& e : kPlanners) {
    for (OptionInfo& i : e.describe()) {
      if (seen.insert(i.key).second) out.push_back(std::move(i));
    }
  }
  return out;
}

}  // namespace vantage
