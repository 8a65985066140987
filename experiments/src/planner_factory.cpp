#include "vantage/experiments/planner_factory.h"

#include <array>
#include <numbers>
#include <set>

#include "vantage/experiments/planner_options.h"
#include "vantage/planning/planners.h"
#include "vantage/solvers/registry.h"

namespace vantage {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// The paper's solver (Eq. 23-25).
constexpr const char* kDefaultSolver = "gd";

// Bounds of the integer options whose value sizes an allocation, so that no value can exhaust
// memory (`vantage plan --set` reaches the factory directly; issue 16 item 3).
// Circles i = 0..N_AP: 100 circles of 0.4 m reach 40 m, four times the sensor range.
constexpr int kMaxAnchorPoints = 100;
// Samples per circle N_SP (N_SP + 1 points): 1000 is a 0.36° spacing.
constexpr int kMaxSamplesPerCircle = 1000;
// Horizon length L: the paper's is 6; the problem grows with L (3000 steps took 2.1 GB);
// 100 steps at 5 Hz look 20 s ahead.
constexpr int kMaxHorizon = 100;
// Polynomial degree n: the paper compares 2..8.
constexpr int kMaxDegree = 30;
// USV yaws: 3600 is a 0.1° spacing.
constexpr int kMaxUsvYaws = 3600;
// MST landing points per cycle (the paper: 500).
constexpr int kMaxMstSamples = 100000;

}  // namespace

const OptionSchema<SamplingOptions>& SamplingSchema() {
  using O = SamplingOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "sampling.p_min", .unit = "m",
                .doc = "radius of the innermost sample circle P_min (Table I)", .lo = 0.0,
                .lo_open = true},
               &O::min_radius)
          .Add({.key = "sampling.delta_d", .unit = "m",
                .doc = "radial distance between circles Δd (Table I)", .lo = 0.0, .lo_open = true},
               &O::radius_step)
          .Add({.key = "sampling.n_ap", .doc = "anchor points N_AP: circles i = 0..N_AP (Table I)",
                .lo = 0, .hi = kMaxAnchorPoints},
               &O::num_anchor_points)
          .Add({.key = "sampling.n_sp", .doc = "samples per circle N_SP (N_SP+1 points) (Table I)",
                .lo = 2, .hi = kMaxSamplesPerCircle},
               &O::num_samples)
          .Add({.key = "sampling.delta_theta_deg", .unit = "deg",
                .doc = "angle between samples Δθ (Table I)", .lo = 0.0, .hi = 180.0,
                .scale = kDegToRad, .lo_open = true},
               &O::angle_step)
          .Add({.key = "sampling.theta_max_deg", .unit = "deg",
                .doc = "half-angle θ_max of the sampled sector (the paper: 180; ablation)",
                .lo = 0.0, .hi = 180.0, .scale = kDegToRad},
               &O::sector_half_angle)
          .Require({"sampling.n_sp"}, "N_SP must be even (samples symmetric about the motion)",
                   [](const O& o) { return o.num_samples % 2 == 0; })
          .Require({"sampling.n_sp", "sampling.delta_theta_deg"}, "N_SP/2 · Δθ must be <= 180°",
                   [](const O& o) {
                     const int half = o.num_samples / 2;
                     return half * o.angle_step <= std::numbers::pi + kSamplingAngleSlack;
                   })
          .Require({"sampling.theta_max_deg", "sampling.delta_theta_deg"},
                   "θ_max must be >= Δθ (a sample on each side of the motion direction)",
                   [](const O& o) {
                     return o.sector_half_angle >= o.angle_step * (1.0 - kSamplingAngleSlack);
                   });
  return s;
}

const OptionSchema<GainOptions>& GainSchema() {
  using O = GainOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "gain.d_n", .unit = "m",
                .doc = "neighbourhood radius d_n of Eq. 12 (not in the paper: 2 voxels)", .lo = 0.0},
               &O::neighborhood_radius)
          .Add({.key = "gain.motion_penalty",
                .doc = "κ in λ_d = κ·(Σ I)/π (Eq. 11; κ = 1 is the paper's λ_d)", .lo = 0.0},
               &O::motion_penalty)
          .Add({.key = "gain.penalty",
                .doc = "which I λ_d reads: the sample's S, the circle mean or the cycle's mean"},
               &O::penalty_reading)
          .Add({.key = "gain.normalization",
                .doc = "gain normalisation: none or divide by the largest Σ I"},
               &O::normalization)
          .Add({.key = "gain.surface_search_radius", .unit = "m",
                .doc = "radius searched for the surface below a sample point", .lo = 0.0},
               &O::surface_search_radius)
          .Add({.key = "gain.layer",
                .doc = "map layer summed by the gain: I^F, I^D or I = I^D·I^F (Eq. 9; Fig. 7)"},
               &O::layer);
  return s;
}

