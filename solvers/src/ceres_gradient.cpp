#include "vantage/solvers/ceres_gradient.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solve_common.h"

namespace vantage {
namespace {

// Fraction of a bounded interval by which a start exactly on a bound is moved inward (the
// bound is a stationary point of the reparameterisation, where the z-gradient vanishes).
constexpr double kBoundNudge = 1e-6;

// Per-coordinate map x = map(z) onto the box [l, u] (see the header).
class BoxReparameterisation {
 public:
  explicit BoxReparameterisation(const CostGraph& graph)
      : lo_(graph.lower_bounds()), hi_(graph.upper_bounds()) {}

  void ToBox(const double* z, double* x, double* dx_dz) const {
    for (size_t i = 0; i < lo_.size(); ++i) {
      const double l = lo_[i], u = hi_[i];
      const bool fl = std::isfinite(l), fu = std::isfinite(u);
      if (fl && fu && l == u) {
        x[i] = l;
        dx_dz[i] = 0.0;
      } else if (fl && fu) {
        const double c = 0.5 * (l + u), h = 0.5 * (u - l);
        x[i] = std::clamp(c + h * std::sin(z[i]), l, u);
        dx_dz[i] = h * std::cos(z[i]);
      } else if (fl) {
        x[i] = l + z[i] * z[i];
        dx_dz[i] = 2.0 * z[i];
      } else if (fu) {
        x[i] = u - z[i] * z[i];
        dx_dz[i] = -2.0 * z[i];
      } else {
        x[i] = z[i];
        dx_dz[i] = 1.0;
      }
    }
  }

  // A z with ToBox(z) ≈ x (x inside the box), nudged off the bounds.
  void FromBox(std::span<const double> x, double* z) const {
    for (size_t i = 0; i < lo_.size(); ++i) {
      const double l = lo_[i], u = hi_[i];
      const bool fl = std::isfinite(l), fu = std::isfinite(u);
      if (fl && fu && l == u) {
        z[i] = 0.0;
      } else if (fl && fu) {
        const double s = std::clamp((x[i] - 0.5 * (l + u)) / (0.5 * (u - l)), -1.0 + kBoundNudge,
                                    1.0 - kBoundNudge);
        z[i] = std::asin(s);
      } else if (fl) {
        z[i] = std::sqrt(std::max(x[i] - l, kBoundNudge));
      } else if (fu) {
        z[i] = std::sqrt(std::max(u - x[i], kBoundNudge));
      } else {
        z[i] = x[i];
      }
    }
  }

 private:
  const std::vector<double>& lo_;
  const std::vector<double>& hi_;
};

class ReparameterisedObjective final : public ceres::FirstOrderFunction {
 public:
  ReparameterisedObjective(internal::TrackedObjective* objective, const BoxReparameterisation* map,
                           int n)
      : objective_(objective),
        map_(map),
        n_(n),
        x_(static_cast<size_t>(n)),
        dx_dz_(static_cast<size_t>(n)),
        grad_x_(static_cast<size_t>(n)) {}

  bool Evaluate(const double* z, double* cost, double* gradient) const override {
    map_->ToBox(z, x_.data(), dx_dz_.data());
    if (gradient == nullptr) return objective_->Evaluate(x_, cost);
    if (!objective_->Evaluate(x_, cost, grad_x_)) return false;
    for (int i = 0; i < n_; ++i) {
      gradient[i] = grad_x_[static_cast<size_t>(i)] * dx_dz_[static_cast<size_t>(i)];
    }
    return true;
  }
  int NumParameters() const override { return n_; }

