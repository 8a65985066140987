// IGLOV, the paper's planner (Sec. IV; planners.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "planner_detail.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

using namespace planner_detail;

class IglovPlanner final : public Planner {
 public:
  IglovPlanner(IglovOptions o, std::unique_ptr<Solver> solver)
      : o_(std::move(o)), gimbal_(o_.common.gimbal), solver_(std::move(solver)) {}
  std::string Name() const override { return "iglov"; }
  void Reset() override { last_point_.reset(); }

  PlanResult Plan(const PlanningInput& in) override {
    const auto start = Clock::now();
    if (Status s = ValidateInput(in); !s.ok()) return Failed(s);
    const PlannerCommonOptions& c = o_.common;
    const Step now = CurrentStep(in, gimbal_);
    const std::vector<Step> steps = PredictSteps(in, o_.horizon.horizon_length, c, gimbal_);
    const std::vector<SampleGrid> grids = EvaluateGrids(in, steps);
    const LocalInformation& local = local_;
    double max_info = 0.0;
    for (const SampleGrid& g : grids) max_info = std::max(max_info, g.MaxInformation());
    if (local.empty() || !(max_info > 0.0)) {
      PlanResult r = MotionDirectionFallback(
          now, local, c, local.empty() ? "empty map near the robot" : "all sample gains are zero");
      return Remember(in, start, std::move(r));
    }

    // Continuous model and single-step best point of every step.
    std::vector<std::shared_ptr<const StepGainModel>> models;
    std::vector<HorizonStart> starts;
    // Every circle of every step has the same angles: one factorisation for all fits.
    auto fitter = PolynomialFitter::Create(grids[0].angles, o_.polynomial);
    if (!fitter.ok()) {
      PlanResult r = BestSampleFallback(grids[0], fitter.status().message());
      return Remember(in, start, std::move(r));
    }
    for (size_t t = 0; t < steps.size(); ++t) {
      auto model = BuildStepModel(steps[t], grids[t], *fitter);
      if (!model.ok()) {
        PlanResult r = BestSampleFallback(
            grids[0], "step " + std::to_string(t + 1) + ": " + model.status().message());
        return Remember(in, start, std::move(r));
      }
      starts.push_back(model->second);
      models.push_back(std::move(model->first));
    }
    const std::optional<Eigen::Vector3d> previous =
        in.previous_landing_point ? in.previous_landing_point : last_point_;
    HorizonOptions horizon = o_.horizon;
    // The normalised objective's s: the arc between two samples on the middle circle.
    horizon.sample_spacing =
        c.sampling.Radius(c.sampling.num_anchor_points / 2) * c.sampling.angle_step;
    auto problem = BuildHorizonProblem(models, starts, previous, horizon, c.gimbal);
    if (!problem.ok()) {
      PlanResult r = BestSampleFallback(grids[0], problem.status().message());
      return Remember(in, start, std::move(r));
    }
    return Remember(in, start, SolveHorizon(*problem));
  }

 private:
  // The sample grids of every step (Eq. 10-12), read from one local gather covering all of
  // them, motion-penalised and normalised.
  std::vector<SampleGrid> EvaluateGrids(const PlanningInput& in, const std::vector<Step>& steps) {
    const PlannerCommonOptions& c = o_.common;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    for (const Step& s : steps) center += s.camera;
    center /= static_cast<double>(steps.size());
    double spread = 0.0;
    for (const Step& s : steps) spread = std::max(spread, (s.camera - center).norm());
    local_.ResetOnDemand(*in.map, center, spread + RegionRadius(c));
    local_.SetLayer(c.gain.layer);
    const LocalInformation& local = local_;

    std::vector<SampleGrid> grids;
    grids.reserve(steps.size());
    for (const Step& s : steps) {
      grids.push_back(
          EvaluateSampleGrid(local, s.camera, s.motion_yaw, s.ground, c.sampling, c.gain));
    }
    std::vector<SampleGrid*> grid_ptrs;
    for (SampleGrid& g : grids) grid_ptrs.push_back(&g);
    // The global λ_d reading needs every step's samples (the others are per grid).
    if (c.gain.penalty_reading == PenaltyReading::kGlobal) ApplyMotionPenalty(c.gain, grid_ptrs);
    NormalizeGains(c.gain, grid_ptrs);
    return grids;
  }

