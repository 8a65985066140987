#pragma once
// The view planners: IGLOV (paper Sec. IV) and the baselines of Sec. V-C.
//
//  pas    Passive: the camera is fixed to the base (yaw 0, pitch `fixed_pitch`); the landing
//         point is where that axis meets the terrain plane.
//  usv    Uniform sampling in view space: `num_yaws` (10) yaws uniform in [−π, π) at the fixed
//         pitch; the information of a view is the fused information I (Eq. 9) summed over the
//         occupied voxels inside the camera frustum (69°×42°, max range 10 m, Table I); the
//         view with the largest sum wins.
//  mst    Monte-Carlo sampling in task space: `num_samples` (500) landing points uniform in the
//         disc of radius 5 m around the camera (seeded std::mt19937_64, state kept across cycles,
//         Reset() reseeds); the information of a point is Σ I over S_np (Eq. 12 without the
//         motion penalty: a single 0.4 m voxel is usually empty); the best point wins.
//  rsdt   Eq. 10 sampling + Eq. 12 gain, the best sample; no regression, no horizon.
//  iglov  Eq. 10-12 on every horizon step, polynomial per circle (Eq. 13-16), best point per
//         circle (Eq. 17-19) as initial values, receding-horizon cost graph (Eq. 20-25) solved by
//         the injected Solver; returns p̂_{k+1}.
//
// Common conventions:
//  * Motion direction ψ: towards the first predicted base position, else along base_velocity,
//    else the base x axis. For horizon step t: from position t−1 to t (the previous direction
//    when they coincide). Missing future positions are predicted with constant velocity:
//    base + v·(t+1)·prediction_time_step.
//  * The predicted base pose of step t is level with yaw ψ_t; its camera is the gimbal centre.
//  * Empty map or all-zero information → kFallbackMotionDirection: the landing point lies at
//    `fallback_distance` along ψ on the terrain (or ground plane).
//  * IGLOV: a failed polynomial fit or solver (SolverSummary::IsUsable() false) →
//    kFallbackSingleStep: the single-step best point of step k+1 (Eq. 19).
//  * yaw/pitch: gimbal IK of the landing point from the CURRENT base pose, clamped to the limits.
//  * objective: IGLOV — the Eq. 20 value at the returned horizon points (the points of the
//    returned solution, whatever the solver optimised internally); rsdt — −g of the chosen
//    sample (normalised like the gains); pas/usv/mst — −(information of the chosen view).
//
// Usage:
//   vantage::IglovOptions opt;                       // Table I parameters
//   auto planner = vantage::CreateIglovPlanner(opt, std::move(solver));
//   vantage::PlanResult r = (*planner)->Plan(input);

#include <cstdint>
#include <memory>
#include <numbers>
#include <string>

#include "vantage/common/status.h"
#include "vantage/planning/gain.h"
#include "vantage/planning/gimbal.h"
#include "vantage/planning/horizon.h"
#include "vantage/planning/iglov_release.h"
#include "vantage/planning/planner.h"
#include "vantage/planning/polynomial.h"
#include "vantage/planning/sampling.h"

namespace vantage {

struct PlannerCommonOptions {
  SamplingOptions sampling;
  GainOptions gain;
  GimbalOptions gimbal;
  // Distance of the fallback (and PAS/USV) landing point from the camera [m]: the middle
  // circle radius r_{N_AP/2} of Table I (4 m).
  double fallback_distance = 4.0;
  // Time step of the constant-velocity prediction [s] (used only without future positions).
  double prediction_time_step = 0.1;
  // The keys sampling.*, gain.*, planner.* (the planner's gimbal limits). IsValid checks the same declarations.
  static const OptionSchema<PlannerCommonOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct PasOptions {
  PlannerCommonOptions common;
  // The common keys. IsValid checks the same declarations.
  static const OptionSchema<PasOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct UsvOptions {
  PlannerCommonOptions common;
  int num_yaws = 10;                                        // Sec. V-C
  double horizontal_fov = 69.0 * std::numbers::pi / 180.0;  // Table I
  double vertical_fov = 42.0 * std::numbers::pi / 180.0;    // Table I
  double max_range = 10.0;                                  // Table I [m]
  // The common keys and usv.*. IsValid checks the same declarations.
  static const OptionSchema<UsvOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct MstOptions {
  PlannerCommonOptions common;
  int num_samples = 500;      // Sec. V-C
  double max_distance = 5.0;  // Sec. V-C [m]
  std::uint64_t seed = 1;     // the run's (vantage run --seeds), not a key
  // The common keys and mst.*. IsValid checks the same declarations.
  static const OptionSchema<MstOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct RsdtOptions {
  PlannerCommonOptions common;
  // The common keys. IsValid checks the same declarations.
  static const OptionSchema<RsdtOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct IglovOptions {
  // paper (default): Sec. IV as written; release / release_fixed: the authors' code
  // (vantage/planning/iglov_release.h; docs/planning.md), which ignores polynomial, best_point,
  // horizon and the solver, and uses `release` (off_by_one set by the preset).
  IglovPreset preset = IglovPreset::kPaper;
  ReleaseOptions release;
  PlannerCommonOptions common;
  PolynomialFitOptions polynomial;
  BestPointOptions best_point;
  HorizonOptions horizon;
  // planner.preset, the common keys, polynomial.*, horizon.* and release.*. IsValid checks the same declarations.
  static const OptionSchema<IglovOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

StatusOr<std::unique_ptr<Planner>> CreatePasPlanner(const PasOptions& options);
StatusOr<std::unique_ptr<Planner>> CreateUsvPlanner(const UsvOptions& options);
StatusOr<std::unique_ptr<Planner>> CreateMstPlanner(const MstOptions& options);
StatusOr<std::unique_ptr<Planner>> CreateRsdtPlanner(const RsdtOptions& options);
StatusOr<std::unique_ptr<Planner>> CreateIglovPlanner(const IglovOptions& options,
                                                      std::unique_ptr<Solver> solver);

// Pitch of the fixed PAS/USV view: the axis meets the ground plane at fallback_distance
// (atan2(mount height, distance)).
double FixedViewPitch(const PlannerCommonOptions& options);

}  // namespace vantage
