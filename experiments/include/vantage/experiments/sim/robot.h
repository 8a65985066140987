#pragma once
// A ground robot following a Polyline at constant speed over the terrain.
//
// Base frame: x forward, y left, z up, origin `base_height` above the terrain under the robot.
// At time t the robot is at arc length s = speed * t (clamped at the end of the path).
//   yaw   = heading of P(s + d) - P(s - d), d = heading_smoothing_distance (a chord of the path,
//           so corners are turned over 2 d metres instead of instantly)
//   pitch = atan2(h_rear - h_front, wheelbase)   (nose up on an uphill slope is negative pitch:
//           rotation about +y turns +x towards -z)
//   roll  = atan2(h_left - h_right, track_width) (left side up is positive roll)
// with h_* the terrain heights at the wheel contact points (±wheelbase/2 along the heading,
// ±track_width/2 across), plus vibration: each of roll/pitch/yaw gets
//   v(t) = A * sum_{k<3} w_k sin(2 pi f_k t + phi_k),  w = (0.6, 0.3, 0.1),
//   f_k = vibration_frequency * (1, 1.7, 2.9) jittered by a seeded ±10 %, phi_k seeded,
// a deterministic function of time (frame order does not matter).
// R_world_base = Rz(yaw) Ry(pitch) Rx(roll). The state is a pure function of t.
//
//   Robot robot(path, terrain, RobotOptions{}, /*seed=*/3);
//   BaseState s = robot.StateAt(2.5);   // s.pose: world <- base

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "vantage/common/options.h"
#include "vantage/experiments/sim/terrain.h"
#include "vantage/experiments/sim/trajectory.h"

namespace vantage::sim {

struct RobotOptions {
  double speed = 1.0;  // [m/s], the paper's runs (100 m in ~100 s)
  // Base origin above the terrain [m]: axle height of a small field robot.
  double base_height = 0.3;
  double wheelbase = 0.6;    // [m], front-rear contact distance (slope averaging length)
  double track_width = 0.5;  // [m], left-right contact distance
  // Corners are turned over 2 * this distance [m]; 0.5 m → a 90° corner at 1 m/s takes 1 s.
  double heading_smoothing_distance = 0.5;
  // Vibration RMS-ish amplitude [rad] per axis (0.3°: rigid chassis on grass) and base
  // frequency [Hz] (wheel/suspension band).
  double vibration_amplitude = 0.005;
  double vibration_frequency = 6.0;

  // The keys robot.* and the rules on the members no key sets; IsValid checks them.
  static const OptionSchema<RobotOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

struct BaseState {
  double time = 0.0;
  double arc_length = 0.0;
  bool finished = false;                                   // reached the end of the path
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world <- base
  double yaw = 0.0, pitch = 0.0, roll = 0.0;               // [rad]
};

class Robot {
 public:
  // `path` and `terrain` must outlive the Robot.
  Robot(const Polyline* path, const HeightField* terrain, const RobotOptions& options,
        std::uint64_t seed);

  BaseState StateAt(double time) const;
  double Duration() const { return path_->Length() / options_.speed; }
  const RobotOptions& options() const { return options_; }

 private:
  struct VibrationTerm {
    double weight, frequency, phase;
  };
  double Vibration(int axis, double t) const;

  const Polyline* path_;
  const HeightField* terrain_;
  RobotOptions options_;
  std::array<std::array<VibrationTerm, 3>, 3> vibration_{};  // [axis][term]
};

}  // namespace vantage::sim
