#include "vantage/solvers/nlopt_solver.h"

#include <nlopt.h>

#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "solve_common.h"

namespace vantage {
namespace {

std::optional<nlopt_algorithm> AlgorithmFromName(const std::string& name) {
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s != nullptr && name == s) return static_cast<nlopt_algorithm>(a);
  }
  return std::nullopt;
}

std::vector<std::string> AlgorithmNameList() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s != nullptr) names.emplace_back(s);
  }
  return names;
}

std::string AlgorithmNames() {
  std::string list;
  for (const std::string& name : AlgorithmNameList()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

bool NeedsLocalOptimizer(const std::string& name) {
  return name.find("AUGLAG") != std::string::npos || name.find("MLSL") != std::string::npos;
}

bool IsGlobal(const std::string& name) {
  return !name.empty() && name[0] == 'G';
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using OptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

struct CallbackContext {
  internal::TrackedObjective* objective = nullptr;
  const CostGraph* graph = nullptr;
  nlopt_opt opt = nullptr;
  bool failed = false;
  std::string failure;
};

struct ConstraintContext {
  CallbackContext* shared = nullptr;
  int index = 0;
};

void Fail(CallbackContext* c, std::string why) {
  if (!c->failed) c->failure = std::move(why);
  c->failed = true;
  nlopt_force_stop(c->opt);
}

double ObjectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<CallbackContext*>(data);
  double f = HUGE_VAL;
  try {
    std::span<double> g = grad != nullptr ? std::span<double>(grad, n) : std::span<double>();
    if (!c->objective->Evaluate(std::span<const double>(x, n), &f, g)) {
      Fail(c, "the objective cannot be evaluated at a point NLopt requested");
      return HUGE_VAL;
    }
  } catch (...) {
    Fail(c, "exception in the objective");
    return HUGE_VAL;
  }
  return f;
}

double ConstraintCallback(unsigned n, const double* x, double* grad, void* data) {
  auto* cc = static_cast<ConstraintContext*>(data);
  double v = HUGE_VAL;
  try {
    std::span<double> g = grad != nullptr ? std::span<double>(grad, n) : std::span<double>();
    if (!cc->shared->graph->EvaluateConstraint(cc->index, std::span<const double>(x, n), &v, g) ||
        !std::isfinite(v)) {
      Fail(cc->shared, "constraint " + std::to_string(cc->index) + " cannot be evaluated");
      return HUGE_VAL;
    }
  } catch (...) {
    Fail(cc->shared, "exception in constraint " + std::to_string(cc->index));
    return HUGE_VAL;
  }
  return v;
}

// Applies the shared stopping criteria to `opt`.
bool ApplyStopping(nlopt_opt opt, const NloptSolver::Options& o) {
  return nlopt_set_xtol_rel(opt, o.xtol_rel) == NLOPT_SUCCESS &&
         nlopt_set_ftol_rel(opt, o.ftol_rel) == NLOPT_SUCCESS &&
         nlopt_set_xtol_abs1(opt, o.xtol_abs) == NLOPT_SUCCESS &&
         nlopt_set_ftol_abs(opt, o.ftol_abs) == NLOPT_SUCCESS &&
         nlopt_set_maxeval(opt, o.max_evaluations) == NLOPT_SUCCESS &&
         nlopt_set_maxtime(opt, o.max_time_seconds) == NLOPT_SUCCESS &&
         (o.vector_storage <= 0 ||
          nlopt_set_vector_storage(opt, static_cast<unsigned>(o.vector_storage)) == NLOPT_SUCCESS);
}

// The termination type of an NLopt result.
TerminationType TerminationOf(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return TerminationType::kConverged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return TerminationType::kMaxIterations;
    case NLOPT_INVALID_ARGS:
      return TerminationType::kInvalidProblem;
    case NLOPT_OUT_OF_MEMORY:
    case NLOPT_FORCED_STOP:
      return TerminationType::kNumericalFailure;
    default:  // NLOPT_FAILURE, NLOPT_ROUNDOFF_LIMITED: stalled, x is the best NLopt had
      return TerminationType::kNoProgress;
  }
}

}  // namespace

bool NloptSolver::Options::IsValid(std::string* error) const {
  // `algorithm` is the registry name's (nlopt:<ALG>), not a key.
  if (!AlgorithmFromName(algorithm)) {
    if (error != nullptr) *error = "unknown NLopt algorithm '" + algorithm + "'";
    return false;
  }
  return Schema().Check(*this, error);
}

