#pragma once
// Receding-horizon view planning as a cost-function graph (paper Sec. IV-D, Eq. 20-25).
//
// For the future camera positions χ_t, t = k+1..k+L, each step has a continuous gain model
// (StepGainModel): the polynomials f_i^g of its sample circles (Eq. 13, 15). The variables are
// the L landing points, parameterised on their circles:
//   kAngle:          x_t = θ_t on the circle C_{i_t} of the step's single-step best point
//                    (the paper: the circle is fixed by the distance of p̃_t from χ_t);
//                    F_t(θ) = f_{i_t}(θ).
//   kAngleAndRadius: x_t = (θ_t, r_t); F_t(θ, r) = (1 − w) f_i(θ) + w f_{i+1}(θ) with
//                    i = ⌊(r − r_0)/Δd⌋, w = (r − r_0)/Δd − i: the circles interpolated
//                    linearly into a surface (continuous, with kinks in r at the circle radii).
// Landing point: p_t = χ_t + r_t·[cos(ψ_t + θ_t), sin(ψ_t + θ_t), 0]ᵀ with its height held at
// the terrain height h_t of the step's initial point (so p_t is smooth in x_t).
//
// Objective (Eq. 20-22), minimised:
//   f(x) = Σ_t −λ_info·½F_t(x_t)₊²  +  Σ λ_smo·‖p_{t+1} − 2p_t + p_{t−1}‖²,
// where the smoothness sum runs over every consecutive triple of (p_k, p_{k+1}, .., p_{k+L});
// p_k, the previously commanded point, is fixed (a constant inside the first term) and, when
// unknown, the sum starts at the first triple of variables. Eq. 22's index t+1 = k+L+1 lies
// outside the horizon, so that triple is dropped. Gradients (Eq. 24-25) are analytic.
//
// Cost terms (CostTerm, vantage/optim/cost_graph.h):
//   InfoTerm        unary,   value −λ_info·½F₊², gradient −λ_info·F₊·∂F, F₊ = max(F, 0):
//                   the sampled gains are >= 0 but a fitted polynomial can dip below zero,
//                   where the paper's −½F² would reward a large NEGATIVE gain (seen in tests).
//                   −½F₊² equals Eq. 21 wherever F >= 0 and is C¹.
//                   Least squares: a SURROGATE r = √λ_info·(F_ref − F) with F_ref ≥ max F_t
//                   (the step's maximum over its circles). Σr² decreases in F like −½F² for
//                   0 ≤ F ≤ F_ref, so the single-term maximiser is the same, but the weight of
//                   information against smoothness differs (∂/∂F is −2λ(F_ref − F) instead of
//                   −λF): a trust-region solver optimises a nearby, not the same, horizon
//                   problem. The planner always reports the Eq. 20 value.
//   SmoothnessTerm  ternary (binary with the fixed p_k), exact least squares
//                   r = √λ_smo·(p_{t+1} − 2p_t + p_{t−1}) ∈ R³.
//   Constraints c(x) ≤ 0 (optional): gimbal yaw/pitch limits of each p_t seen from the predicted
//                   base pose of step t, and |θ_t − θ_{t−1}| ≤ Δ_max (max change per step).
// Bounds: θ_t ∈ [−N_SP/2·Δθ, N_SP/2·Δθ] (the fitted interval), r_t ∈ [r_0, r_{N_AP}].
//
// Usage:
//   auto problem = vantage::BuildHorizonProblem(steps, initial, previous_point, options, gimbal);
//   std::vector<double> x = problem->initial_x;
//   SolverSummary s = solver->Solve(problem->graph, x);
//   Eigen::Vector3d next = problem->Points(x)[0];

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/optim/cost_graph.h"
#include "vantage/planning/gimbal.h"
#include "vantage/planning/polynomial.h"
#include "vantage/common/options.h"

