#include "vantage/planning/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace vantage {
namespace {

using std::numbers::pi;

TEST(SamplingOptions, TableOneDefaults) {
  SamplingOptions s;
  std::string error;
  ASSERT_TRUE(s.IsValid(&error)) << error;
  EXPECT_EQ(s.num_circles(), 11);
  EXPECT_EQ(s.points_per_circle(), 19);
  EXPECT_DOUBLE_EQ(s.Radius(0), 2.0);
  EXPECT_NEAR(s.Radius(10), 6.0, 1e-12);
  EXPECT_NEAR(s.Angle(0), -pi, 1e-12);
  EXPECT_DOUBLE_EQ(s.Angle(9), 0.0);
  EXPECT_NEAR(s.Angle(18), pi, 1e-12);
  EXPECT_NEAR(s.Angle(10) - s.Angle(9), 20.0 * pi / 180.0, 1e-15);
}

TEST(SamplingOptions, SectorHalfAngleDropsTheSamplesOutsideIt) {
  SamplingOptions s;  // Δθ = 20°, N_SP = 18
  EXPECT_EQ(s.points_per_circle(), 19);
  EXPECT_NEAR(s.max_angle(), pi, 1e-12);
  s.sector_half_angle = pi / 3;  // ±60°: 7 samples
  std::string error;
  ASSERT_TRUE(s.IsValid(&error)) << error;
  EXPECT_EQ(s.points_per_circle(), 7);
  EXPECT_NEAR(s.max_angle(), pi / 3, 1e-12);
  EXPECT_NEAR(s.Angle(0), -pi / 3, 1e-12);
  EXPECT_NEAR(s.Angle(3), 0.0, 1e-15);
  s.sector_half_angle = pi / 2;  // ±90°: ⌊4.5⌋ = 4 steps, ±80°
  EXPECT_EQ(s.points_per_circle(), 9);
  EXPECT_NEAR(s.max_angle(), 80.0 * pi / 180.0, 1e-12);
  s.sector_half_angle = 0.1;  // < Δθ
  EXPECT_FALSE(s.IsValid(&error));
  // The keys and values as a config writes them (degrees), from the schema's requirement.
  EXPECT_NE(error.find("'sampling.theta_max_deg' = 5.72957795"), std::string::npos) << error;
  EXPECT_NE(error.find("'sampling.delta_theta_deg' = 20"), std::string::npos) << error;
  EXPECT_NE(error.find("θ_max must be >= Δθ"), std::string::npos) << error;
}

TEST(SamplingOptions, RejectsBadValues) {
  std::string error;
  SamplingOptions s;
  s.num_samples = 7;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("key 'sampling.n_sp' = 7: N_SP must be even"), std::string::npos) << error;
  s = {};
  s.angle_step = 0.5;  // 9 * 0.5 > pi
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("N_SP/2 · Δθ must be <= 180°"), std::string::npos) << error;
  s = {};
  s.min_radius = -1.0;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_EQ(error, "key 'sampling.p_min' = -1 is out of range (0, inf]");
  s = {};
  s.radius_step = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_EQ(error, "key 'sampling.delta_d' = nan must be finite");
  s = {};
  s.sector_half_angle = std::numbers::pi;  // 180° exactly, up to the degree conversion
  EXPECT_TRUE(s.IsValid(&error)) << error;
}

// Eq. 10: the sample lies at distance r_i from the camera, at angle θ from the motion direction.
TEST(SampleOffset, RadiusAndAngleRelativeToMotion) {
  SamplingOptions s;
  for (double motion_yaw : {0.0, 0.7, -2.5, 3.1}) {
    const Eigen::Vector2d dir(std::cos(motion_yaw), std::sin(motion_yaw));
    for (int i = 0; i < s.num_circles(); ++i) {
      for (int j = 0; j < s.points_per_circle(); ++j) {
        const Eigen::Vector2d o = SampleOffset(s.Radius(i), s.Angle(j), motion_yaw);
        EXPECT_NEAR(o.norm(), s.Radius(i), 1e-12);
        // Signed angle from the motion direction (CCW positive).
        const double cross = dir.x() * o.y() - dir.y() * o.x();
        const double angle = std::atan2(cross, dir.dot(o));
        EXPECT_NEAR(std::abs(WrapAngle(angle - s.Angle(j))), 0.0, 1e-9)
            << "i=" << i << " j=" << j << " yaw=" << motion_yaw;
      }
    }
  }
  // θ = +90° is to the left of a robot driving along +x.
  const Eigen::Vector2d left = SampleOffset(2.0, pi / 2, 0.0);
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), 2.0, 1e-12);
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * pi), pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-pi), pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5 - 4 * pi), 0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-0.5), -0.5, 1e-15);
}

}  // namespace
}  // namespace vantage