const OptionSchema<NloptSolver::Options>& NloptSolver::Options::Schema() {
  using O = Options;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .AddChoice({.key = "local_algorithm", .doc = "subsidiary optimiser of AUGLAG / MLSL"},
                     &O::local_algorithm, AlgorithmNameList())
          .Add({.key = "xtol_rel",
                .doc = "relative x tolerance; 0 = off (global algorithms: 0)",
                .lo = 0.0},
               &O::xtol_rel)
          .Add({.key = "ftol_rel",
                .doc = "relative f tolerance; 0 = off (global algorithms: 0)",
                .lo = 0.0},
               &O::ftol_rel)
          .Add({.key = "xtol_abs",
                .doc = "absolute x tolerance, all coordinates; 0 = off",
                .lo = 0.0},
               &O::xtol_abs)
          .Add({.key = "ftol_abs", .doc = "absolute f tolerance; 0 = off", .lo = 0.0}, &O::ftol_abs)
          .Add({.key = "max_evaluations", .doc = "objective evaluations (>= 1)", .lo = 1},
               &O::max_evaluations)
          .Add({.key = "max_time_seconds",
                .unit = "s",
                .doc = "wall-clock budget; 0 = none",
                .lo = 0.0},
               &O::max_time_seconds)
          .Add({.key = "constraint_tolerance",
                .doc = "NLopt's feasibility tolerance per c(x) <= 0",
                .lo = 0.0},
               &O::constraint_tolerance)
          .Add({.key = "initial_step",
                .doc = "initial step of derivative-free algorithms; 0 = NLopt's",
                .lo = 0.0},
               &O::initial_step)
          .Add({.key = "vector_storage", .doc = "LBFGS/MMA memory; 0 = NLopt's heuristic", .lo = 0},
               &O::vector_storage)
          .Add({.key = "seed", .doc = "seed of NLopt's generator for randomised algorithms"},
               &O::seed);
  return s;
}

namespace {

// The defaults for `algorithm`: relative x/f tolerances stop global searches at the first flat
// region; they run on the evaluation budget unless the caller sets tolerances explicitly.
NloptSolver::Options DefaultsFor(const std::string& algorithm) {
  NloptSolver::Options o;
  o.algorithm = algorithm;
  if (IsGlobal(algorithm)) {
    o.xtol_rel = 0.0;
    o.ftol_rel = 0.0;
  }
  return o;
}

}  // namespace

StatusOr<NloptSolver::Options> NloptSolver::Options::FromParams(const std::string& algorithm,
                                                                const SolverParams& params) {
  return internal::OptionsFromParams<Options>("nlopt:" + algorithm, params, DefaultsFor(algorithm));
}

StatusOr<NloptSolver::Options> NloptSolver::Options::FromSource(const std::string& algorithm,
                                                                const OptionSource& source) {
  return internal::ReadSolverOptions<Options>("nlopt:" + algorithm, source, DefaultsFor(algorithm));
}

StatusOr<std::unique_ptr<Solver>> NloptSolver::Create(const std::string& registry_name,
                                                      const std::string& algorithm,
                                                      const SolverParams& params) {
  const MapOptionSource source(params, "solver 'nlopt:" + algorithm + "'");
  auto solver = Create(registry_name, algorithm, source);
  if (!solver.ok()) return solver;
  VANTAGE_RETURN_IF_ERROR(source.CheckAllUsed());
  return solver;
}

StatusOr<std::unique_ptr<Solver>> NloptSolver::Create(const std::string& registry_name,
                                                      const std::string& algorithm,
                                                      const OptionSource& source) {
  if (!AlgorithmFromName(algorithm)) {
    return Status::NotFound("unknown NLopt algorithm '" + algorithm + "' in solver name '" +
                            registry_name + "' (valid: " + AlgorithmNames() + ")");
  }
  StatusOr<Options> o = Options::FromSource(algorithm, source);
  if (!o.ok()) return o.status();
  return std::unique_ptr<Solver>(std::make_unique<NloptSolver>(registry_name, *o));
}

