#include "solve_common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>

namespace vantage::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Candidate {
  const std::vector<double>* x = nullptr;
  double value = 0.0;
  bool evaluable = false;
  bool feasible = false;
};

// Feasible beats infeasible, then lower value; ties keep the earlier candidate.
bool Better(const Candidate& a, const Candidate& b) {
  if (!a.evaluable) return false;
  if (!b.evaluable) return true;
  if (a.feasible != b.feasible) return a.feasible;
  return a.value < b.value;
}

// Why x cannot be solved on the graph (empty if it can).
std::string ProblemShapeError(const CostGraph& graph, std::span<const double> x) {
  if (x.size() != static_cast<size_t>(graph.num_parameters())) {
    return "x has " + std::to_string(x.size()) + " entries, the graph has " +
           std::to_string(graph.num_parameters()) + " parameters";
  }
  if (graph.num_parameters() == 0) return "the graph has no parameters";
  return "";
}

// Runs the algorithm on work; an exception it throws is a numerical failure.
SolveOutcome RunGuarded(const SolveAlgorithm& algorithm, TrackedObjective& objective,
                        std::vector<double>& work) {
  SolveOutcome outcome;
  try {
    outcome = algorithm(objective, work);
  } catch (const std::exception& e) {
    outcome.termination = TerminationType::kNumericalFailure;
    outcome.message = std::string("exception: ") + e.what();
  } catch (...) {
    outcome.termination = TerminationType::kNumericalFailure;
    outcome.message = "unknown exception";
  }
  return outcome;
}

// The solver's final point as a candidate (evaluated uncounted; a throwing term: not evaluable).
Candidate FinalCandidate(const CostGraph& graph, const std::vector<double>& work) {
  Candidate final_point{&work};
  try {
    final_point.evaluable = graph.Evaluate(work, &final_point.value);
    final_point.feasible = final_point.evaluable && graph.IsFeasible(work, kFeasibilityTolerance);
  } catch (...) {
    final_point.evaluable = false;
  }
  return final_point;
}

// ‖P_box(x − ∇f) − x‖_∞ at x by one uncounted evaluation (not a solver's own step); empty if
// the gradient cannot be evaluated there.
std::optional<double> ProjectedGradientNorm(const CostGraph& graph, std::span<const double> x) {
  std::vector<double> g(x.size());
  double unused = 0.0;
  bool ok = false;
  try {
    ok = graph.Evaluate(x, &unused, g);
  } catch (...) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  const std::vector<double>& lo = graph.lower_bounds();
  const std::vector<double>& hi = graph.upper_bounds();
  double pg = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    pg = std::max(pg, std::abs(std::clamp(x[i] - g[i], lo[i], hi[i]) - x[i]));
  }
  return pg;
}

}  // namespace

TrackedObjective::TrackedObjective(const CostGraph& graph) : graph_(graph) {}

bool TrackedObjective::InBoundsAndFeasible(std::span<const double> x) const {
  const std::vector<double>& lo = graph_.lower_bounds();
  const std::vector<double>& hi = graph_.upper_bounds();
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= lo[i] && x[i] <= hi[i])) return false;
  }
  return graph_.constraints().empty() || graph_.IsFeasible(x, kFeasibilityTolerance);
}

bool TrackedObjective::Evaluate(std::span<const double> x, double* value,
                                std::span<double> gradient) {
  ++evaluations_;
  bool ok = false;
  try {
    ok = graph_.Evaluate(x, value, gradient);
  } catch (...) {
    ok = false;
  }
  if (!ok) {
    saw_failure_ = true;
    return false;
  }
  if ((!has_best_ || *value < best_value_) && InBoundsAndFeasible(x)) {
    has_best_ = true;
    best_value_ = *value;
    best_x_.assign(x.begin(), x.end());
  }
  return true;
}

SolverSummary RunSolve(std::string_view solver_name, const CostGraph& graph, std::span<double> x,
                       const SolveAlgorithm& algorithm) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  SolverSummary s;
  s.solver = std::string(solver_name);
  if (const std::string error = ProblemShapeError(graph, x); !error.empty()) {
    s = InvalidProblemSummary(solver_name, graph, x, error);
    s.wall_time_seconds = elapsed();
    return s;
  }

  std::vector<double> start(x.begin(), x.end());
  graph.ProjectOntoBounds(start);
  std::copy(start.begin(), start.end(), x.begin());  // returned x is inside the bounds
  TrackedObjective objective(graph);
  double start_value = kNaN;
  if (!objective.Evaluate(start, &start_value)) {
    s.termination = TerminationType::kNumericalFailure;
    s.message = "the objective cannot be evaluated at the start point";
    s.initial_objective = s.final_objective = kNaN;
    s.evaluations = objective.evaluations();
    s.wall_time_seconds = elapsed();
    return s;
  }
  s.initial_objective = start_value;
  const bool start_feasible = graph.IsFeasible(start, kFeasibilityTolerance);

  std::vector<double> work = start;
  SolveOutcome outcome = RunGuarded(algorithm, objective, work);

  // Choose the returned point among the solver's final point, the best seen and the start.
  graph.ProjectOntoBounds(work);
  const Candidate final_point = FinalCandidate(graph, work);
  Candidate best_seen;
  if (objective.has_best()) {
    best_seen = {&objective.best_x(), objective.best_value(), true, true};
  }
  const Candidate start_point{&start, start_value, true, start_feasible};

  // With constraints, a feasible final iterate that improves on the start is kept even if a
  // marginally lower point was seen: that point may only be feasible within the tolerance.
  const bool keep_final = !graph.constraints().empty() && final_point.evaluable &&
                          final_point.feasible && final_point.value <= start_value;
  Candidate chosen = final_point;
  if (!keep_final && Better(best_seen, chosen)) chosen = best_seen;
  if (Better(start_point, chosen)) chosen = start_point;
  if (chosen.x != final_point.x) {
    outcome.message += std::string(outcome.message.empty() ? "" : "; ") +
                       (final_point.evaluable
                            ? "returned the best point seen (the final iterate was worse)"
                            : "returned the best point seen (the final iterate does not evaluate)");
  }
  std::copy(chosen.x->begin(), chosen.x->end(), x.begin());

  s.termination = outcome.termination;
  s.message = std::move(outcome.message);
  s.iterations = outcome.iterations;
  s.evaluations = objective.evaluations() + outcome.extra_evaluations;
  s.final_objective = chosen.value;
  // Stationarity at the returned point.
  if (const std::optional<double> pg = ProjectedGradientNorm(graph, x)) s.final_gradient_norm = *pg;
  s.wall_time_seconds = elapsed();
  return s;
}

}  // namespace vantage::internal
