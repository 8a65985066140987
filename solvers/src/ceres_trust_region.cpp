#include "vantage/solvers/ceres_trust_region.h"

#include <ceres/cost_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cmath>
#include <set>
#include <vector>

#include "solve_common.h"

namespace vantage {
namespace {

// One CostTerm's residual form as a Ceres cost function.
class ResidualAdapter final : public ceres::CostFunction {
 public:
  explicit ResidualAdapter(const CostTerm* term) : term_(term) {
    set_num_residuals(term->NumResiduals());
    for (int size : term->BlockSizes()) mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    bool ok = false;
    try {
      ok = term_->EvaluateResiduals(parameters, residuals, jacobians);
    } catch (...) {
      ok = false;
    }
    if (!ok) return false;
    const int m = num_residuals();
    for (int i = 0; i < m; ++i) {
      if (!std::isfinite(residuals[i])) return false;
    }
    if (jacobians != nullptr) {
      const std::vector<int32_t>& sizes = parameter_block_sizes();
      for (size_t k = 0; k < sizes.size(); ++k) {
        if (jacobians[k] == nullptr) continue;
        for (int j = 0; j < m * sizes[k]; ++j) {
          if (!std::isfinite(jacobians[k][j])) return false;
        }
      }
    }
    return true;
  }

 private:
  const CostTerm* term_;
};

ceres::Solver::Options ToCeres(const CeresTrustRegionSolver::Options& o) {
  ceres::Solver::Options c;
  c.minimizer_type = ceres::TRUST_REGION;
  c.trust_region_strategy_type =
      o.trust_region == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  c.dogleg_type = o.dogleg_type == "subspace" ? ceres::SUBSPACE_DOGLEG : ceres::TRADITIONAL_DOGLEG;
  c.linear_solver_type =
      o.linear_solver == "dense_normal_cholesky" ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  c.max_num_iterations = o.max_iterations;
  c.function_tolerance = o.function_tolerance;
  c.gradient_tolerance = o.gradient_tolerance;
  c.parameter_tolerance = o.parameter_tolerance;
  c.num_threads = 1;
  c.logging_type = ceres::SILENT;
  c.minimizer_progress_to_stdout = false;
  return c;
}

// Beyond Capabilities() (checked by Solver::Solve): a Ceres residual block may not list a
// parameter block twice. Returns why the graph cannot be posed ("" if it can).
std::string RepeatedBlock(const CostGraph& graph) {
  for (const CostGraph::TermEntry& e : graph.terms()) {
    if (std::set<int>(e.blocks.begin(), e.blocks.end()).size() != e.blocks.size()) {
      return "term '" + e.term->Name() + "' reads a parameter block twice";
    }
  }
  return "";
}

}  // namespace

bool CeresTrustRegionSolver::Options::IsValid(std::string* error) const {
  if (!Schema().Check(*this, error)) return false;
  // What only Ceres knows about combinations of its options.
  std::string ceres_error;
  if (!ToCeres(*this).IsValid(&ceres_error)) {
    if (error != nullptr) *error = "invalid Ceres configuration: " + ceres_error;
    return false;
  }
  return true;
}

const OptionSchema<CeresTrustRegionSolver::Options>& CeresTrustRegionSolver::Options::Schema() {
  using O = Options;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .AddChoice({.key = "trust_region", .doc = "Levenberg-Marquardt or dogleg"},
                     &O::trust_region, {"lm", "dogleg"})
          .AddChoice({.key = "dogleg_type", .doc = "trust_region = dogleg only"}, &O::dogleg_type,
                     {"traditional", "subspace"})
          .AddChoice({.key = "linear_solver", .doc = "dense factorisation of the step equations"},
                     &O::linear_solver, {"dense_qr", "dense_normal_cholesky"})
          .Add({.key = "max_iterations", .doc = "trust-region iterations (>= 1)", .lo = 1},
               &O::max_iterations)
          .Add({.key = "function_tolerance",
                .doc = "Ceres' function_tolerance (its default: 1e-6)",
                .lo = 0.0},
               &O::function_tolerance)
          .Add({.key = "gradient_tolerance",
                .doc = "Ceres' gradient_tolerance (its default: 1e-10)",
                .lo = 0.0},
               &O::gradient_tolerance)
          .Add({.key = "parameter_tolerance",
                .doc = "Ceres' parameter_tolerance (its default: 1e-8)",
                .lo = 0.0},
               &O::parameter_tolerance);
  return s;
}

StatusOr<CeresTrustRegionSolver::Options> CeresTrustRegionSolver::Options::FromParams(
    const SolverParams& params) {
  return internal::OptionsFromParams<Options>("ceres-lm", params);
}

StatusOr<CeresTrustRegionSolver::Options> CeresTrustRegionSolver::Options::FromSource(
    const OptionSource& source) {
  return internal::ReadSolverOptions<Options>("ceres-lm", source);
}

StatusOr<std::unique_ptr<Solver>> CeresTrustRegionSolver::Create(const SolverParams& params) {
  return internal::CreateFromParams<CeresTrustRegionSolver>(params);
}

SolverSummary CeresTrustRegionSolver::DoSolve(const CostGraph& graph, std::span<double> x) const {
  if (const std::string why = RepeatedBlock(graph); !why.empty()) {
    return InvalidProblemSummary(Name(), graph, x, Name() + ": " + why);
  }
  const ceres::Solver::Options ceres_options = ToCeres(options_);
  return internal::RunSolve(
      Name(), graph, x,
      [&graph, &ceres_options](internal::TrackedObjective& /*objective*/, std::span<double> xk) {
        ceres::Problem problem;
        for (const CostGraph::TermEntry& e : graph.terms()) {
          std::vector<double*> blocks;
          for (int b : e.blocks) blocks.push_back(xk.data() + graph.block(b).offset);
          problem.AddResidualBlock(new ResidualAdapter(e.term.get()), nullptr, blocks);
        }
        const std::vector<double>& lo = graph.lower_bounds();
        const std::vector<double>& hi = graph.upper_bounds();
        for (int b = 0; b < graph.num_blocks(); ++b) {
          const CostGraph::BlockInfo& info = graph.block(b);
          double* block = xk.data() + info.offset;
          if (!problem.HasParameterBlock(block)) continue;  // read by no term
          for (int j = 0; j < info.size; ++j) {
            const size_t i = static_cast<size_t>(info.offset + j);
            if (std::isfinite(lo[i])) problem.SetParameterLowerBound(block, j, lo[i]);
            if (std::isfinite(hi[i])) problem.SetParameterUpperBound(block, j, hi[i]);
          }
        }
        ceres::Solver::Summary summary;
        ceres::Solve(ceres_options, &problem, &summary);

        internal::SolveOutcome out;
        out.message = summary.message;
        out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
        out.extra_evaluations = summary.num_residual_evaluations;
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
          default:
            // FAILURE: residuals or Jacobians failed to evaluate at the start, or the linear
            // solver broke down.
            out.termination = TerminationType::kNumericalFailure;
            break;
        }
        return out;
      });
}

}  // namespace vantage
