#include "vantage/solvers/registry.h"

#include <array>

#include "vantage/solvers/ceres_gradient.h"
#include "vantage/solvers/ceres_trust_region.h"
#include "vantage/solvers/gd.h"
#include "vantage/solvers/nlopt_solver.h"
#include "vantage/solvers/sampling.h"

namespace vantage {
namespace {

using Factory = StatusOr<std::unique_ptr<Solver>> (*)(const SolverParams&);

struct Entry {
  const char* name;
  Factory factory;
};

// Prefix of the family of NLopt solvers named by algorithm ("nlopt:LD_SLSQP").
constexpr std::string_view kNloptPrefix = "nlopt:";

StatusOr<std::unique_ptr<Solver>> CreateNloptLbfgs(const SolverParams& params) {
  return NloptSolver::Create("nlopt-lbfgs", "LD_LBFGS", params);
}

// The registry: one line per solver.
constexpr std::array<Entry, 5> kSolvers = {{
    {"gd", &GradientDescentSolver::Create},
    {"ceres-lbfgs", &CeresGradientSolver::Create},
    {"ceres-lm", &CeresTrustRegionSolver::Create},
    {"nlopt-lbfgs", &CreateNloptLbfgs},
    {"sampling", &SamplingSolver::Create},
}};

}  // namespace

StatusOr<std::unique_ptr<Solver>> CreateSolver(std::string_view name,
                                               const SolverParams& params) {
  for (const Entry& e : kSolvers) {
    if (name == e.name) return e.factory(params);
  }
  if (name.substr(0, kNloptPrefix.size()) == kNloptPrefix) {
    return NloptSolver::Create(std::string(name), std::string(name.substr(kNloptPrefix.size())),
                               params);
  }
  std::string valid;
  for (const Entry& e : kSolvers) valid += std::string(e.name) + ", ";
  valid += std::string(kNloptPrefix) + "<NLopt algorithm, e.g. LD_SLSQP>";
  return Status::NotFound("unknown solver '" + std::string(name) + "' (valid: " + valid + ")");
}

std::vector<std::string> SolverNames() {
  std::vector<std::string> names;
  for (const Entry& e : kSolvers) names.emplace_back(e.name);
  return names;
}

}  // namespace vantage
