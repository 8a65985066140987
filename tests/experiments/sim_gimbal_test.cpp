#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "vantage/experiments/sim/gimbal.h"

namespace vantage::sim {
namespace {

constexpr double kDt = 0.01;

struct Trace {
  std::vector<double> angle, rate;
};

// Runs `seconds` of control with a level, static base.
Trace RunYaw(Gimbal& g, double seconds) {
  Trace t;
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  for (int i = 0; i < static_cast<int>(std::round(seconds / kDt)); ++i) {
    g.Step(kDt, base);
    t.angle.push_back(g.state().yaw);
    t.rate.push_back(g.state().yaw_rate);
  }
  return t;
}

TEST(SimGimbal, StepRespectsRateAndAccelerationAndConvergesWithinTheClosedFormBound) {
  GimbalOptions o;
  Gimbal g(o);
  const double step = 1.5;  // rad
  g.Command(step, 0.0);
  const Trace t = RunYaw(g, 3.0);
  const double v = o.yaw.max_rate, a = o.yaw.max_accel;
  double previous_rate = 0.0, max_angle = 0.0;
  for (std::size_t i = 0; i < t.rate.size(); ++i) {
    EXPECT_LE(std::abs(t.rate[i]), v + 1e-12);
    EXPECT_LE(std::abs(t.rate[i] - previous_rate), a * kDt + 1e-12);
    previous_rate = t.rate[i];
    max_angle = std::max(max_angle, t.angle[i]);
  }
  EXPECT_LE(max_angle, step + 1e-3);  // (almost) no overshoot: the sqrt braking cap
  // Bound: the time-optimal trapezoid (step >= v^2 / a) plus the exponential tail of the P
  // law from where it takes over (e = 2 a / kp^2) down to the tolerance, plus 3 ticks.
  ASSERT_GE(step, v * v / a);
  const double tol = 1e-3;
  const double t_trapezoid = step / v + v / a;
  const double t_tail = std::log(2.0 * a / (o.kp * o.kp) / tol) / o.kp;
  int first_inside = -1;
  for (std::size_t i = 0; i < t.angle.size(); ++i) {
    if (std::abs(t.angle[i] - step) < tol) {
      first_inside = static_cast<int>(i);
      break;
    }
  }
  ASSERT_GE(first_inside, 0);
  const double t_settle = (first_inside + 1) * kDt;
  EXPECT_LE(t_settle, t_trapezoid + t_tail + 3 * kDt);
  EXPECT_GE(t_settle, t_trapezoid - 3 * kDt);  // cannot beat the time-optimal profile
  // It stays there.
  for (std::size_t i = first_inside; i < t.angle.size(); ++i)
    EXPECT_LT(std::abs(t.angle[i] - step), tol);
}

TEST(SimGimbal, AngleLimitsHoldForCommandsBeyondThem) {
  GimbalOptions o;
  o.yaw.min_angle = -1.0;
  o.yaw.max_angle = 1.0;
  Gimbal g(o);
  g.Command(5.0, 3.0);
  EXPECT_DOUBLE_EQ(g.commanded_yaw(), 1.0);
  EXPECT_DOUBLE_EQ(g.commanded_pitch(), o.pitch.max_angle);
  const Trace t = RunYaw(g, 3.0);
  for (double angle : t.angle) EXPECT_LE(angle, 1.0);
  EXPECT_NEAR(t.angle.back(), 1.0, 1e-6);
  EXPECT_LE(g.state().pitch, o.pitch.max_angle);
  EXPECT_NEAR(g.state().pitch, o.pitch.max_angle, 1e-6);
}

TEST(SimGimbal, CameraPoseConventions) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // Zero joints: optical z = base x, optical x = -base y (right), optical y = -base z (down).
  Eigen::Isometry3d T = Gimbal::CameraPose(I, I, 0.0, 0.0);
  EXPECT_NEAR((T.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear().col(0) + Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear().col(1) + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Positive pitch looks down; positive yaw looks left.
  T = Gimbal::CameraPose(I, I, 0.0, 0.3);
  EXPECT_NEAR(T.linear().col(2).z(), -std::sin(0.3), 1e-12);
  T = Gimbal::CameraPose(I, I, 0.4, 0.0);
  EXPECT_NEAR(T.linear().col(2).y(), std::sin(0.4), 1e-12);
  // Mount translation.
  Eigen::Isometry3d mount = I;
  mount.translation() = Eigen::Vector3d(0.1, 0, 0.4);
  EXPECT_NEAR((Gimbal::CameraPose(I, mount, 1.0, 0.5).translation() - mount.translation()).norm(),
              0, 1e-12);
}

TEST(SimGimbal, StabilisedJointPitchIsExactOnATiltedBase) {
  GimbalOptions o;
  Gimbal g(o);
  for (double base_pitch : {-0.2, -0.05, 0.0, 0.1, 0.25}) {
    for (double base_roll : {-0.1, 0.0, 0.15}) {
      for (double yaw : {-1.0, 0.0, 0.7}) {
        Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
        base.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(base_pitch, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(base_roll, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
        const double depression = 0.25;
        const double joint = g.StabilizedJointPitch(yaw, depression, base);
        const Eigen::Vector3d axis =
            Gimbal::CameraPose(base, g.MountPose(), yaw, joint).linear().col(2);
        EXPECT_NEAR(std::asin(-axis.z()), depression, 1e-9)
            << base_pitch << " " << base_roll << " " << yaw;
      }
    }
  }
}

// Base pitching +-5° at 1 Hz; the camera's world depression with and without stabilisation.
double WorldPitchSwing(bool stabilize) {
  GimbalOptions o;
  o.stabilize_pitch = stabilize;
  const double depression = 0.2;
  Gimbal g(o, GimbalState{0.0, depression, 0.0, 0.0});
  g.Command(0.0, depression);
  const double amplitude = 5.0 * std::numbers::pi / 180.0;
  double max_dev = 0.0;
  for (int i = 0; i < 600; ++i) {
    const double t = (i + 1) * kDt;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    const double pitch_now = amplitude * std::sin(2 * std::numbers::pi * t);
    base.linear() = Eigen::AngleAxisd(pitch_now, Eigen::Vector3d::UnitY()).toRotationMatrix();
    // Controller sees the attitude at the start of the period.
    Eigen::Isometry3d base_before = Eigen::Isometry3d::Identity();
    base_before.linear() = Eigen::AngleAxisd(amplitude * std::sin(2 * std::numbers::pi * i * kDt),
                                             Eigen::Vector3d::UnitY())
                               .toRotationMatrix();
    g.Step(kDt, base_before);
    if (t < 1.0) continue;  // settle
    const Eigen::Vector3d axis = g.CameraPose(base).linear().col(2);
    max_dev = std::max(max_dev, std::abs(std::asin(-axis.z()) - depression));
  }
  return max_dev;
}

TEST(SimGimbal, PitchStabilisationKeepsTheWorldPitchNearConstant) {
  const double amplitude = 5.0 * std::numbers::pi / 180.0;
  const double off = WorldPitchSwing(false);
  const double on = WorldPitchSwing(true);
  EXPECT_NEAR(off, amplitude, 0.05 * amplitude);  // a body-fixed pitch swings with the base
  // One control period of lag at the peak base rate (2 pi f A) bounds the residual.
  EXPECT_LT(on, 2.0 * 2 * std::numbers::pi * amplitude * kDt);
}

TEST(SimGimbal, InvalidOptions) {
  GimbalOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.kp = 500.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "GimbalOptions::kp must be in (0, control_rate)");
  o = GimbalOptions{};
  o.pitch.max_rate = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "GimbalOptions::pitch: max_rate must be finite and > 0 (gimbal.max_rate sets "
                   "both axes)");
  o = GimbalOptions{};
  o.yaw.min_angle = -4.0;  // a range of 4 + π > 2π
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "GimbalOptions::yaw: angle range must not exceed 2 pi");
}

}  // namespace
}  // namespace vantage::sim
