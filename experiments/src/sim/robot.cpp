#include "vantage/experiments/sim/robot.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "random.h"

namespace vantage::sim {
namespace {
// Vibration spectrum: three partials with these weights and frequency ratios (see robot.h).
constexpr double kVibrationWeights[3] = {0.6, 0.3, 0.1};
constexpr double kVibrationRatios[3] = {1.0, 1.7, 2.9};
constexpr double kVibrationJitter = 0.1;  // ±10 % seeded frequency jitter
constexpr double kMinChord = 1e-9;        // [m], below: fall back to the segment tangent

bool Positive(double x) { return x > 0.0 && std::isfinite(x); }
}  // namespace

const OptionSchema<RobotOptions>& RobotOptions::Schema() {
  using O = RobotOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "robot.speed", .unit = "m/s", .doc = "base speed along the path", .lo = 0.05,
                .hi = 20.0},
               &O::speed)
          .Add({.key = "robot.vibration_amplitude", .unit = "rad",
                .doc = "base angular vibration amplitude (not in the paper)", .lo = 0.0, .hi = 0.5},
               &O::vibration_amplitude)
          // The chassis geometry and vibration frequency have no keys.
          .Require({}, "RobotOptions::base_height must be finite",
                   [](const O& o) { return std::isfinite(o.base_height); })
          .Require({}, "RobotOptions::wheelbase and track_width must be finite and > 0",
                   [](const O& o) { return Positive(o.wheelbase) && Positive(o.track_width); })
          .Require({}, "RobotOptions::heading_smoothing_distance must be finite and > 0",
                   [](const O& o) { return Positive(o.heading_smoothing_distance); })
          .Require({}, "RobotOptions::vibration_frequency must be finite and > 0",
                   [](const O& o) { return Positive(o.vibration_frequency); });
  return s;
}

Robot::Robot(const Polyline* path, const HeightField* terrain, const RobotOptions& options,
             std::uint64_t seed)
    : path_(path), terrain_(terrain), options_(options) {
  std::mt19937_64 rng(internal::MixSeed(seed, internal::kVibrationStream));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (auto& axis : vibration_) {
    for (int k = 0; k < 3; ++k) {
      const double jitter = 1.0 + kVibrationJitter * (2.0 * unit(rng) - 1.0);
      axis[k] = {kVibrationWeights[k], options_.vibration_frequency * kVibrationRatios[k] * jitter,
                 2.0 * std::numbers::pi * unit(rng)};
    }
  }
}

double Robot::Vibration(int axis, double t) const {
  double v = 0.0;
  for (const VibrationTerm& term : vibration_[axis])
    v += term.weight * std::sin(2.0 * std::numbers::pi * term.frequency * t + term.phase);
  return options_.vibration_amplitude * v;
}

BaseState Robot::StateAt(double time) const {
  BaseState st;
  st.time = time;
  const double length = path_->Length();
  const double s = std::clamp(options_.speed * time, 0.0, length);
  st.arc_length = s;
  st.finished = options_.speed * time >= length;
  const PathSample here = path_->Sample(s);
  const double d = options_.heading_smoothing_distance;
  const Eigen::Vector2d chord = path_->Sample(std::min(s + d, length)).position -
                                path_->Sample(std::max(s - d, 0.0)).position;
  const Eigen::Vector2d heading = chord.norm() > kMinChord ? chord.normalized() : here.tangent;
  const Eigen::Vector2d left(-heading.y(), heading.x());

  const Eigen::Vector2d p = here.position;
  const double half_l = 0.5 * options_.wheelbase, half_w = 0.5 * options_.track_width;
  auto h = [&](const Eigen::Vector2d& q) { return terrain_->Height(q.x(), q.y()); };
  const double h_front =
      0.5 * (h(p + half_l * heading + half_w * left) + h(p + half_l * heading - half_w * left));
  const double h_rear =
      0.5 * (h(p - half_l * heading + half_w * left) + h(p - half_l * heading - half_w * left));
  const double h_left =
      0.5 * (h(p + half_l * heading + half_w * left) + h(p - half_l * heading + half_w * left));
  const double h_right =
      0.5 * (h(p + half_l * heading - half_w * left) + h(p - half_l * heading - half_w * left));

  st.yaw = std::atan2(heading.y(), heading.x()) + Vibration(2, time);
  st.pitch = std::atan2(h_rear - h_front, options_.wheelbase) + Vibration(1, time);
  st.roll = std::atan2(h_left - h_right, options_.track_width) + Vibration(0, time);
  const double ground = 0.5 * (h_front + h_rear);
  st.pose.linear() = (Eigen::AngleAxisd(st.yaw, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(st.pitch, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(st.roll, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  st.pose.translation() = Eigen::Vector3d(p.x(), p.y(), ground + options_.base_height);
  return st;
}

}  // namespace vantage::sim
