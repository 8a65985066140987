#include "vantage/solvers/gd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solve_common.h"

namespace vantage {
namespace {

// ‖P_box(x − g) − x‖_∞: the ∞-norm of the gradient in the interior, 0 at a bound-constrained
// stationary point.
double ProjectedGradientNorm(std::span<const double> x, const std::vector<double>& g,
                             const std::vector<double>& lo, const std::vector<double>& hi) {
  double pg = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    pg = std::max(pg, std::abs(std::clamp(x[i] - g[i], lo[i], hi[i]) - x[i]));
  }
  return pg;
}

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

// How the line search of one iteration ended.
enum class StepOutcome { kAccepted, kNotEvaluable, kNoDecrease };

// The line search of one iteration from xk (value f, gradient grad): the projected step
// x⁺ = clamp(xk − α∇f) into trial (value f_trial, gradient trial_grad); with Armijo, α shrinks
// by backtrack_factor until the sufficient decrease holds (at most max_backtracks times).
StepOutcome SearchStep(const GradientDescentSolver::Options& o,
                       internal::TrackedObjective& objective, std::span<const double> xk,
                       double f, const std::vector<double>& grad, const std::vector<double>& lo,
                       const std::vector<double>& hi, double* alpha, std::vector<double>* trial,
                       double* f_trial, std::vector<double>* trial_grad) {
  const bool armijo = o.line_search == GradientDescentSolver::LineSearch::kArmijo;
  const size_t n = xk.size();
  for (int b = 0; b <= (armijo ? o.max_backtracks : 0); ++b) {
    double decrease = 0.0;  // ∇fᵀ(x − x⁺) ≥ 0: the linear model's decrease
    for (size_t i = 0; i < n; ++i) {
      (*trial)[i] = std::clamp(xk[i] - *alpha * grad[i], lo[i], hi[i]);
      decrease += grad[i] * (xk[i] - (*trial)[i]);
    }
    const bool evaluable = objective.Evaluate(*trial, f_trial, *trial_grad);
    if (!armijo) return evaluable ? StepOutcome::kAccepted : StepOutcome::kNotEvaluable;
    if (evaluable && *f_trial <= f - o.armijo_c * decrease) return StepOutcome::kAccepted;
    *alpha *= o.backtrack_factor;
  }
  return StepOutcome::kNoDecrease;
}

}  // namespace

bool GradientDescentSolver::Options::IsValid(std::string* error) const {
  return Schema().Check(*this, error);
}

const OptionSchema<GradientDescentSolver::Options>& GradientDescentSolver::Options::Schema() {
  using O = Options;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "line_search",
                .doc = "fixed (the paper's Eq. 23-25 step) or armijo (converges)"},
               &O::line_search)
          .Add({.key = "step",
                .doc = "the fixed step, or armijo's first trial step (> 0)",
                .lo = 0.0,
                .lo_open = true},
               &O::step)
          .Add({.key = "max_iterations", .doc = "gradient steps per solve (>= 1)", .lo = 1},
               &O::max_iterations)
          .Add({.key = "gradient_tolerance",
                .doc = "stop at this projected-gradient ∞-norm (>= 0; use >= 1e-6 with armijo)",
                .lo = 0.0},
               &O::gradient_tolerance)
          .Add({.key = "function_tolerance",
                .doc = "stop when a step decreases f by at most this × max(|f|, 1); 0 = off",
                .lo = 0.0},
               &O::function_tolerance)
          .Add({.key = "armijo_c",
                .doc = "armijo: sufficient-decrease constant in (0, 1)",
                .lo = 0.0,
                .hi = 1.0,
                .lo_open = true,
                .hi_open = true},
               &O::armijo_c)
          .Add({.key = "backtrack_factor",
                .doc = "armijo: trial step multiplier on rejection, in (0, 1)",
                .lo = 0.0,
                .hi = 1.0,
                .lo_open = true,
                .hi_open = true},
               &O::backtrack_factor)
          .Add({.key = "max_backtracks",
                .doc = "armijo: rejections before kNoProgress (>= 1)",
                .lo = 1},
               &O::max_backtracks)
          .Add({.key = "trial_step", .doc = "armijo: bb (Barzilai-Borwein) or growth"},
               &O::trial_step)
          .Add({.key = "step_growth",
                .doc = "trial_step = growth: next trial = this × last step (>= 1)",
                .lo = 1.0},
               &O::step_growth)
          .Add({.key = "max_step",
                .doc = "cap of the trial step (>= step)",
                .lo = 0.0,
                .lo_open = true},
               &O::max_step)
          .Require({"max_step", "step"}, "max_step must be >= step",
                   [](const O& o) { return o.max_step >= o.step; });
  return s;
}