namespace {

const OptionSchema<GimbalOptions>& PlannerGimbalSchema() {
  using O = GimbalOptions;
  // The planner's joint limits (the simulated gimbal's come from the world file).
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "planner.min_yaw_deg", .unit = "deg", .doc = "planner's lower yaw limit",
                .lo = -180.0, .hi = 180.0, .scale = kDegToRad},
               &O::min_yaw)
          .Add({.key = "planner.max_yaw_deg", .unit = "deg", .doc = "planner's upper yaw limit",
                .lo = -180.0, .hi = 180.0, .scale = kDegToRad},
               &O::max_yaw)
          .Add({.key = "planner.min_pitch_deg", .unit = "deg",
                .doc = "planner's lower pitch limit", .lo = -90.0, .hi = 90.0, .scale = kDegToRad},
               &O::min_pitch)
          .Add({.key = "planner.max_pitch_deg", .unit = "deg",
                .doc = "planner's upper pitch limit", .lo = -90.0, .hi = 90.0, .scale = kDegToRad},
               &O::max_pitch)
          .Require({"planner.min_yaw_deg", "planner.max_yaw_deg"}, "min must be <= max",
                   [](const O& o) { return o.min_yaw <= o.max_yaw; })
          .Require({"planner.min_pitch_deg", "planner.max_pitch_deg"}, "min must be <= max",
                   [](const O& o) { return o.min_pitch <= o.max_pitch; });
  return s;
}

template <auto Schema>
std::vector<OptionInfo> Describe() {
  return Schema().Describe();
}

StatusOr<std::unique_ptr<Planner>> MakePas(const OptionSource& src, const PlannerEnvironment& env) {
  PasOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(PasSchema(), src, env, &o));
  return CreatePasPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeUsv(const OptionSource& src, const PlannerEnvironment& env) {
  UsvOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(UsvSchema(), src, env, &o));
  return CreateUsvPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeMst(const OptionSource& src, const PlannerEnvironment& env) {
  MstOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(MstSchema(), src, env, &o));
  return CreateMstPlanner(o);
}

StatusOr<std::unique_ptr<Planner>> MakeRsdt(const OptionSource& src, const PlannerEnvironment& env) {
  RsdtOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(RsdtSchema(), src, env, &o));
  return CreateRsdtPlanner(o);
}

// The horizon solver: `solver.name` and its options `solver.<family>_<key>`.
struct IglovSolverChoice {
  std::string name = kDefaultSolver;
};
const OptionSchema<IglovSolverChoice>& IglovSolverSchema() {
  static const OptionSchema<IglovSolverChoice> s = OptionSchema<IglovSolverChoice>().Add(
      {.key = "solver.name", .doc = "IGLOV horizon solver: a registry name (docs/solvers.md)"},
      &IglovSolverChoice::name);
  return s;
}

StatusOr<std::unique_ptr<Planner>> MakeIglov(const OptionSource& src, const PlannerEnvironment& env) {
  IglovOptions o;
  VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(IglovSchema(), src, env, &o));
  IglovSolverChoice solver_choice;
  VANTAGE_RETURN_IF_ERROR(IglovSolverSchema().Read(src, &solver_choice));
  const PrefixedOptionSource solver_options(src, std::string(kSolverOptionKeyPrefix) +
                                                     SolverOptionPrefix(solver_choice.name));
  auto solver = CreateSolver(solver_choice.name, solver_options);
  if (!solver.ok()) return solver.status();
  return CreateIglovPlanner(o, std::move(*solver));
}

std::vector<OptionInfo> DescribeIglov() {
  std::vector<OptionInfo> out = IglovSchema().Describe();
  for (OptionInfo& i : IglovSolverSchema().Describe()) out.push_back(std::move(i));
  return out;
}

using PlannerMaker = StatusOr<std::unique_ptr<Planner>> (*)(const OptionSource&,
                                                             const PlannerEnvironment&);
