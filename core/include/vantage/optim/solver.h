#pragma once
// Solver: the pluggable minimiser of a CostGraph.
//
// Implementations live in vantage::solvers (gradient descent as in the paper's Eq. 23-25,
// Ceres, NLopt, sampling) and are created by name from a registry there; algorithms in
// vantage::core (the IGLOV planner) depend only on this interface.
//
// Contract (checked by tests/solvers contract tests for every registered solver):
//  * Solve() minimises graph's objective starting from x (graph.num_parameters() entries);
//    on return x holds the best point the solver found (never worse than the start when the
//    start was feasible), inside the box bounds.
//  * The summary's final_objective is graph.Evaluate(x) at the returned x, and
//    final_gradient_norm the projected-gradient ∞-norm ‖P_box(x − ∇f) − x‖_∞ there (the same
//    stationarity measure for every solver; NaN where the gradient cannot be evaluated).
//  * Numeric failure is reported through `termination`, never by exiting or throwing.
//  * What a solver can pose is declared once, by Capabilities(): Solve() checks the graph
//    against it (constraints, least-squares form, finite bounds) before the implementation
//    (DoSolve) runs, and an unsupported problem is kInvalidProblem naming the feature.
//
// Usage:
//   std::unique_ptr<Solver> s = ...;  // e.g. vantage::CreateSolver("nlopt-lbfgs", params)
//   SolverSummary sum = s->Solve(graph, x);
//   if (!sum.IsUsable()) { /* fall back */ }
//   std::cout << sum.BriefReport() << "\n";   // or FullReport(): one field per line
//   if (s->Capabilities().inequality_constraints) { /* may add gimbal-limit constraints */ }

#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "vantage/common/enum_names.h"
#include "vantage/optim/cost_graph.h"

namespace vantage {

enum class TerminationType {
  kConverged,         // a convergence criterion (gradient, step, function tolerance) was met
  kMaxIterations,     // iteration or evaluation budget exhausted; x is the best found
  kNoProgress,        // stopped without meeting a criterion (line search failure, stall)
  kNumericalFailure,  // non-finite values, failed term evaluations
  kInvalidProblem,    // the problem is malformed or not supported by this solver
};

constexpr std::array<EnumName<TerminationType>, 5> EnumNames(TerminationType) {
  return {{{TerminationType::kConverged, "CONVERGED"},
           {TerminationType::kMaxIterations, "MAX_ITERATIONS"},
           {TerminationType::kNoProgress, "NO_PROGRESS"},
           {TerminationType::kNumericalFailure, "NUMERICAL_FAILURE"},
           {TerminationType::kInvalidProblem, "INVALID_PROBLEM"}}};
}

struct SolverSummary {
  std::string solver;  // registry name of the solver that produced this summary
  TerminationType termination = TerminationType::kInvalidProblem;
  std::string message;
  int iterations = 0;
  int evaluations = 0;  // objective (+gradient) evaluations
  double initial_objective = 0.0;
  double final_objective = 0.0;
  // ‖P_box(x − ∇f(x)) − x‖_∞ at the returned x (0 at a box-constrained stationary point).
  double final_gradient_norm = std::numeric_limits<double>::quiet_NaN();
  double wall_time_seconds = 0.0;

  // Converged or ran out of budget with a finite, not-worse objective.
  bool IsUsable() const;
  // One line: "nlopt-lbfgs: CONVERGED, 12 iterations, 30 evaluations, f 3.2 -> -1.7,
  // |pg| 3e-09, 0.12 ms (...)".
  std::string BriefReport() const;
  // Ceres-style multi-line report: every field on its own line, the objective change and
  // whether the summary is usable.
  std::string FullReport() const;
};

// The problem features a solver supports (declared by the solver, checked by Solver::Solve).
struct SolverCapabilities {
  // Handles CostGraph::constraints() (c(x) <= 0); otherwise a graph with any is rejected.
  bool inequality_constraints = false;
  // Needs every cost term in least-squares form (CostTerm::least_squares_form() != kNone with
  // NumResiduals() >= 1), as trust-region least-squares solvers do.
  bool needs_least_squares = false;
  // Needs finite lower and upper bounds on every coordinate (global search over a box).
  bool needs_finite_bounds = false;
  // Uses the terms' analytic gradients (false: derivative-free).
  bool uses_gradients = true;

  // "constraints yes, least squares no, finite bounds no, gradients yes".
  std::string Describe() const;
};

// Why `graph` is outside `capabilities` (the first unsupported feature, naming the term or
// coordinate), or "" when it is supported.
std::string UnsupportedFeature(const SolverCapabilities& capabilities, const CostGraph& graph);

// The summary of a problem rejected before any step (x untouched): kInvalidProblem with
// `message`; initial and final objective are f(x) where x can be evaluated, NaN otherwise.
// For Solver implementations.
SolverSummary InvalidProblemSummary(std::string_view solver_name, const CostGraph& graph,
                                    std::span<const double> x, std::string message);

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string Name() const = 0;
  virtual SolverCapabilities Capabilities() const = 0;

  // Checks the graph against Capabilities() — an unsupported one is kInvalidProblem, x
  // untouched — then minimises with DoSolve.
  SolverSummary Solve(const CostGraph& graph, std::span<double> x) const;

 protected:
  // The minimisation proper, for a graph within Capabilities().
  virtual SolverSummary DoSolve(const CostGraph& graph, std::span<double> x) const = 0;
};

}  // namespace vantage