 private:
  internal::TrackedObjective* objective_;
  const BoxReparameterisation* map_;
  int n_;
  // Scratch (Ceres calls Evaluate serially from one thread).
  mutable std::vector<double> x_, dx_dz_, grad_x_;
};

ceres::GradientProblemSolver::Options ToCeres(const CeresGradientSolver::Options& o) {
  ceres::GradientProblemSolver::Options c;
  c.line_search_direction_type = o.direction == "lbfgs"  ? ceres::LBFGS
                                 : o.direction == "bfgs" ? ceres::BFGS
                                                         : ceres::NONLINEAR_CONJUGATE_GRADIENT;
  c.nonlinear_conjugate_gradient_type = o.ncg_type == "fletcher_reeves"    ? ceres::FLETCHER_REEVES
                                        : o.ncg_type == "hestenes_stiefel" ? ceres::HESTENES_STIEFEL
                                                                           : ceres::POLAK_RIBIERE;
  c.line_search_type = o.line_search == "armijo" ? ceres::ARMIJO : ceres::WOLFE;
  c.max_lbfgs_rank = o.lbfgs_rank;
  c.max_num_iterations = o.max_iterations;
  c.function_tolerance = o.function_tolerance;
  c.gradient_tolerance = o.gradient_tolerance;
  c.parameter_tolerance = o.parameter_tolerance;
  c.logging_type = ceres::SILENT;
  c.minimizer_progress_to_stdout = false;
  return c;
}

}  // namespace

bool CeresGradientSolver::Options::IsValid(std::string* error) const {
  if (!Schema().Check(*this, error)) return false;
  // What only Ceres knows about combinations of its options (e.g. lbfgs needs wolfe).
  std::string ceres_error;
  if (!ToCeres(*this).IsValid(&ceres_error)) {
    if (error != nullptr) {
      *error = "invalid Ceres configuration (direction '" + direction + "', line_search '" +
               line_search + "', lbfgs_rank " + std::to_string(lbfgs_rank) + "): " + ceres_error;
    }
    return false;
  }
  return true;
}

const OptionSchema<CeresGradientSolver::Options>& CeresGradientSolver::Options::Schema() {
  using O = Options;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .AddChoice({.key = "direction", .doc = "line-search direction"}, &O::direction,
                     {"lbfgs", "bfgs", "ncg"})
          .AddChoice({.key = "ncg_type", .doc = "direction = ncg: the nonlinear CG update"},
                     &O::ncg_type, {"fletcher_reeves", "polak_ribiere", "hestenes_stiefel"})
          .AddChoice({.key = "line_search", .doc = "Ceres requires wolfe for lbfgs and bfgs"},
                     &O::line_search, {"wolfe", "armijo"})
          .Add(
              {.key = "lbfgs_rank", .doc = "LBFGS memory (Ceres' max_lbfgs_rank default)", .lo = 1},
              &O::lbfgs_rank)
          .Add({.key = "max_iterations", .doc = "outer iterations (>= 1)", .lo = 1},
               &O::max_iterations)
          .Add({.key = "function_tolerance",
                .doc = "|Δf|/f convergence (Ceres' default: 1e-6)",
                .lo = 0.0},
               &O::function_tolerance)
          .Add({.key = "gradient_tolerance",
                .doc = "∞-norm of the reparameterised gradient",
                .lo = 0.0},
               &O::gradient_tolerance)
          .Add({.key = "parameter_tolerance",
                .doc = "relative step size (Ceres' default: 1e-8)",
                .lo = 0.0},
               &O::parameter_tolerance);
  return s;
}

StatusOr<CeresGradientSolver::Options> CeresGradientSolver::Options::FromParams(
    const SolverParams& params) {
  return internal::OptionsFromParams<Options>("ceres-lbfgs", params);
}

StatusOr<CeresGradientSolver::Options> CeresGradientSolver::Options::FromSource(
    const OptionSource& source) {
  return internal::ReadSolverOptions<Options>("ceres-lbfgs", source);
}

StatusOr<std::unique_ptr<Solver>> CeresGradientSolver::Create(const SolverParams& params) {
  return internal::CreateFromParams<CeresGradientSolver>(params);
}

SolverSummary CeresGradientSolver::DoSolve(const CostGraph& graph, std::span<double> x) const {
  const ceres::GradientProblemSolver::Options ceres_options = ToCeres(options_);
  return internal::RunSolve(
      Name(), graph, x,
      [&graph, &ceres_options](internal::TrackedObjective& objective, std::span<double> xk) {
        const int n = graph.num_parameters();
        const BoxReparameterisation map(graph);
        std::vector<double> z(static_cast<size_t>(n)), dx_dz(static_cast<size_t>(n));
        map.FromBox(xk, z.data());
        // GradientProblem takes ownership of the function.
        ceres::GradientProblem problem(new ReparameterisedObjective(&objective, &map, n));
        ceres::GradientProblemSolver::Summary summary;
        ceres::Solve(ceres_options, problem, z.data(), &summary);
        map.ToBox(z.data(), xk.data(), dx_dz.data());

        internal::SolveOutcome out;
        out.message = summary.message;
        out.iterations =
            summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
        switch (summary.termination_type) {
          case ceres::CONVERGENCE:
            out.termination = TerminationType::kConverged;
            break;
          case ceres::NO_CONVERGENCE:
            out.termination = TerminationType::kMaxIterations;
            break;
          case ceres::USER_FAILURE:
            out.termination = TerminationType::kNumericalFailure;
            break;
          default:  // FAILURE (line search breakdown) and anything else: stalled
            out.termination = TerminationType::kNoProgress;
            break;
        }
        return out;
      });
}

}  // namespace vantage
