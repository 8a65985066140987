#pragma once
// Two-axis gimbal kinematics: view-landing-point <-> yaw/pitch relative to the robot base.
//
// The gimbal rotates about its centre o, fixed in the base frame (x forward, z up) at
// `mount_offset`; the camera's optical centre is taken to coincide with o (the offset between
// them is small against the 2-6 m landing distances). The optical axis in the base frame is
//     a(ψ, φ) = [cos φ cos ψ, cos φ sin ψ, −sin φ]ᵀ            (yaw ψ about z, pitch φ > 0 down)
// Inverse kinematics of a landing point p (world): d = T_wb⁻¹ p − o (base frame),
//     ψ = atan2(d_y, d_x),   φ = atan2(−d_z, √(d_x² + d_y²)),
// and the angles are clamped into the joint limits (the result says whether it clamped).
// Forward kinematics intersects the ray o + s·a, s > 0, with a horizontal plane in the world.
//
// Usage:
//   vantage::GimbalKinematics g(vantage::GimbalOptions{});
//   auto angles = g.Inverse(base_pose, landing_point);
//   if (angles.ok()) gimbal.Command(angles->yaw, angles->pitch);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>
#include <optional>
#include <string>

#include "vantage/common/status.h"
#include "vantage/common/options.h"

namespace vantage {

struct GimbalOptions {
  // Gimbal centre in the base frame [m]. The paper does not state it; 0.5 m above the base
  // origin is roughly the gimbal height of its terrain vehicle (Fig. 5). Set it for your robot.
  Eigen::Vector3d mount_offset = Eigen::Vector3d(0.0, 0.0, 0.5);
  // Joint limits [rad]. Defaults: full yaw circle, pitch from straight up to straight down.
  double min_yaw = -std::numbers::pi;
  double max_yaw = std::numbers::pi;
  double min_pitch = -0.5 * std::numbers::pi;
  double max_pitch = 0.5 * std::numbers::pi;
  // The joint limits as keys min_yaw_deg, ... [deg] (the planner's are planner.min_yaw_deg,
  // ...); the mount is not a key (the world's). IsValid checks the same declarations.
  static const OptionSchema<GimbalOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct GimbalAngles {
  double yaw = 0.0;
  double pitch = 0.0;
  bool clamped = false;  // the exact angles were outside the limits and were clamped
};

class GimbalKinematics {
 public:
  explicit GimbalKinematics(GimbalOptions options) : options_(std::move(options)) {}
  const GimbalOptions& options() const { return options_; }

  // Gimbal centre (= camera position χ^wc) in the world.
  Eigen::Vector3d CenterInWorld(const Eigen::Isometry3d& base_pose) const;
  // Optical axis a(ψ, φ) in the base frame (unit vector).
  static Eigen::Vector3d AxisInBase(double yaw, double pitch);
  // Exact (unclamped) yaw and pitch of a direction d in the base frame, and optionally their
  // gradients w.r.t. d. d must not be vertical (d_x = d_y = 0) for the yaw to be defined.
  static void AnglesOfDirection(const Eigen::Vector3d& d, double* yaw, double* pitch,
                                Eigen::Vector3d* dyaw = nullptr, Eigen::Vector3d* dpitch = nullptr);

  // The joint angle equivalent to `angle` (± 2πk) nearest `current`, clamped into
  // [min_angle, max_angle]: how a yaw command is sent to a joint so that a view direction
  // crossing ±π does not turn the camera the long way round.
  static double NearestJointAngle(double angle, double current, double min_angle, double max_angle);
  // Inverse kinematics. InvalidArgument for a non-finite point or one straight above/below the
  // gimbal centre (yaw undefined).
  StatusOr<GimbalAngles> Inverse(const Eigen::Isometry3d& base_pose,
                                 const Eigen::Vector3d& landing_point) const;
  // Forward kinematics: where the optical axis meets the world plane z = plane_height;
  // nullopt if it never does (axis parallel to or pointing away from the plane).
  std::optional<Eigen::Vector3d> LandingPointOnPlane(const Eigen::Isometry3d& base_pose, double yaw,
                                                     double pitch, double plane_height) const;

 private:
  GimbalOptions options_;
};

}  // namespace vantage
