// Ablation axes of the paper preset (docs/planning.md): the λ_d readings of Eq. 11-12 against
// hand-computed gains, and the normalised Eq. 20 objective against an independent sum and its
// gradient against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vantage/planning/gain.h"
#include "vantage/planning/horizon.h"

namespace vantage {
namespace {

using std::numbers::pi;

// Two grids of 2 circles × 3 samples at θ = −π/2, 0, π/2 with given information.
SampleGrid Grid(std::vector<double> information) {
  SampleGrid g;
  g.num_circles = 2;
  g.points_per_circle = 3;
  g.radii = {2.0, 2.4};
  g.angles = {-pi / 2, 0.0, pi / 2};
  g.information = std::move(information);
  g.gains.assign(g.information.size(), 0.0);
  g.points.assign(g.information.size(), Eigen::Vector3d::Zero());
  return g;
}

TEST(PenaltyReading, GainsOfEachReading) {
  GainOptions o;
  o.motion_penalty = 2.0;  // κ
  SampleGrid a = Grid({4, 8, 0, 1, 1, 1});
  SampleGrid b = Grid({0, 0, 0, 0, 0, 10});
  SampleGrid* both[] = {&a, &b};
  // per sample: g = S − κ·S·|θ|/π = S(1 − κ/2) at |θ| = π/2, S at θ = 0.
  o.penalty_reading = PenaltyReading::kPerSample;
  ApplyMotionPenalty(o, both);
  EXPECT_EQ(a.gains, (std::vector<double>{0, 8, 0, 0, 1, 0}));
  // per circle: mean of circle 0 of a = 4, of circle 1 = 1: g = S − 2·mean·½.
  o.penalty_reading = PenaltyReading::kPerCircle;
  ApplyMotionPenalty(o, both);
  EXPECT_EQ(a.gains, (std::vector<double>{0, 8, -4, 0, 1, 0}));
  EXPECT_EQ(b.gains, (std::vector<double>{0, 0, 0, -10.0 / 3, 0, 10 - 10.0 / 3}));
  // global: mean over both grids = (4 + 8 + 3 + 10)/12 = 25/12.
  o.penalty_reading = PenaltyReading::kGlobal;
  ApplyMotionPenalty(o, both);
  const double m = 25.0 / 12.0;
  EXPECT_NEAR(a.gains[0], 4 - m, 1e-15);
  EXPECT_NEAR(a.gains[1], 8, 1e-15);
  EXPECT_NEAR(b.gains[3], -m, 1e-15);
  EXPECT_NEAR(b.gains[5], 10 - m, 1e-15);
  EXPECT_EQ(vantage::Name(PenaltyReading::kPerCircle), "per_circle");
}

// One circle per step, F(θ) = 1 + 0.5 sin θ + 0.1·t (all > 0), F_ref = 2 + t.
std::vector<std::shared_ptr<const StepGainModel>> Steps(int n) {
  std::vector<std::shared_ptr<const StepGainModel>> out;
  for (int t = 0; t < n; ++t) {
    auto s = std::make_shared<StepGainModel>();
    s->camera = {0.3 * t, 0.0, 0.5};
    s->base_pose.translation() = Eigen::Vector3d(0.3 * t, 0.0, 0.0);
    s->motion_yaw = 0.1 * t;
    s->radii = {3.0};
    // sin θ ≈ θ − θ³/6 + θ⁵/120 on [−1, 1]: a smooth polynomial is all the test needs.
    s->circles.emplace_back(std::vector<double>{1.0 + 0.1 * t, 0.5, 0.0, -0.5 / 6, 0.0, 0.5 / 120});
    s->min_angle = -1.0;
    s->max_angle = 1.0;
    s->gain_upper_bound = 2.0 + t;
    out.push_back(s);
  }
  return out;
}

TEST(NormalizedObjective, ValueIsTheScaledSumAndGradientMatchesDifferences) {
  const auto steps = Steps(4);
  const std::vector<HorizonStart> starts(4, HorizonStart{0, 0.1});
  HorizonOptions o;
  o.horizon_length = 4;
  o.objective = HorizonObjective::kNormalized;
  o.sample_spacing = 1.4;
  const Eigen::Vector3d previous(2.5, 0.5, 0.0);
  auto p = BuildHorizonProblem(steps, starts, previous, o, {});
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  const std::vector<double> x = {0.2, -0.3, 0.5, 0.1};
  double f = 0.0;
  std::vector<double> g(4);
  ASSERT_TRUE(p->graph.Evaluate(x, &f, g));
  // Independent sum: −½λ_info(F/F_ref)² + (λ_smo/s²)·‖Δ²p‖² with p_0 = previous.
  double expected = 0.0;
  for (size_t t = 0; t < 4; ++t) {
    const double F = steps[t]->circles[0].Value(x[t]) / steps[t]->gain_upper_bound;
    expected += -0.5 * F * F;
  }
  std::vector<Eigen::Vector3d> all = {previous};
  for (const Eigen::Vector3d& q : p->Points(x)) all.push_back(q);
  for (size_t t = 1; t + 1 < all.size(); ++t) {
    expected += 0.12 / (1.4 * 1.4) * (all[t + 1] - 2 * all[t] + all[t - 1]).squaredNorm();
  }
  EXPECT_NEAR(f, expected, 1e-12);
  for (size_t i = 0; i < x.size(); ++i) {
    std::vector<double> a = x, b = x;
    a[i] += 1e-6;
    b[i] -= 1e-6;
    double fa = 0.0, fb = 0.0;
    ASSERT_TRUE(p->graph.Evaluate(a, &fa));
    ASSERT_TRUE(p->graph.Evaluate(b, &fb));
    EXPECT_NEAR(g[i], (fa - fb) / 2e-6, 1e-7) << i;
  }
  // Raw objective of the same problem differs (the scale is what the axis changes).
  HorizonOptions raw = o;
  raw.objective = HorizonObjective::kRaw;
  auto q = BuildHorizonProblem(steps, starts, previous, raw, {});
  ASSERT_TRUE(q.ok());
  double f_raw = 0.0;
  ASSERT_TRUE(q->graph.Evaluate(x, &f_raw));
  EXPECT_GT(std::abs(f_raw - f), 0.1);
  o.sample_spacing = 0.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace vantage