namespace vantage {

enum class HorizonVariables { kAngle, kAngleAndRadius };
constexpr std::array<EnumName<HorizonVariables>, 2> EnumNames(HorizonVariables) {
  return {
      {{HorizonVariables::kAngle, "angle"}, {HorizonVariables::kAngleAndRadius, "angle-radius"}}};
}
// Scale of the Eq. 20 terms (ablation, config horizon.objective):
//   kRaw:        as written: λ_info·½F² [gain²] against λ_smo·‖Δ²p‖² [m²];
//   kNormalized: the information of step t divided by its F_ref (StepGainModel::
//                gain_upper_bound), so it lies in [0, 1] per step — weight λ_info/F_ref,t² —
//                and the smoothness divided by the squared sample spacing s² (weight
//                λ_smo/s²; the IGLOV planner sets s = r_{N_AP/2}·Δθ, the arc between two
//                samples on the middle circle).
enum class HorizonObjective { kRaw, kNormalized };
constexpr std::array<EnumName<HorizonObjective>, 2> EnumNames(HorizonObjective) {
  return {{{HorizonObjective::kRaw, "raw"}, {HorizonObjective::kNormalized, "normalized"}}};
}

struct HorizonOptions {
  int horizon_length = 6;    // L (Table I)
  double lambda_info = 1.0;  // λ_info (Table I)
  double lambda_smo = 0.12;  // λ_smo (Table I)
  HorizonVariables variables = HorizonVariables::kAngle;
  HorizonObjective objective = HorizonObjective::kRaw;
  double sample_spacing = 1.0;  // s of kNormalized [m] (> 0)
  // Add the gimbal yaw/pitch limits as constraints c(x) ≤ 0 (solvers that do not support
  // constraints ignore them; the planner clamps the final angles in any case).
  bool constrain_gimbal = false;
  // Max |θ_t − θ_{t−1}| between consecutive horizon steps [rad]; +inf: no constraint.
  double max_angle_change = std::numeric_limits<double>::infinity();
  // The keys horizon.*; sample_spacing is the planner's (no key). IsValid checks the same
  // declarations.
  static const OptionSchema<HorizonOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

// Continuous gain model of one horizon step.
struct StepGainModel {
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();             // χ_t (gimbal centre)
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  // predicted base pose at t
  double motion_yaw = 0.0;                                      // ψ_t
  double landing_height = 0.0;                                  // h_t
  std::vector<double> radii;                                    // r_i, ascending, equally spaced
  std::vector<Polynomial1d> circles;                            // f_i^g
  double min_angle = 0.0, max_angle = 0.0;                      // fitted θ interval
  double gain_upper_bound = 0.0;  // F_ref for the least-squares surrogate

  // F at (θ, r) — on circle `circle` when circle >= 0 (r ignored), else interpolated in r —
  // and optionally ∂F/∂θ, ∂F/∂r (0 for a fixed circle).
  double Gain(double theta, double radius, int circle, double* dtheta, double* dradius) const;
  // The landing point at (θ, r) and optionally ∂p/∂θ, ∂p/∂r (one sine/cosine pair).
  Eigen::Vector3d Point(double theta, double radius, Eigen::Vector3d* dtheta = nullptr,
                        Eigen::Vector3d* dradius = nullptr) const;
};

// ∂p/∂x of one horizon variable: 3 rows, 1 or 2 columns, stored inline (no heap allocation in
// the solvers' inner loops).
using PointJacobianMatrix = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 2>;

// One landing point of the horizon as a function of its parameter block.
struct HorizonVariable {
  std::shared_ptr<const StepGainModel> step;
  int circle = -1;      // kAngle: the fixed circle; kAngleAndRadius: -1
  double radius = 0.0;  // kAngle: r_{circle}
  int BlockSize() const { return circle >= 0 ? 1 : 2; }
  // The point and optionally its Jacobian (columns ∂p/∂x_j, j < BlockSize()).
  Eigen::Vector3d Point(const double* x, PointJacobianMatrix* jacobian = nullptr) const;
  PointJacobianMatrix Jacobian(const double* x) const;
  double Gain(const double* x, double* gradient) const;
};

class InfoTerm final : public CostTerm {
 public:
  InfoTerm(HorizonVariable variable, double lambda_info, std::string name);
  std::string Name() const override { return name_; }
  std::vector<int> BlockSizes() const override { return {variable_.BlockSize()}; }
  bool Evaluate(const double* const* blocks, double* value,
                double* const* gradients) const override;
  LeastSquaresForm least_squares_form() const override { return LeastSquaresForm::kSurrogate; }
  int NumResiduals() const override { return 1; }
  bool EvaluateResiduals(const double* const* blocks, double* residuals,
                         double* const* jacobians) const override;

