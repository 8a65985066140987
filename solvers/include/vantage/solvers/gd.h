#pragma once
// GradientDescentSolver ("gd"): the paper's fixed-step gradient descent (Eq. 23-25),
// projected onto the box bounds:
//
//     x_{k+1} = P_box( x_k − step · ∇f(x_k) )
//
// Eq. 23 writes the update with unit step and the weights λ_info, λ_smo as the only scaling;
// here the weights live in the cost terms and `step` is explicit (step = 1 reproduces Eq. 23
// literally). A fixed step converges only for step < 2/L (L: Lipschitz constant of ∇f);
// the solver does not adapt it — that is the point of the baseline.
//
// Stops when the projected-gradient step ‖P_box(x − ∇f) − x‖_∞ ≤ gradient_tolerance
// (kConverged), after max_iterations (kMaxIterations), or when an iterate cannot be evaluated
// (kNumericalFailure, e.g. divergence). Inequality constraints are not supported
// (kInvalidProblem). The best point seen is returned.
//
// Usage:
//   auto solver = vantage::CreateSolver("gd", {{"step", "0.01"}, {"max_iterations", "500"}});

#include <memory>
#include <string>

#include "vantage/common/status.h"
#include "vantage/optim/solver.h"
#include "vantage/solvers/solver_params.h"

namespace vantage {

class GradientDescentSolver final : public Solver {
 public:
  struct Options {
    // "step": fixed step length (> 0). Default 0.01: stable (< 2/L) for the IGLOV horizon with
    // λ_smo = 0.12 and radii up to ~6 m, whose smoothness Hessian has norm ≲ 60.
    double step = 0.01;
    // "max_iterations": gradient steps (>= 1).
    int max_iterations = 200;
    // "gradient_tolerance": stop when ‖P_box(x − ∇f) − x‖_∞ (the ∞-norm of ∇f in the
    // interior) is at most this (>= 0).
    double gradient_tolerance = 1e-8;

    bool IsValid(std::string* error) const;
    // Reads the keys above from `params`; InvalidArgument naming a bad or unknown key.
    static StatusOr<Options> FromParams(const SolverParams& params);
  };

  explicit GradientDescentSolver(Options options) : options_(options) {}
  static StatusOr<std::unique_ptr<Solver>> Create(const SolverParams& params);

  std::string Name() const override { return "gd"; }
  SolverSummary Solve(const CostGraph& graph, std::span<double> x) const override;

 private:
  Options options_;
};

}  // namespace vantage