SolverCapabilities NloptSolver::Capabilities() const {
  // NLopt's reference (nlopt.readthedocs.io, "NLopt Algorithms"): the algorithms that accept
  // nonlinear inequality constraints; AUGLAG handles them for any local algorithm.
  static const std::set<std::string> kConstrained = {
      "LD_MMA",    "LD_CCSAQ",      "LD_SLSQP",       "LN_COBYLA",     "GN_ISRES",
      "GN_AGS",    "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L", "AUGLAG",      "AUGLAG_EQ",
      "LD_AUGLAG", "LD_AUGLAG_EQ",  "LN_AUGLAG",      "LN_AUGLAG_EQ"};
  SolverCapabilities c;
  c.inequality_constraints = kConstrained.count(options_.algorithm) != 0;
  c.needs_finite_bounds = IsGlobal(options_.algorithm);
  // ?D_ algorithms use gradients; AUGLAG and MLSL do so through a gradient-based local one.
  auto gradient_based = [](const std::string& a) { return a.size() > 1 && a[1] == 'D'; };
  c.uses_gradients = gradient_based(options_.algorithm) ||
                     ((options_.algorithm.find("AUGLAG") != std::string::npos ||
                       options_.algorithm.find("MLSL") != std::string::npos) &&
                      gradient_based(options_.local_algorithm));
  return c;
}

SolverSummary NloptSolver::DoSolve(const CostGraph& graph, std::span<double> x) const {
  const nlopt_algorithm algorithm = *AlgorithmFromName(options_.algorithm);
  const Options& o = options_;
  return internal::RunSolve(
      Name(), graph, x,
      [&graph, &o, algorithm](internal::TrackedObjective& objective, std::span<double> xk) {
        internal::SolveOutcome out;
        const unsigned n = static_cast<unsigned>(xk.size());
        OptPtr opt(nlopt_create(algorithm, n));
        if (!opt) {
          out.termination = TerminationType::kNumericalFailure;
          out.message = "nlopt_create failed";
          return out;
        }
        CallbackContext context{&objective, &graph, opt.get(), false, ""};
        std::vector<ConstraintContext> constraint_contexts(graph.constraints().size());
        auto invalid = [&out, &opt](const std::string& what) {
          out.termination = TerminationType::kInvalidProblem;
          const char* err = nlopt_get_errmsg(opt.get());
          out.message = what + (err != nullptr ? std::string(": ") + err : std::string());
          return out;
        };
        if (nlopt_set_min_objective(opt.get(), ObjectiveCallback, &context) != NLOPT_SUCCESS) {
          return invalid("NLopt rejected the objective");
        }
        if (nlopt_set_lower_bounds(opt.get(), graph.lower_bounds().data()) != NLOPT_SUCCESS ||
            nlopt_set_upper_bounds(opt.get(), graph.upper_bounds().data()) != NLOPT_SUCCESS) {
          return invalid("NLopt rejected the bounds");
        }
        for (size_t c = 0; c < constraint_contexts.size(); ++c) {
          constraint_contexts[c] = {&context, static_cast<int>(c)};
          if (nlopt_add_inequality_constraint(opt.get(), ConstraintCallback,
                                              &constraint_contexts[c],
                                              o.constraint_tolerance) != NLOPT_SUCCESS) {
            return invalid("NLopt algorithm " + o.algorithm +
                           " does not support inequality constraints");
          }
        }
        if (!ApplyStopping(opt.get(), o)) return invalid("NLopt rejected a stopping criterion");
        if (o.initial_step > 0.0 &&
            nlopt_set_initial_step1(opt.get(), o.initial_step) != NLOPT_SUCCESS) {
          return invalid("NLopt rejected initial_step");
        }
        if (NeedsLocalOptimizer(o.algorithm)) {
          OptPtr local(nlopt_create(*AlgorithmFromName(o.local_algorithm), n));
          if (!local || !ApplyStopping(local.get(), o) ||
              nlopt_set_local_optimizer(opt.get(), local.get()) != NLOPT_SUCCESS) {
            return invalid("NLopt rejected local_algorithm " + o.local_algorithm);
          }
        }
        // NLopt's randomised algorithms draw from its own generator; seed it for determinism.
        nlopt_srand(static_cast<unsigned long>(o.seed));
        double f = 0.0;
        const nlopt_result result = nlopt_optimize(opt.get(), xk.data(), &f);
        out.iterations = nlopt_get_numevals(opt.get());
        out.message = std::string("NLopt ") + nlopt_result_to_string(result);
        if (context.failed) {
          out.termination = TerminationType::kNumericalFailure;
          out.message += ": " + context.failure;
          return out;
        }
        out.termination = TerminationOf(result);
        if (const char* err = nlopt_get_errmsg(opt.get()); err != nullptr) {
          out.message += std::string(": ") + err;
        }
        return out;
      });
}

}  // namespace vantage