 private:
  HorizonVariable variable_;
  double lambda_;
  std::string name_;
};

class SmoothnessTerm final : public CostTerm {
 public:
  // Over (p_a, p_b, p_c) → λ‖p_c − 2p_b + p_a‖². With `fixed_first`, p_a is that constant and
  // the term reads only the blocks of b and c.
  SmoothnessTerm(std::optional<Eigen::Vector3d> fixed_first, std::vector<HorizonVariable> variables,
                 double lambda_smo, std::string name);
  std::string Name() const override { return name_; }
  std::vector<int> BlockSizes() const override;
  bool Evaluate(const double* const* blocks, double* value,
                double* const* gradients) const override;
  LeastSquaresForm least_squares_form() const override { return LeastSquaresForm::kExact; }
  int NumResiduals() const override { return 3; }
  bool EvaluateResiduals(const double* const* blocks, double* residuals,
                         double* const* jacobians) const override;

 private:
  std::optional<Eigen::Vector3d> fixed_first_;
  std::vector<HorizonVariable> variables_;  // 2 (with fixed_first) or 3
  double sqrt_lambda_;
  std::string name_;
};

// sign·(angle(p) − limit) ≤ 0 for the gimbal yaw or pitch of p seen from step's base pose.
class GimbalLimitConstraint final : public CostTerm {
 public:
  enum class Angle { kYaw, kPitch };
  GimbalLimitConstraint(HorizonVariable variable, Eigen::Vector3d mount_offset, Angle angle,
                        double limit, double sign, std::string name);
  std::string Name() const override { return name_; }
  std::vector<int> BlockSizes() const override { return {variable_.BlockSize()}; }
  bool Evaluate(const double* const* blocks, double* value,
                double* const* gradients) const override;

 private:
  HorizonVariable variable_;
  Eigen::Vector3d mount_offset_;
  Angle angle_;
  double limit_, sign_;
  std::string name_;
};

// sign·(θ_b − θ_a) − max_change ≤ 0.
class AngleChangeConstraint final : public CostTerm {
 public:
  AngleChangeConstraint(int size_a, int size_b, double max_change, double sign, std::string name);
  std::string Name() const override { return name_; }
  std::vector<int> BlockSizes() const override { return {size_a_, size_b_}; }
  bool Evaluate(const double* const* blocks, double* value,
                double* const* gradients) const override;

 private:
  int size_a_, size_b_;
  double max_change_, sign_;
  std::string name_;
};

struct HorizonProblem {
  CostGraph graph;
  std::vector<HorizonVariable> variables;  // one per step, block index == step index
  std::vector<double> initial_x;
  // Landing points of x (one per step).
  std::vector<Eigen::Vector3d> Points(std::span<const double> x) const;
};

// Initial point of one step: the single-step best point (Eq. 19) on circle `circle`.
struct HorizonStart {
  int circle = 0;
  double theta = 0.0;
};

StatusOr<HorizonProblem> BuildHorizonProblem(
    const std::vector<std::shared_ptr<const StepGainModel>>& steps,
    const std::vector<HorizonStart>& starts, const std::optional<Eigen::Vector3d>& previous_point,
    const HorizonOptions& options, const GimbalOptions& gimbal);

}  // namespace vantage
