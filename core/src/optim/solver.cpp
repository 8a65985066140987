#include "vantage/optim/solver.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace vantage {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* YesNo(bool b) {
  return b ? "yes" : "no";
}

}  // namespace

bool SolverSummary::IsUsable() const {
  const bool ok_termination = termination == TerminationType::kConverged ||
                              termination == TerminationType::kMaxIterations ||
                              termination == TerminationType::kNoProgress;
  return ok_termination && std::isfinite(final_objective) &&
         final_objective <= initial_objective + 1e-12 * (1.0 + std::abs(initial_objective));
}

std::string SolverSummary::BriefReport() const {
  char buf[256];
  std::snprintf(
      buf, sizeof(buf), "%s: %s, %d iterations, %d evaluations, f %.6g -> %.6g, |pg| %.3g, %.3f ms",
      solver.c_str(), std::string(vantage::Name(termination)).c_str(), iterations, evaluations,
      initial_objective, final_objective, final_gradient_norm, wall_time_seconds * 1e3);
  std::string s = buf;
  if (!message.empty()) s += " (" + message + ")";
  return s;
}

std::string SolverSummary::FullReport() const {
  char buf[512];
  const double change = initial_objective - final_objective;
  std::snprintf(
      buf, sizeof(buf),
      "Solver Summary (vantage)\n"
      "%-28s %s\n"
      "%-28s %s\n"
      "%-28s %s\n"
      "%-28s %d\n"
      "%-28s %d\n"
      "%-28s % .12e\n"
      "%-28s % .12e\n"
      "%-28s % .12e\n"
      "%-28s %.6e\n"
      "%-28s %.6f\n"
      "%-28s %s\n",
      "Solver", solver.c_str(), "Termination", std::string(vantage::Name(termination)).c_str(),
      "Message", message.empty() ? "-" : message.c_str(), "Iterations", iterations, "Evaluations",
      evaluations, "Initial objective", initial_objective, "Final objective", final_objective,
      "Change", change, "Projected gradient |pg|inf", final_gradient_norm, "Wall time [ms]",
      wall_time_seconds * 1e3, "Usable", YesNo(IsUsable()));
  return buf;
}

std::string SolverCapabilities::Describe() const {
  std::ostringstream s;
  s << "constraints " << YesNo(inequality_constraints) << ", least squares required "
    << YesNo(needs_least_squares) << ", finite bounds required " << YesNo(needs_finite_bounds)
    << ", gradients " << YesNo(uses_gradients);
  return s.str();
}

std::string UnsupportedFeature(const SolverCapabilities& capabilities, const CostGraph& graph) {
  if (!capabilities.inequality_constraints && !graph.constraints().empty()) {
    return "inequality constraints are not supported (the graph has " +
           std::to_string(graph.constraints().size()) + ", the first '" +
           graph.constraints().front().term->Name() + "')";
  }
  if (capabilities.needs_least_squares) {
    if (graph.terms().empty())
      return "the graph has no cost terms (a least-squares form is required)";
    for (const CostGraph::TermEntry& e : graph.terms()) {
      if (e.term->least_squares_form() == CostTerm::LeastSquaresForm::kNone) {
        return "term '" + e.term->Name() + "' has no least-squares form (required)";
      }
      if (e.term->NumResiduals() < 1) return "term '" + e.term->Name() + "' declares no residuals";
    }
  }
  if (capabilities.needs_finite_bounds) {
    for (int i = 0; i < graph.num_parameters(); ++i) {
      if (!std::isfinite(graph.lower_bounds()[static_cast<size_t>(i)]) ||
          !std::isfinite(graph.upper_bounds()[static_cast<size_t>(i)])) {
        return "finite bounds on every coordinate are required (coordinate " + std::to_string(i) +
               " is unbounded)";
      }
    }
  }
  return "";
}

SolverSummary InvalidProblemSummary(std::string_view solver_name, const CostGraph& graph,
                                    std::span<const double> x, std::string message) {
  SolverSummary s;
  s.solver = std::string(solver_name);
  s.termination = TerminationType::kInvalidProblem;
  s.message = std::move(message);
  double f = kNaN;
  bool ok = false;
  try {
    ok = x.size() == static_cast<size_t>(graph.num_parameters()) && graph.Evaluate(x, &f);
  } catch (...) {
    ok = false;  // a throwing term: the start cannot be evaluated
  }
  s.initial_objective = ok ? f : kNaN;
  s.final_objective = s.initial_objective;
  return s;
}

SolverSummary Solver::Solve(const CostGraph& graph, std::span<double> x) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::string why = UnsupportedFeature(Capabilities(), graph); !why.empty()) {
    SolverSummary s = InvalidProblemSummary(Name(), graph, x, Name() + ": " + why);
    s.wall_time_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }
  return DoSolve(graph, x);
}

}  // namespace vantage