struct PlannerEntry {
  const char* name;
  PlannerMaker make;
  std::vector<OptionInfo> (*describe)();
};

// The registry: one line per planner (docs/recipes.md).
const std::array<PlannerEntry, 5> kPlanners = {{
    {"pas", &MakePas, &Describe<PasSchema>},
    {"usv", &MakeUsv, &Describe<UsvSchema>},
    {"mst", &MakeMst, &Describe<MstSchema>},
    {"rsdt", &MakeRsdt, &Describe<RsdtSchema>},
    {"iglov", &MakeIglov, &DescribeIglov},
}};

}  // namespace

const OptionSchema<PlannerCommonOptions>& PlannerCommonSchema() {
  using O = PlannerCommonOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::sampling, SamplingSchema())
          .Include(&O::gain, GainSchema())
          .Include(&O::gimbal, PlannerGimbalSchema())
          .Add({.key = "planner.fallback_distance", .unit = "m",
                .doc = "distance of the fallback (and PAS/USV) landing point from the camera",
                .lo = 0.0, .lo_open = true},
               &O::fallback_distance)
          .Add({.key = "planner.prediction_time_step", .unit = "s",
                .doc = "time step of the constant-velocity prediction (without future positions)",
                .lo = 0.0, .lo_open = true},
               &O::prediction_time_step);
  return s;
}

const OptionSchema<PasOptions>& PasSchema() {
  static const OptionSchema<PasOptions> s =
      OptionSchema<PasOptions>().Include(&PasOptions::common, PlannerCommonSchema());
  return s;
}

const OptionSchema<RsdtOptions>& RsdtSchema() {
  static const OptionSchema<RsdtOptions> s =
      OptionSchema<RsdtOptions>().Include(&RsdtOptions::common, PlannerCommonSchema());
  return s;
}

const OptionSchema<UsvOptions>& UsvSchema() {
  using O = UsvOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::common, PlannerCommonSchema())
          .Add({.key = "usv.num_yaws", .doc = "yaws sampled uniformly in [-π, π) (Sec. V-C)",
                .lo = 1, .hi = kMaxUsvYaws},
               &O::num_yaws)
          .Add({.key = "usv.horizontal_fov_deg", .unit = "deg",
                .doc = "horizontal field of view USV scores (Table I)", .lo = 0.0, .hi = 180.0,
                .scale = kDegToRad, .lo_open = true, .hi_open = true},
               &O::horizontal_fov)
          .Add({.key = "usv.vertical_fov_deg", .unit = "deg",
                .doc = "vertical field of view USV scores (Table I)", .lo = 0.0, .hi = 180.0,
                .scale = kDegToRad, .lo_open = true, .hi_open = true},
               &O::vertical_fov)
          .Add({.key = "usv.max_range", .unit = "m", .doc = "range USV scores (Table I)",
                .lo = 0.0, .lo_open = true},
               &O::max_range);
  return s;
}

const OptionSchema<MstOptions>& MstSchema() {
  using O = MstOptions;
  // The seed is the run's (PlannerEnvironment), not a key.
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::common, PlannerCommonSchema())
          .Add({.key = "mst.num_samples", .doc = "random landing points per cycle (Sec. V-C)",
                .lo = 1, .hi = kMaxMstSamples},
               &O::num_samples)
          .Add({.key = "mst.max_distance", .unit = "m", .doc = "sampling radius (Sec. V-C)",
                .lo = 0.0, .lo_open = true},
               &O::max_distance);
  return s;
}