  // Solves the horizon problem (Eq. 20-25) from its initial values; a failed or non-finite
  // solve keeps the initial values (kFallbackSingleStep).
  PlanResult SolveHorizon(HorizonProblem& problem) const {
    std::vector<double> x = problem.initial_x;
    PlanResult r;
    if (solver_ == nullptr) {
      r.status = PlanStatus::kFallbackSingleStep;
      r.message = "no solver";
    } else {
      SolverSummary summary = solver_->Solve(problem.graph, x);
      const bool finite =
          std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
      r.solver_summary = summary;
      if (summary.IsUsable() && finite) {
        r.status = PlanStatus::kOk;
      } else {
        r.status = PlanStatus::kFallbackSingleStep;
        r.message = "solver " + summary.solver + ": " + std::string(vantage::Name(summary.termination)) +
                    (summary.message.empty() ? "" : " (" + summary.message + ")");
      }
    }
    if (r.status != PlanStatus::kOk) x = problem.initial_x;
    problem.graph.ProjectOntoBounds(x);
    r.landing_point = problem.Points(x).front();
    double objective = 0.0;
    if (problem.graph.Evaluate(x, &objective)) {
      r.objective = objective;
    } else {
      r.objective = std::numeric_limits<double>::quiet_NaN();
      r.status = PlanStatus::kFallbackSingleStep;
      r.message += "; horizon objective not evaluable";
    }
    return r;
  }

  using ModelAndStart = std::pair<std::shared_ptr<const StepGainModel>, HorizonStart>;

  StatusOr<ModelAndStart> BuildStepModel(const Step& s, const SampleGrid& grid,
                                         const PolynomialFitter& fitter) const {
    auto model = std::make_shared<StepGainModel>();
    model->camera = s.camera;
    model->base_pose = s.base;
    model->motion_yaw = s.motion_yaw;
    model->radii = grid.radii;
    model->min_angle = -o_.common.sampling.max_angle();
    model->max_angle = o_.common.sampling.max_angle();
    HorizonStart best_start;
    double best_value = -std::numeric_limits<double>::infinity();
    const int P = grid.points_per_circle;
    BestPointOptions exact = o_.best_point;
    exact.method = BestPointMethod::kExactRoots;
    int best_sample_index = 0;
    // The polynomial is trusted within search_half_width sample spacings of the best sample.
    const double window = o_.best_point.search_half_width * o_.common.sampling.angle_step;
    double best_lower = model->min_angle, best_upper = model->max_angle;
    double best_sample_gain = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < grid.num_circles; ++i) {
      const auto first = grid.gains.begin() + grid.Index(i, 0);
      std::span<const double> g(&*first, static_cast<size_t>(P));
      auto f = fitter.Fit(g);
      if (!f.ok()) return f.status();
      const int j = static_cast<int>(std::max_element(g.begin(), g.end()) - g.begin());
      const double theta_j = grid.angles[static_cast<size_t>(j)];
      const double lower = std::max(model->min_angle, theta_j - window);
      const double upper = std::min(model->max_angle, theta_j + window);
      const BestPoint b = MaximizeOnInterval(*f, lower, upper, theta_j, o_.best_point);
      const double sample_gain = g[static_cast<size_t>(j)];
      const bool by_sample = o_.best_point.circle == BestPointOptions::Circle::kBestSample;
      const bool better = by_sample ? sample_gain > best_sample_gain ||
                                          (sample_gain == best_sample_gain && b.value > best_value)
                                    : b.value > best_value;
      if (better) {
        best_sample_gain = sample_gain;
        best_value = b.value;
        best_start = {i, b.theta};
        best_sample_index = grid.Index(i, j);
        best_lower = lower;
        best_upper = upper;
      }
      model->circles.push_back(std::move(*f));
    }
    // The horizon variables of this step stay where the model is trusted.
    model->min_angle = best_lower;
    model->max_angle = best_upper;
    // F_ref of the least-squares surrogate: the exact maximum over the circles the variable
    // can reach (one circle with angle variables), never below the best sampled gain.
    const bool with_radius = o_.horizon.variables == HorizonVariables::kAngleAndRadius;
    double bound = grid.gains[static_cast<size_t>(best_sample_index)];
    for (int i = 0; i < grid.num_circles; ++i) {
      if (!with_radius && i != best_start.circle) continue;
      bound = std::max(bound, MaximizeOnInterval(model->circles[static_cast<size_t>(i)],
                                                 model->min_angle, model->max_angle, 0.0, exact)
                                  .value);
    }
    model->gain_upper_bound = bound;
    // Height of the optimised points: the terrain at the best sample of the step.
    model->landing_height = grid.points[static_cast<size_t>(best_sample_index)].z();
    return ModelAndStart{std::move(model), best_start};
  }

  PlanResult BestSampleFallback(const SampleGrid& grid, std::string why) const {
    PlanResult r;
    r.status = PlanStatus::kFallbackSingleStep;
    r.message = std::move(why);
    const int best = grid.BestIndex();
    r.landing_point = grid.points[static_cast<size_t>(best)];
    r.objective = -grid.gains[static_cast<size_t>(best)];
    return r;
  }

  PlanResult Remember(const PlanningInput& in, Clock::time_point start, PlanResult r) {
    last_point_ = r.landing_point;
    Finish(in, gimbal_, start, &r);
    return r;
  }

  IglovOptions o_;
  GimbalKinematics gimbal_;
  std::unique_ptr<Solver> solver_;
  std::optional<Eigen::Vector3d> last_point_;
  LocalInformation local_;  // buffers reused across cycles
};

}  // namespace

