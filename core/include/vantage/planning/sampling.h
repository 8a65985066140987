#pragma once
// View-landing-point sampling around the camera (paper Sec. IV-A, Eq. 10).
//
// Sample circles C_i of radius r_i = P_min + i·Δd, i = 0..N_AP, are centred on the camera
// position χ^wc (the gimbal centre). On each circle N_SP + 1 points lie at the angles
//     θ_{i,j} = k·Δθ,  k = −N_SP/2 .. N_SP/2,  j = k + N_SP/2 = 0..N_SP,
// measured from the robot's motion direction ψ (the anchor point ^a p_i has θ = 0):
//     p_{i,j} = χ^wc + r_i·[cos(ψ + θ_{i,j}), sin(ψ + θ_{i,j}), 0]ᵀ      (horizontal part)
// Convention: our base frame is x forward, z up, and θ is positive counter-clockwise about z
// (to the left), the same sign as the gimbal yaw. The paper writes [r sin(θ+θ_b), r cos(θ+θ_b)]
// with the y axis forward and θ clockwise; the two are mirror images, so gains, fits and
// optima are the same up to the sign of θ.
//
// The height of a landing point is not the camera height (the paper's literal Eq. 10, z offset
// 0) but the terrain: see LandingHeight in vantage/planning/gain.h.
//
// Usage:
//   vantage::SamplingOptions s;                        // Table I defaults
//   for (int i = 0; i < s.num_circles(); ++i)
//     for (int j = 0; j < s.points_per_circle(); ++j)
//       Eigen::Vector2d xy = camera.head<2>() + SampleOffset(s.Radius(i), s.Angle(j), yaw);

#include <Eigen/Core>
#include <numbers>
#include <string>

#include "vantage/common/options.h"

namespace vantage {

// Relative slack of the angle checks: N_SP/2·Δθ = π given in degrees (20° · 9) is π only up
// to rounding.
inline constexpr double kSamplingAngleSlack = 1e-9;

struct SamplingOptions {
  // P_min [m]: radius of the innermost circle (Table I: 2 m).
  double min_radius = 2.0;
  // Δd [m]: radial distance between neighbouring circles (Table I: 0.4 m).
  double radius_step = 0.4;
  // N_AP: number of anchor points beyond the first; circles i = 0..N_AP (Table I: 10).
  int num_anchor_points = 10;
  // N_SP: samples per circle minus one; must be even (Table I: 18).
  int num_samples = 18;
  // Δθ [rad] (Table I: 20°). N_SP/2·Δθ must not exceed π.
  double angle_step = 20.0 * std::numbers::pi / 180.0;
  // θ_max [rad]: half-angle of the sampled sector around the motion direction (ablation; the
  // paper samples all of [−π, π]). Keeps Δθ and drops the samples with |θ| > θ_max, so a
  // circle has 2·⌊θ_max/Δθ⌋ + 1 points (at most N_SP + 1). Must be >= Δθ.
  double sector_half_angle = std::numbers::pi;

  // The keys sampling.* (Table I names), their ranges and the rules across them; IsValid
  // checks the same declarations.
  static const OptionSchema<SamplingOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }

  int num_circles() const { return num_anchor_points + 1; }
  // Samples on each side of the motion direction: min(N_SP/2, ⌊θ_max/Δθ⌋).
  int half_count() const;
  int points_per_circle() const { return 2 * half_count() + 1; }
  double Radius(int circle) const { return min_radius + circle * radius_step; }
  double max_radius() const { return Radius(num_anchor_points); }
  // θ of sample j (0..points_per_circle() − 1), relative to the motion direction.
  double Angle(int sample) const { return (sample - half_count()) * angle_step; }
  // Largest |θ| of the grid: half_count()·Δθ (N_SP/2·Δθ with the paper's sector).
  double max_angle() const { return half_count() * angle_step; }
};

// Horizontal offset r·[cos(ψ + θ), sin(ψ + θ)] of a landing point from the camera (Eq. 10).
Eigen::Vector2d SampleOffset(double radius, double theta, double motion_yaw);

// atan2(d_y, d_x): yaw of a horizontal direction.
double YawOf(const Eigen::Vector3d& direction);
// The angle wrapped into (−π, π].
double WrapAngle(double angle);

}  // namespace vantage
