#include "vantage/solvers/sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "solve_common.h"

namespace vantage {
namespace {

constexpr double kRejected = std::numeric_limits<double>::infinity();

// Value of x for ranking: +inf when it fails to evaluate or violates a constraint.
double Score(internal::TrackedObjective& objective, const CostGraph& graph,
             std::span<const double> x) {
  double f = 0.0;
  if (!objective.Evaluate(x, &f)) return kRejected;
  // Rejection sampling can afford strict feasibility (no tolerance).
  if (!graph.constraints().empty() && !graph.IsFeasible(x, 0.0)) {
    return kRejected;
  }
  return f;
}

// The random phase: `samples` points uniform in the box [box_lo, box_hi]; the best
// of them replaces `best` (score `best_score`) if better.
void RandomPhase(internal::TrackedObjective& objective, const CostGraph& graph, int samples,
                 const std::vector<double>& box_lo, const std::vector<double>& box_hi,
                 std::mt19937_64& rng, std::vector<double>* best, double* best_score) {
  std::vector<double> sample(box_lo.size());
  for (int s = 0; s < samples; ++s) {
    for (size_t i = 0; i < sample.size(); ++i) {
      sample[i] = std::uniform_real_distribution<double>(box_lo[i], box_hi[i])(rng);
    }
    const double v = Score(objective, graph, sample);
    if (v < *best_score) {
      *best_score = v;
      *best = sample;
    }
  }
}

// Whether every coordinate's spread sigma is within `tolerance` of its half box width.
bool SpreadCollapsed(const std::vector<double>& sigma, const std::vector<double>& box_lo,
                     const std::vector<double>& box_hi, double tolerance) {
  for (size_t i = 0; i < sigma.size(); ++i) {
    const double half = 0.5 * (box_hi[i] - box_lo[i]);
    if (sigma[i] > tolerance * half) return false;
  }
  return true;
}

// The CEM update: per coordinate, the elites' mean and standard deviation, blended into mean
// and sigma with weight `smoothing`.
void UpdateFromElites(const std::vector<const std::vector<double>*>& elites, double smoothing,
                      std::vector<double>* mean, std::vector<double>* sigma) {
  const double count = static_cast<double>(elites.size());
  for (size_t i = 0; i < mean->size(); ++i) {
    double m = 0.0;
    for (const auto* e : elites) m += (*e)[i];
    m /= count;
    double var = 0.0;
    for (const auto* e : elites) var += ((*e)[i] - m) * ((*e)[i] - m);
    const double sd = std::sqrt(var / count);
    (*mean)[i] = smoothing * m + (1.0 - smoothing) * (*mean)[i];
    (*sigma)[i] = smoothing * sd + (1.0 - smoothing) * (*sigma)[i];
  }
}

}  // namespace

bool SamplingSolver::Options::IsValid(std::string* error) const {
  return Schema().Check(*this, error);
}

const OptionSchema<SamplingSolver::Options>& SamplingSolver::Options::Schema() {
  using O = Options;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "seed", .doc = "seed of the random search"}, &O::seed)
          .Add({.key = "random_samples", .doc = "uniform random samples first (>= 0)", .lo = 0},
               &O::random_samples)
          .Add({.key = "cem_iterations", .doc = "cross-entropy iterations (>= 0)", .lo = 0},
               &O::cem_iterations)
          .Add({.key = "cem_samples", .doc = "samples per cross-entropy iteration (>= 2)", .lo = 2},
               &O::cem_samples)
          .Add({.key = "elite_fraction",
                .doc = "share of samples kept as elites, in (0, 1]",
                .lo = 0.0,
                .hi = 1.0,
                .lo_open = true},
               &O::elite_fraction)
          .Add({.key = "smoothing",
                .doc = "weight of the new elites, in (0, 1]",
                .lo = 0.0,
                .hi = 1.0,
                .lo_open = true},
               &O::smoothing)
          .Add({.key = "initial_sigma_fraction",
                .doc = "initial σ as a share of the box (> 0)",
                .lo = 0.0,
                .lo_open = true},
               &O::initial_sigma_fraction)
          .Add({.key = "radius",
                .doc = "half-width for unbounded coordinates (> 0)",
                .lo = 0.0,
                .lo_open = true},
               &O::radius)
          .Add({.key = "sigma_tolerance",
                .doc = "stop when every σ is below this (>= 0)",
                .lo = 0.0},
               &O::sigma_tolerance);
  return s;
}