StatusOr<GradientDescentSolver::Options> GradientDescentSolver::Options::FromParams(
    const SolverParams& params) {
  return internal::OptionsFromParams<Options>("gd", params);
}

StatusOr<GradientDescentSolver::Options> GradientDescentSolver::Options::FromSource(
    const OptionSource& source) {
  return internal::ReadSolverOptions<Options>("gd", source);
}

StatusOr<std::unique_ptr<Solver>> GradientDescentSolver::Create(const SolverParams& params) {
  return internal::CreateFromParams<GradientDescentSolver>(params);
}

SolverSummary GradientDescentSolver::DoSolve(const CostGraph& graph, std::span<double> x) const {
  const Options o = options_;
  return internal::RunSolve(
      Name(), graph, x, [&graph, o](internal::TrackedObjective& objective, std::span<double> xk) {
        internal::SolveOutcome out;
        const size_t n = xk.size();
        std::vector<double> grad(n), trial(n), trial_grad(n);
        const std::vector<double>& lo = graph.lower_bounds();
        const std::vector<double>& hi = graph.upper_bounds();
        const bool armijo = o.line_search == LineSearch::kArmijo;
        double f = 0.0;
        if (!objective.Evaluate(xk, &f, grad)) {
          out.termination = TerminationType::kNumericalFailure;
          out.message = "gradient evaluation failed at the start";
          return out;
        }
        double alpha = o.step;
        for (int k = 0; k < o.max_iterations; ++k) {
          const double pg = ProjectedGradientNorm(xk, grad, lo, hi);
          if (pg <= o.gradient_tolerance) {
            out.termination = TerminationType::kConverged;
            out.message = "projected gradient " + Sci(pg) + " <= gradient_tolerance";
            return out;
          }
          double f_trial = 0.0;
          const StepOutcome step =
              SearchStep(o, objective, xk, f, grad, lo, hi, &alpha, &trial, &f_trial, &trial_grad);
          if (step == StepOutcome::kNotEvaluable) {
            out.termination = TerminationType::kNumericalFailure;
            out.message = "the objective cannot be evaluated at iteration " +
                          std::to_string(k + 1) + " (step too large?)";
            return out;
          }
          if (step == StepOutcome::kNoDecrease) {
            out.termination = TerminationType::kNoProgress;
            out.message = "armijo: no decrease within " + std::to_string(o.max_backtracks) +
                          " backtracks at iteration " + std::to_string(k + 1) +
                          " (projected gradient " + Sci(pg) + ")";
            return out;
          }
          // Barzilai-Borwein trial step sᵀs/sᵀy (s = x⁺ − x, y = ∇f⁺ − ∇f): the inverse of the
          // curvature seen along the last step; needs sᵀy > 0 (else: growth of the last step).
          double ss = 0.0, sy = 0.0;
          for (size_t i = 0; i < n; ++i) {
            const double si = trial[i] - xk[i];
            ss += si * si;
            sy += si * (trial_grad[i] - grad[i]);
          }
          std::copy(trial.begin(), trial.end(), xk.begin());
          grad.swap(trial_grad);
          const double f_previous = f;
          f = f_trial;
          out.iterations = k + 1;
          if (armijo) {
            const bool bb = o.trial_step == Options::TrialStep::kBarzilaiBorwein && sy > 0.0;
            alpha = std::min(o.max_step, bb ? ss / sy : alpha * o.step_growth);
          }
          const double drop = f_previous - f;
          if (o.function_tolerance > 0.0 && drop >= 0.0 &&
              drop <= o.function_tolerance * std::max(std::abs(f_previous), 1.0)) {
            out.termination = TerminationType::kConverged;
            out.message = "relative decrease " + Sci(drop / std::max(std::abs(f_previous), 1.0)) +
                          " <= function_tolerance";
            return out;
          }
        }
        out.termination = TerminationType::kMaxIterations;
        out.message = "max_iterations reached, projected gradient " +
                      Sci(ProjectedGradientNorm(xk, grad, lo, hi)) + " > gradient_tolerance " +
                      Sci(o.gradient_tolerance);
        return out;
      });
}

}  // namespace vantage
