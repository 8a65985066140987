#include "vantage/planning/sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vantage {

bool SamplingOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(min_radius > 0.0) || !std::isfinite(min_radius)) {
    return fail("sampling.min_radius must be > 0 (got " + std::to_string(min_radius) + ")");
  }
  if (!(radius_step > 0.0) || !std::isfinite(radius_step)) {
    return fail("sampling.radius_step must be > 0 (got " + std::to_string(radius_step) + ")");
  }
  if (num_anchor_points < 0) {
    return fail("sampling.num_anchor_points must be >= 0 (got " +
                std::to_string(num_anchor_points) + ")");
  }
  if (num_samples < 2 || num_samples % 2 != 0) {
    return fail("sampling.num_samples must be even and >= 2 (got " + std::to_string(num_samples) +
                ")");
  }
  if (!(angle_step > 0.0) || !std::isfinite(angle_step)) {
    return fail("sampling.angle_step must be > 0 (got " + std::to_string(angle_step) + ")");
  }
  constexpr double kAngleSlack = kSamplingAngleSlack;
  if (!(sector_half_angle >= angle_step * (1.0 - kAngleSlack)) ||
      !(sector_half_angle <= std::numbers::pi + kAngleSlack)) {
    return fail("sampling.sector_half_angle must be in [angle_step, pi] (got " +
                std::to_string(sector_half_angle) + ")");
  }
  const int half_grid = num_samples / 2;  // samples each side before the sector cut
  const double full_grid = half_grid * angle_step;
  if (full_grid > std::numbers::pi + kAngleSlack) {
    return fail("sampling: num_samples/2 * angle_step must be <= pi (got " +
                std::to_string(full_grid) + ")");
  }
  return true;
}

int SamplingOptions::half_count() const {
  // Slack: θ_max = 60° with Δθ = 20° is 3 steps up to rounding.
  constexpr double kCountSlack = 1e-9;
  const double in_sector = std::floor(sector_half_angle / angle_step + kCountSlack);
  return std::min(num_samples / 2, static_cast<int>(in_sector));
}

Eigen::Vector2d SampleOffset(double radius, double theta, double motion_yaw) {
  return radius * Eigen::Vector2d(std::cos(motion_yaw + theta), std::sin(motion_yaw + theta));
}

double YawOf(const Eigen::Vector3d& direction) {
  return std::atan2(direction.y(), direction.x());
}

double WrapAngle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - std::numbers::pi;
}

}  // namespace vantage
