#include "vantage/experiments/sim/gimbal.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace vantage::sim {
namespace {

double WrapAngle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// One control period of one axis (see gimbal.h).
void TrackAxis(double target, double feedforward, const AxisLimits& lim, double kp, double dt,
               double* angle, double* rate) {
  target = std::clamp(target, lim.min_angle, lim.max_angle);
  const double e = target - *angle;
  // Largest rate from which the discrete loop (rate, then angle += rate dt) can still stop
  // within |e| at max_accel: v^2 / (2 a) + v dt / 2 <= |e|.
  const double a_dt = lim.max_accel * dt;
  const double v_stop = std::max(
      0.0, -0.5 * a_dt + std::sqrt(0.25 * a_dt * a_dt + 2.0 * lim.max_accel * std::abs(e)));
  const double v_ref =
      std::clamp(std::clamp(kp * e, -v_stop, v_stop) + feedforward, -lim.max_rate, lim.max_rate);
  const double dv_max = lim.max_accel * dt;
  *rate += std::clamp(v_ref - *rate, -dv_max, dv_max);
  *angle += *rate * dt;
  if (*angle > lim.max_angle) {
    *angle = lim.max_angle;
    *rate = std::min(*rate, 0.0);
  } else if (*angle < lim.min_angle) {
    *angle = lim.min_angle;
    *rate = std::max(*rate, 0.0);
  }
}

Eigen::Matrix3d OpticalInGimbalHead() {
  Eigen::Matrix3d R;
  // Columns: optical x, y, z expressed in the head frame (x fwd, y left, z up).
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

}  // namespace

const OptionSchema<GimbalOptions>& GimbalOptions::Schema() {
  using O = GimbalOptions;
  // Slack on the 2π bound of an axis' angle range (a full turn written as [-π, π]).
  constexpr double kFullTurnSlack = 1e-12;
  static const OptionSchema<O> s = [] {
    OptionSchema<O> schema = OptionSchema<O>().Add(
        {.key = "gimbal.stabilize_pitch", .doc = "pitch held against base swing (Sec. IV-D)"},
        &O::stabilize_pitch);
    schema.Require({}, "GimbalOptions: mount offset must be finite", [](const O& o) {
      return o.mount_translation.allFinite() && o.mount_rpy.allFinite();
    });
    for (const auto& named_axis : {std::pair{"yaw", &O::yaw}, std::pair{"pitch", &O::pitch}}) {
      // Not a structured binding: clang-tidy's clang 14 cannot capture those in lambdas.
      AxisLimits O::*const axis = named_axis.second;
      const std::string n = std::string("GimbalOptions::") + named_axis.first;
      schema
          .Require({}, n + ": min_angle must be < max_angle (finite)",
                   [axis](const O& o) {
                     const AxisLimits& l = o.*axis;
                     return std::isfinite(l.min_angle) && std::isfinite(l.max_angle) &&
                            l.min_angle < l.max_angle;
                   })
          .Require({}, n + ": angle range must not exceed 2 pi",
                   [axis](const O& o) {
                     const AxisLimits& l = o.*axis;
                     return l.max_angle - l.min_angle <= 2.0 * std::numbers::pi + kFullTurnSlack;
                   })
          .Require({}, n + ": max_rate must be finite and > 0 (gimbal.max_rate sets both axes)",
                   [axis](const O& o) {
                     const double r = (o.*axis).max_rate;
                     return r > 0.0 && std::isfinite(r);
                   })
          .Require({}, n + ": max_accel must be finite and > 0 (gimbal.max_accel sets both axes)",
                   [axis](const O& o) {
                     const double a = (o.*axis).max_accel;
                     return a > 0.0 && std::isfinite(a);
                   });
    }
    schema
        .Require({}, "GimbalOptions::control_rate must be finite and > 0",
                 [](const O& o) { return o.control_rate > 0.0 && std::isfinite(o.control_rate); })
        // Forward-Euler stability of the P loop needs kp * dt < 2; < 1 avoids oscillation.
        .Require({}, "GimbalOptions::kp must be in (0, control_rate)",
                 [](const O& o) { return o.kp > 0.0 && o.kp / o.control_rate < 1.0; });
    return schema;
  }();
  return s;
}

Gimbal::Gimbal(const GimbalOptions& options, GimbalState initial)
    : options_(options), state_(initial) {
  mount_ = Eigen::Isometry3d::Identity();
  mount_.linear() = (Eigen::AngleAxisd(options.mount_rpy.z(), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(options.mount_rpy.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(options.mount_rpy.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  mount_.translation() = options.mount_translation;
  command_yaw_ = state_.yaw;
  command_pitch_ = state_.pitch;
}

void Gimbal::Command(double yaw, double pitch) {
  command_yaw_ = std::clamp(yaw, options_.yaw.min_angle, options_.yaw.max_angle);
  command_pitch_ = std::clamp(pitch, options_.pitch.min_angle, options_.pitch.max_angle);
}

double Gimbal::StabilizedJointPitch(double yaw, double depression,
                                    const Eigen::Isometry3d& base_pose) const {
  // Optical axis d(theta) = R_wm Rz(yaw) (cos theta, 0, -sin theta) = cos(theta) a - sin(theta) b.
  // Its world z is  a_z cos(theta) - b_z sin(theta) = R cos(theta + phi),  R = |(a_z, b_z)|,
  // phi = atan2(b_z, a_z); we want it to equal -sin(depression).
  const Eigen::Matrix3d R_wy =
      base_pose.linear() * mount_.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  const double a_z = R_wy(2, 0), b_z = R_wy(2, 2);
  const double r = std::hypot(a_z, b_z);
  const double phi = std::atan2(b_z, a_z);
  const double c = std::clamp(-std::sin(depression) / r, -1.0, 1.0);
  const double theta1 = WrapAngle(std::acos(c) - phi);
  const double theta2 = WrapAngle(-std::acos(c) - phi);
  const double best =
      std::abs(WrapAngle(theta1 - depression)) <= std::abs(WrapAngle(theta2 - depression)) ? theta1
                                                                                           : theta2;
  return std::clamp(best, options_.pitch.min_angle, options_.pitch.max_angle);
}

void Gimbal::Step(double dt, const Eigen::Isometry3d& base_pose) {
  const double pitch_target = options_.stabilize_pitch
                                  ? StabilizedJointPitch(state_.yaw, command_pitch_, base_pose)
                                  : command_pitch_;
  // Feed-forward of the stabilisation target's rate (base swing seen by the IMU), only while
  // the command is unchanged, so a new command is tracked by the feedback law alone.
  const bool same_command = has_previous_target_ && command_pitch_ == previous_command_pitch_;
  const double pitch_feedforward =
      same_command && dt > 0.0 ? (pitch_target - previous_pitch_target_) / dt : 0.0;
  TrackAxis(command_yaw_, 0.0, options_.yaw, options_.kp, dt, &state_.yaw, &state_.yaw_rate);
  TrackAxis(pitch_target, pitch_feedforward, options_.pitch, options_.kp, dt, &state_.pitch,
            &state_.pitch_rate);
  has_previous_target_ = true;
  previous_pitch_target_ = pitch_target;
  previous_command_pitch_ = command_pitch_;
}

Eigen::Isometry3d Gimbal::CameraPose(const Eigen::Isometry3d& base_pose,
                                     const Eigen::Isometry3d& mount, double yaw, double pitch) {
  static const Eigen::Matrix3d kOptical = OpticalInGimbalHead();
  Eigen::Isometry3d joints = Eigen::Isometry3d::Identity();
  joints.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                        .toRotationMatrix() *
                    kOptical;
  return base_pose * mount * joints;
}

}  // namespace vantage::sim
