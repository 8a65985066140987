#include "vantage/solvers/gd.h"

#include <algorithm>
#include <cmath>

#include "param_reader.h"
#include "solve_common.h"

namespace vantage {

bool GradientDescentSolver::Options::IsValid(std::string* error) const {
  if (!(step > 0.0)) {
    *error = "step must be > 0 (got " + std::to_string(step) + ")";
    return false;
  }
  if (max_iterations < 1) {
    *error = "max_iterations must be >= 1 (got " + std::to_string(max_iterations) + ")";
    return false;
  }
  if (!(gradient_tolerance >= 0.0)) {
    *error = "gradient_tolerance must be >= 0";
    return false;
  }
  return true;
}

StatusOr<GradientDescentSolver::Options> GradientDescentSolver::Options::FromParams(
    const SolverParams& params) {
  Options o;
  internal::ParamReader r("gd", params);
  VANTAGE_RETURN_IF_ERROR(r.Read("step", &o.step));
  VANTAGE_RETURN_IF_ERROR(r.Read("max_iterations", &o.max_iterations));
  VANTAGE_RETURN_IF_ERROR(r.Read("gradient_tolerance", &o.gradient_tolerance));
  VANTAGE_RETURN_IF_ERROR(r.Finish());
  std::string error;
  if (!o.IsValid(&error)) return r.Invalid(error);
  return o;
}

StatusOr<std::unique_ptr<Solver>> GradientDescentSolver::Create(const SolverParams& params) {
  return internal::CreateFromParams<GradientDescentSolver>(params);
}

SolverSummary GradientDescentSolver::Solve(const CostGraph& graph, std::span<double> x) const {
  if (!graph.constraints().empty()) {
    return internal::RejectProblem(Name(), graph, x, "gd does not support inequality constraints");
  }
  const Options o = options_;
  return internal::RunSolve(
      Name(), graph, x, [&graph, o](internal::TrackedObjective& objective, std::span<double> xk) {
        internal::SolveOutcome out;
        const size_t n = xk.size();
        std::vector<double> grad(n), trial(n);
        const std::vector<double>& lo = graph.lower_bounds();
        const std::vector<double>& hi = graph.upper_bounds();
        double f = 0.0;
        if (!objective.Evaluate(xk, &f, grad)) {
          out.termination = TerminationType::kNumericalFailure;
          out.message = "gradient evaluation failed at the start";
          return out;
        }
        for (int k = 0; k < o.max_iterations; ++k) {
          // Projected gradient ∞-norm: ‖P(x − ∇f) − x‖_∞ (equals ‖∇f‖_∞ in the interior).
          double pg = 0.0;
          for (size_t i = 0; i < n; ++i) {
            pg = std::max(pg, std::abs(std::clamp(xk[i] - grad[i], lo[i], hi[i]) - xk[i]));
          }
          if (pg <= o.gradient_tolerance) {
            out.termination = TerminationType::kConverged;
            out.message = "projected gradient below gradient_tolerance";
            return out;
          }
          for (size_t i = 0; i < n; ++i) {
            trial[i] = std::clamp(xk[i] - o.step * grad[i], lo[i], hi[i]);
          }
          std::copy(trial.begin(), trial.end(), xk.begin());
          out.iterations = k + 1;
          if (!objective.Evaluate(xk, &f, grad)) {
            out.termination = TerminationType::kNumericalFailure;
            out.message = "the objective cannot be evaluated at iteration " +
                          std::to_string(k + 1) + " (step too large?)";
            return out;
          }
        }
        out.termination = TerminationType::kMaxIterations;
        out.message = "max_iterations reached";
        return out;
      });
}

}  // namespace vantage