const OptionSchema<IglovOptions>& IglovSchema() {
  using O = IglovOptions;
  using P = PolynomialFitOptions;
  using B = BestPointOptions;
  using H = HorizonOptions;
  static const OptionSchema<P> polynomial =
      OptionSchema<P>()
          .Add({.key = "polynomial.degree", .doc = "polynomial degree n per circle (Table I)",
                .lo = 1, .hi = kMaxDegree},
               &P::degree)
          .Add({.key = "polynomial.fit",
                .doc = "qr (scaled Vandermonde, stable) or normal (Eq. 16 as written)"},
               &P::method);
  static const OptionSchema<B> best_point =
      OptionSchema<B>()
          .Add({.key = "polynomial.best_point",
                .doc = "gradient (the paper: ascent from the best sample) or exact roots"},
               &B::method)
          .Add({.key = "polynomial.best_point_window", .unit = "Δθ",
                .doc = "search ± this many sample spacings around each circle's best sample",
                .lo = 0.0},
               &B::search_half_width)
          .Add({.key = "polynomial.best_circle",
                .doc = "circle of the largest fitted value (the paper) or of the best sample"},
               &B::circle);
  static const OptionSchema<H> horizon =
      OptionSchema<H>()
          .Add({.key = "horizon.length", .doc = "receding-horizon steps L (Table I)", .lo = 1,
                .hi = kMaxHorizon},
               &H::horizon_length)
          .Add({.key = "horizon.lambda_info",
                .doc = "weight of the information term λ_info (Table I)", .lo = 0.0},
               &H::lambda_info)
          .Add({.key = "horizon.lambda_smo",
                .doc = "weight of the smoothness term λ_smo (Table I)", .lo = 0.0},
               &H::lambda_smo)
          .Add({.key = "horizon.variables",
                .doc = "angle (on the fixed circle) or angle-radius (interpolated circles)"},
               &H::variables)
          .Add({.key = "horizon.objective",
                .doc = "raw (Eq. 20 as written) or normalized (info/F_ref, smoothness/s²)"},
               &H::objective)
          .Add({.key = "horizon.constrain_gimbal",
                .doc = "add gimbal yaw/pitch limit constraints to the horizon problem"},
               &H::constrain_gimbal)
          .Add({.key = "horizon.max_angle_change_deg", .unit = "deg",
                .doc = "max change of a point's angle per step; 0 = unlimited", .lo = 0.0,
                .hi = 360.0, .scale = kDegToRad, .zero_is_unlimited = true},
               &H::max_angle_change);
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "planner.preset",
                .doc = "iglov: paper (Sec. IV as written) or the authors' code (docs/planning.md)"},
               &O::preset)
          .Include(&O::common, PlannerCommonSchema())
          .Include(&O::polynomial, polynomial)
          .Include(&O::best_point, best_point)
          .Include(&O::horizon, horizon)
          .Require({"polynomial.degree", "sampling.n_sp", "sampling.theta_max_deg"},
                   "a degree-n fit needs >= n + 1 samples per circle (N_SP + 1 within ±θ_max)",
                   [](const O& o) {
                     return o.common.sampling.points_per_circle() >= o.polynomial.degree + 1;
                   });
  return s;
}

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const PlannerEntry& e : kPlanners) names.emplace_back(e.name);
  return names;
}

StatusOr<std::unique_ptr<Planner>> CreatePlanner(std::string_view name, const OptionSource& options,
                                                 const PlannerEnvironment& environment) {
  for (const PlannerEntry& e : kPlanners) {
    if (name == e.name) return e.make(options, environment);
  }
  std::string names;
  for (const std::string& n : PlannerNames()) names += (names.empty() ? "" : ", ") + n;
  return Status::NotFound("unknown planner '" + std::string(name) + "' (known: " + names + ")");
}

StatusOr<std::unique_ptr<Planner>> CreatePlanner(std::string_view name, const PlannerParams& params,
                                                 const PlannerEnvironment& environment) {
  const MapOptionSource source(params, "planner '" + std::string(name) + "'");
  auto planner = CreatePlanner(name, source, environment);
  if (!planner.ok()) return planner;
  VANTAGE_RETURN_IF_ERROR(source.CheckAllUsed());
  return planner;
}

Status CheckPlannerOptions(const OptionSource& options) {
  // Every planner's options: the largest structs cover the shared keys.
  IglovOptions iglov;
  VANTAGE_RETURN_IF_ERROR(IglovSchema().Read(options, &iglov));
  UsvOptions usv;
  VANTAGE_RETURN_IF_ERROR(UsvSchema().Read(options, &usv));
  MstOptions mst;
  return MstSchema().Read(options, &mst);
}

std::vector<OptionInfo> PlannerOptionInfo(std::string_view planner) {
  for (const PlannerEntry& e : kPlanners) {
    if (planner == e.name) return e.describe();
  }
  return {};
}

std::vector<OptionInfo> PlannerOptionInfo() {
  std::vector<OptionInfo> out;
  std::set<std::string> seen;
  for (const PlannerEntry& e : kPlanners) {
    for (OptionInfo& i : e.describe()) {
      if (seen.insert(i.key).second) out.push_back(std::move(i));
    }
  }
  return out;
}

}  // namespace vantage
