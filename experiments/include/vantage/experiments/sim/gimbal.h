#pragma once
// Two-axis (yaw then pitch) camera gimbal with a 100 Hz tracking controller.
//
// Kinematics. T_world_camera = T_world_base * T_base_mount * Rz(yaw) * Ry(pitch) * R_optical,
// where T_base_mount is the mount offset (translation + roll/pitch/yaw of the gimbal base),
// yaw/pitch are the joint angles (pitch > 0 looks DOWN, as PlanResult), and R_optical maps the
// optical frame (x right, y down, z forward) into the gimbal head frame (x forward, y left,
// z up): x_o = -y_g, y_o = -z_g, z_o = x_g.
//
// Controller (per axis, every control period dt), e = target - angle:
//   v_ref = clamp(clamp(kp * e, ±v_stop(e)) + v_ff, ±max_rate)
//           (v_stop solves v^2 / (2 a) + v dt / 2 = |e|, the discrete stopping distance at
//            a = max_accel, so the axis can still stop at the target without overshoot;
//            v_ff = rate of the stabilised pitch target while the command is unchanged, the
//            IMU feed-forward of a stabilising gimbal; 0 for yaw)
//   rate += clamp(v_ref - rate, ±max_accel * dt)
//   angle += rate * dt, clamped to [min, max] (rate zeroed at a limit)
// The rate profile is trapezoidal for large steps: a step E (from rest, E >= max_rate^2 /
// max_accel) is covered in ~ E / max_rate + max_rate / max_accel, then kp takes over.
//
// Pitch stabilisation. When on, the commanded pitch is the camera's depression below the
// horizon in the gravity-levelled frame: each control period the joint pitch target is solved
// from the current base attitude so that the optical axis has world elevation -pitch_command
// (closed form, see gimbal.cpp); yaw stays relative to the base. The base attitude would come
// from the gimbal's IMU on a real robot, so using the true attitude here is not ground-truth
// leakage into the SLAM.
//
//   Gimbal g(GimbalOptions{});
//   g.Command(0.3, 0.2);                  // yaw, pitch relative to the base [rad]
//   g.Step(0.01, base_pose);              // one control period
//   Eigen::Isometry3d T_wc = g.CameraPose(base_pose);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <string>

#include "vantage/common/options.h"

namespace vantage::sim {

struct AxisLimits {
  double min_angle = -std::numbers::pi;  // [rad]
  double max_angle = std::numbers::pi;
  double max_rate = 2.0;   // [rad/s] (~115°/s, a hobby/industrial 2-axis gimbal)
  double max_accel = 8.0;  // [rad/s^2]
};

struct GimbalOptions {
  // Gimbal base on the robot base (x forward, y left, z up) [m]: 0.4 m above the axle, 0.1 m
  // forward → optical centre ~0.7 m above ground.
  Eigen::Vector3d mount_translation = Eigen::Vector3d(0.1, 0.0, 0.4);
  Eigen::Vector3d mount_rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw [rad]
  AxisLimits yaw{-std::numbers::pi, std::numbers::pi, 2.0, 8.0};
  // Pitch: 30° up to 80° down.
  AxisLimits pitch{-0.52, 1.40, 2.0, 8.0};
  // Proportional gain [1/s]: time constant 0.1 s; kp * dt = 0.1 keeps the discrete loop well
  // damped.
  double kp = 10.0;
  double control_rate = 100.0;  // [Hz]
  bool stabilize_pitch = true;
  // The key gimbal.stabilize_pitch and the rules on the members no key sets one-to-one
  // (gimbal.max_rate and max_accel set both axes); IsValid checks them.
  static const OptionSchema<GimbalOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct GimbalState {
  double yaw = 0.0, pitch = 0.0;            // joint angles [rad]
  double yaw_rate = 0.0, pitch_rate = 0.0;  // [rad/s]
};

class Gimbal {
 public:
  explicit Gimbal(const GimbalOptions& options, GimbalState initial = {});

  // Target joint yaw and (stabilised or joint) pitch; clamped to the angle limits.
  void Command(double yaw, double pitch);
  // Advance one control period; base_pose (world <- base) is used for stabilisation only.
  void Step(double dt, const Eigen::Isometry3d& base_pose);

  // Joint angles and rates after the last Step. Within a control period the joints move at
  // the constant rate set by that period's Step, so states between ticks interpolate linearly.
  const GimbalState& state() const { return state_; }
  double commanded_yaw() const { return command_yaw_; }
  double commanded_pitch() const { return command_pitch_; }
  const GimbalOptions& options() const { return options_; }

  // Joint pitch that gives the optical axis a world elevation of -depression, for joint yaw
  // `yaw` and base attitude base_pose; the solution nearest `depression`, clamped to limits.
  double StabilizedJointPitch(double yaw, double depression,
                              const Eigen::Isometry3d& base_pose) const;

  Eigen::Isometry3d MountPose() const { return mount_; }  // base <- gimbal base
  static Eigen::Isometry3d CameraPose(const Eigen::Isometry3d& base_pose,
                                      const Eigen::Isometry3d& mount, double yaw, double pitch);
  Eigen::Isometry3d CameraPose(const Eigen::Isometry3d& base_pose) const {
    return CameraPose(base_pose, mount_, state_.yaw, state_.pitch);
  }

 private:
  GimbalOptions options_;
  Eigen::Isometry3d mount_;
  GimbalState state_;
  double command_yaw_ = 0.0;
  double command_pitch_ = 0.0;
  bool has_previous_target_ = false;
  double previous_pitch_target_ = 0.0;
  double previous_command_pitch_ = 0.0;
};

}  // namespace vantage::sim