StatusOr<SamplingSolver::Options> SamplingSolver::Options::FromParams(const SolverParams& params) {
  return internal::OptionsFromParams<Options>("sampling", params);
}

StatusOr<SamplingSolver::Options> SamplingSolver::Options::FromSource(const OptionSource& source) {
  return internal::ReadSolverOptions<Options>("sampling", source);
}

StatusOr<std::unique_ptr<Solver>> SamplingSolver::Create(const SolverParams& params) {
  return internal::CreateFromParams<SamplingSolver>(params);
}

SolverSummary SamplingSolver::DoSolve(const CostGraph& graph, std::span<double> x) const {
  const Options o = options_;
  return internal::RunSolve(
      Name(), graph, x, [&graph, o](internal::TrackedObjective& objective, std::span<double> xk) {
        internal::SolveOutcome out;
        const size_t n = xk.size();
        const std::vector<double>& lo = graph.lower_bounds();
        const std::vector<double>& hi = graph.upper_bounds();
        // Search box of the random phase and the scale of the CEM spread.
        std::vector<double> box_lo(n), box_hi(n);
        for (size_t i = 0; i < n; ++i) {
          const bool both = std::isfinite(lo[i]) && std::isfinite(hi[i]);
          box_lo[i] = both ? lo[i] : std::max(lo[i], xk[i] - o.radius);
          box_hi[i] = both ? hi[i] : std::min(hi[i], xk[i] + o.radius);
        }
        std::mt19937_64 rng(o.seed);

        std::vector<double> best(xk.begin(), xk.end());
        double best_score = Score(objective, graph, best);
        RandomPhase(objective, graph, o.random_samples, box_lo, box_hi, rng, &best, &best_score);

        std::vector<double> mean = best, sigma(n);
        for (size_t i = 0; i < n; ++i) {
          sigma[i] = o.initial_sigma_fraction * 0.5 * (box_hi[i] - box_lo[i]);
        }
        const int num_elites =
            std::max(1, static_cast<int>(std::ceil(o.elite_fraction * o.cem_samples)));
        std::vector<std::vector<double>> population(static_cast<size_t>(o.cem_samples),
                                                    std::vector<double>(n));
        std::vector<double> scores(static_cast<size_t>(o.cem_samples));
        std::vector<int> order(static_cast<size_t>(o.cem_samples));
        out.termination = TerminationType::kMaxIterations;
        out.message = "cem_iterations reached";
        for (int it = 0; it < o.cem_iterations; ++it) {
          if (SpreadCollapsed(sigma, box_lo, box_hi, o.sigma_tolerance)) {
            out.termination = TerminationType::kConverged;
            out.message = "sampling distribution collapsed below sigma_tolerance";
            break;
          }
          for (size_t p = 0; p < population.size(); ++p) {
            for (size_t i = 0; i < n; ++i) {
              const double draw = sigma[i] > 0.0
                                      ? std::normal_distribution<double>(mean[i], sigma[i])(rng)
                                      : mean[i];
              population[p][i] = std::clamp(draw, lo[i], hi[i]);
            }
            scores[p] = Score(objective, graph, population[p]);
          }
          std::iota(order.begin(), order.end(), 0);
          std::stable_sort(order.begin(), order.end(), [&scores](int a, int b) {
            return scores[static_cast<size_t>(a)] < scores[static_cast<size_t>(b)];
          });
          if (scores[static_cast<size_t>(order[0])] < best_score) {
            best_score = scores[static_cast<size_t>(order[0])];
            best = population[static_cast<size_t>(order[0])];
          }
          // Elites: the incumbent best plus the best finite samples of this iteration.
          std::vector<const std::vector<double>*> elites = {&best};
          for (int e = 0; e < num_elites; ++e) {
            const size_t p = static_cast<size_t>(order[static_cast<size_t>(e)]);
            if (scores[p] < kRejected) elites.push_back(&population[p]);
          }
          UpdateFromElites(elites, o.smoothing, &mean, &sigma);
          out.iterations = it + 1;
        }
        std::copy(best.begin(), best.end(), xk.begin());
        return out;
      });
}

}  // namespace vantage
