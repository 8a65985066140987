#pragma once
// Name-based registry of vantage::Solver implementations (core/include/vantage/optim/solver.h).
//
// Registered names (docs/solvers.md lists every parameter and its default):
//   gd           fixed-step projected gradient descent, the paper's Eq. 23-25   (gd.h)
//   ceres-lbfgs  ceres::GradientProblemSolver: LBFGS, BFGS or nonlinear CG      (ceres_gradient.h)
//   ceres-lm     ceres::Problem trust region (Levenberg-Marquardt or dogleg) on
//                the terms' least-squares forms                                 (ceres_trust_region.h)
//   nlopt-lbfgs  NLopt LD_LBFGS                                                 (nlopt_solver.h)
//   nlopt:<ALG>  any NLopt algorithm by its NLopt name, e.g. nlopt:LD_SLSQP,
//                nlopt:LN_BOBYQA, nlopt:GN_DIRECT_L                             (nlopt_solver.h)
//   sampling     derivative-free seeded random search + cross-entropy method    (sampling.h)
//
// Usage:
//   StatusOr<std::unique_ptr<Solver>> solver =
//       vantage::CreateSolver("nlopt:LD_SLSQP", {{"xtol_rel", "1e-10"}});
//   if (!solver.ok()) return solver.status();   // NotFound / InvalidArgument naming the key
//   SolverSummary summary = (*solver)->Solve(graph, x);

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/optim/solver.h"
#include "vantage/solvers/solver_params.h"

namespace vantage {

// Creates the solver registered as `name`, configured by `params`.
// Unknown name → NotFound listing the valid names; unknown or malformed parameter →
// InvalidArgument naming the key.
StatusOr<std::unique_ptr<Solver>> CreateSolver(std::string_view name,
                                               const SolverParams& params = {});

// The registered names, in registry order. The "nlopt:<ALGORITHM>" family is not expanded
// (any NLopt algorithm name is accepted after the prefix).
std::vector<std::string> SolverNames();

}  // namespace vantage