const OptionSchema<IglovOptions>& IglovOptions::Schema() {
  using O = IglovOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "planner.preset",
                .doc = "iglov: paper (Sec. IV as written) or the authors' code (docs/planning.md)"},
               &O::preset)
          .Include(&O::common, PlannerCommonOptions::Schema())
          .Include(&O::polynomial, PolynomialFitOptions::Schema())
          .Include(&O::best_point, BestPointOptions::Schema())
          .Include(&O::horizon, HorizonOptions::Schema())
          .Include(&O::release, ReleaseOptions::Schema())
          .Require({"polynomial.degree", "sampling.n_sp", "sampling.theta_max_deg"},
                   "a degree-n fit needs >= n + 1 samples per circle (N_SP + 1 within ±θ_max)",
                   [](const O& o) {
                     return o.common.sampling.points_per_circle() >= o.polynomial.degree + 1;
                   });
  return s;
}

StatusOr<std::unique_ptr<Planner>> CreateIglovPlanner(const IglovOptions& o,
                                                      std::unique_ptr<Solver> solver) {
  std::string error;
  if (!o.IsValid(&error)) return Status::InvalidArgument(error);
  if (o.preset != IglovPreset::kPaper) return std::unique_ptr<Planner>(MakeIglovReleasePlanner(o));
  if (solver == nullptr) return Status::InvalidArgument("iglov: null solver");
  // Checked once here rather than failing (and falling back) in every planning cycle.
  const bool constrained = o.horizon.constrain_gimbal || std::isfinite(o.horizon.max_angle_change);
  if (constrained && !solver->Capabilities().inequality_constraints) {
    return Status::InvalidArgument(
        "iglov: horizon constraints (keys 'horizon.constrain_gimbal' / "
        "'horizon.max_angle_change_deg') need a solver (key 'solver.name') that "
        "supports inequality constraints; '" +
        solver->Name() + "' does not (" + solver->Capabilities().Describe() +
        "), e.g. nlopt:LD_SLSQP, nlopt:LN_COBYLA or sampling");
  }
  return std::unique_ptr<Planner>(std::make_unique<IglovPlanner>(o, std::move(solver)));
}

}  // namespace vantage
