// IGLOV as released (vantage/planning/iglov_release.h): each step against hand-computed values
// from the release's formulas, the off-by-one on a 3-step hand case, the information step
// against a finite-difference gradient, and the forward-only sampling on a two-region map.
#include "vantage/planning/iglov_release.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_solver.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/planners.h"

namespace vantage {
namespace {

using std::numbers::pi;

TEST(IglovRelease, SamplesAForwardRectangle) {
  const ReleaseOptions o;
  const Eigen::Vector3d camera(1.0, -2.0, 0.5);
  const double yaw = 0.7;
  const Eigen::Vector3d d(std::cos(yaw), std::sin(yaw), 0.0), n(-std::sin(yaw), std::cos(yaw), 0);
  const std::vector<Eigen::Vector3d> p = ReleaseSamplePoints(o, camera, yaw);
  ASSERT_EQ(p.size(), 10u * 21u);
  double max_bearing = 0.0;
  for (int l = 0; l < 10; ++l) {
    for (int s = 0; s < 21; ++s) {
      const Eigen::Vector3d q = p[static_cast<size_t>(l * 21 + s)] - camera;
      EXPECT_NEAR(q.dot(d), 1.8 + 0.4 * l, 1e-12);
      EXPECT_NEAR(q.dot(n), 0.4 * (s - 10), 1e-12);
      EXPECT_NEAR(q.z(), 0.0, 1e-12);
      max_bearing = std::max(max_bearing, std::abs(std::atan2(q.dot(n), q.dot(d))));
    }
  }
  // The widest bearing: the outermost point of the nearest line, atan(4 / 1.8).
  EXPECT_NEAR(max_bearing, std::atan(4.0 / 1.8), 1e-12);
  EXPECT_LT(max_bearing, 1.15);
}

TEST(IglovRelease, LineGainsBestSampleAndScaling) {
  const ReleaseOptions o;
  std::vector<double> sums(21, 0.0);
  sums[10] = 10.0;  // i = 0
  sums[13] = 20.0;  // i = 3
  sums[0] = 50.0;   // i = −10: factor 1 − 10/10 = 0
  sums[15] = 3.0;   // i = 5: S ≤ 3 → 0
  sums[16] = 3.5;   // i = 6: 3.5·0.4 = 1.4
  const std::vector<double> g = ReleaseLineGains(o, sums);
  EXPECT_DOUBLE_EQ(g[10], 10.0);
  EXPECT_DOUBLE_EQ(g[13], 20.0 * 0.7);
  EXPECT_DOUBLE_EQ(g[0], 0.0);
  EXPECT_DOUBLE_EQ(g[15], 0.0);
  EXPECT_NEAR(g[16], 1.4, 1e-15);
  // Best: −g·(1 − 0.06|i|): i = 0 → −10; i = 3 → −14·0.82 = −11.48.
  double score = 0.0;
  EXPECT_EQ(ReleaseBestSample(o, g, &score), 13);
  EXPECT_NEAR(score, -14.0 * 0.82, 1e-12);
  // Ties keep the last sample (the release's <=).
  std::vector<double> tie(21, 0.0);
  tie[8] = tie[12] = 5.0;
  EXPECT_EQ(ReleaseBestSample(o, tie, &score), 12);
  // Scaled to sum to 100.
  const std::vector<double> scaled = ReleaseScaleLine(o, g);
  double sum = 0.0;
  for (double v : scaled) sum += v;
  EXPECT_NEAR(sum, 100.0, 1e-12);
  EXPECT_NEAR(scaled[10], 10.0 / (10.0 + 14.0 + 1.4) * 100.0, 1e-12);
  // All zero: unchanged.
  const std::vector<double> zeros(21, 0.0);
  EXPECT_EQ(ReleaseScaleLine(o, zeros), zeros);
}

TEST(IglovRelease, StepLinesAreWindowedMinima) {
  const ReleaseOptions o;  // 5 steps, window 5, 10 lines
  const std::vector<double> scores = {-1, -5, -2, -2, -3, -9, -1, -1, -1, -4};
  // Windows [t, t+5): t=0: −9 at 5 (not in [0,5)): −5 at 1; t=1: [1,6) → 5; t=2..4 → 5.
  EXPECT_EQ(ReleaseStepLines(o, scores), (std::vector<int>{1, 5, 5, 5, 5}));
  const std::vector<double> ties = {-2, -2, -2, -2, -2, -2, -2, -2, -2, -2};
  EXPECT_EQ(ReleaseStepLines(o, ties), (std::vector<int>{0, 1, 2, 3, 4}));  // first on ties
}

// 3 steps, linear line gains f_l(i) = a_l·i (f′ = a_l), no smoothness, one iteration:
// position k moves by w_info·lateral_step·a along n.
TEST(IglovRelease, OffByOneShiftsTheGradientsByOnePosition) {
  ReleaseOptions o;
  o.num_lines = 3;
  o.predict_steps = 3;
  o.step_window = 1;
  o.w_smooth = 0.0;
  o.iterations = 1;
  const std::vector<Polynomial1d> lines = {Polynomial1d({0.0, 1.0}), Polynomial1d({0.0, 2.0}),
                                           Polynomial1d({0.0, 3.0})};
  const std::vector<int> step_lines = {2, 0, 1};
  const Eigen::Vector3d n = Eigen::Vector3d::UnitY();
  const double u = 0.4 * 0.4;  // w_info·lateral_step
  for (bool off_by_one : {true, false}) {
    SCOPED_TRACE(off_by_one ? "release" : "release_fixed");
    o.off_by_one = off_by_one;
    std::vector<Eigen::Vector3d> seq(4, Eigen::Vector3d::Zero());
    std::vector<double> index(3, 0.0);
    ReleaseRefine(o, lines, step_lines, n, &seq, &index);
    // Expected lateral moves of positions 0..3 (0 = the previous, fixed point).
    const std::vector<double> expected = off_by_one ? std::vector<double>{3 * u, 1 * u, 2 * u, 0.0}
                                                    : std::vector<double>{0.0, 3 * u, 1 * u, 2 * u};
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(seq[k].y(), expected[k], 1e-15) << "position " << k;
      EXPECT_EQ(seq[k].x(), 0.0);
    }
    // Every step's line index moved by w_info·f′ once.
    EXPECT_NEAR(index[0], 0.4 * 1, 1e-15);
    EXPECT_NEAR(index[1], 0.4 * 2, 1e-15);
    EXPECT_NEAR(index[2], 0.4 * 3, 1e-15);
  }
}

TEST(IglovRelease, SmoothnessIsTheEq25GaussSeidelStep) {
  ReleaseOptions o;
  o.num_lines = 3;
  o.predict_steps = 3;
  o.step_window = 1;
  o.w_info = 0.0;
  o.iterations = 1;
  const std::vector<Polynomial1d> lines(3, Polynomial1d({0.0}));
  std::vector<Eigen::Vector3d> seq = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::vector<double> index(3, 0.0);
  ReleaseRefine(o, lines, std::vector<int>{0, 1, 2}, Eigen::Vector3d::UnitY(), &seq, &index);
  // p1 += 0.24·(0 − 2 + 0) = 0.52; then p2 += 0.24·(0.52 − 0 + 0) (uses the updated p1);
  // the end points do not move.
  EXPECT_NEAR(seq[1].x(), 0.52, 1e-15);
  EXPECT_NEAR(seq[2].x(), 0.24 * 0.52, 1e-15);
  EXPECT_EQ(seq[0].x(), 0.0);
  EXPECT_EQ(seq[3].x(), 0.0);
}

TEST(IglovRelease, InformationStepIsTheFiniteDifferenceGradient) {
  // A degree-6 line polynomial; the move of one position over one iteration equals
  // w_info·lateral_step·f′(c) with f′ from central differences of f, and the index follows
  // the clamped value (|c| > 20 is read at ±20).
  ReleaseOptions o;
  o.num_lines = 1;
  o.predict_steps = 1;
  o.step_window = 1;
  o.w_smooth = 0.0;
  o.iterations = 1;
  o.off_by_one = false;
  const Polynomial1d f({1.0, 0.3, -0.2, 0.05, 0.01, -0.002, 1e-4});
  for (double c0 : {-3.0, 0.5, 7.0, 25.0}) {
    const double c = std::clamp(c0, -20.0, 20.0);
    const double h = 1e-5;
    const double fd = (f.Value(c + h) - f.Value(c - h)) / (2 * h);
    std::vector<Eigen::Vector3d> seq(2, Eigen::Vector3d::Zero());
    std::vector<double> index = {c0};
    ReleaseRefine(o, std::vector<Polynomial1d>{f}, std::vector<int>{0}, Eigen::Vector3d::UnitY(),
                  &seq, &index);
    EXPECT_NEAR(seq[1].y(), 0.16 * fd, 1e-6 * (1 + std::abs(fd))) << c0;
    EXPECT_NEAR(index[0], c0 + 0.4 * fd, 1e-6 * (1 + std::abs(fd))) << c0;
  }
}

// Ground of one point per voxel on [-half, half]², plus `extra` points per voxel where x is in
// [x0, x1] (whole width).
InformationMap TwoRegionMap() {
  auto map = InformationMap::Create({});
  EXPECT_TRUE(map.ok());
  PointId id = 0;
  constexpr double kVoxel = 0.4, kHalf = 14.0;
  const int n = static_cast<int>(std::round(kHalf / kVoxel));
  for (int i = -n; i < n; ++i) {
    for (int j = -n; j < n; ++j) {
      const double x = (i + 0.5) * kVoxel, y = (j + 0.5) * kVoxel;
      EXPECT_TRUE(map->Insert(id++, {x, y, 0.1}).ok());
      // Behind the robot (x < −1.5): rich (40 extra points per voxel); ahead: mapped only in
      // the strip y ∈ [1, 3], 6 extra points per voxel (a robot that has not looked ahead yet).
      if (x > 1.5 && !(y > 1.0 && y < 3.0)) continue;
      const int extra = x < -1.5 ? 40 : (x > 1.5 ? 6 : 0);
      for (int k = 0; k < extra; ++k) {
        EXPECT_TRUE(map->Insert(id++, {x + 0.01 * k, y - 0.01 * k, 0.1 + 0.02 * k}).ok());
      }
    }
  }
  return std::move(*map);
}

PlanningInput AtX(const InformationMap* map, double x) {
  PlanningInput in;
  in.map = map;
  in.base_pose.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  for (int t = 1; t <= 6; ++t) in.future_base_positions.emplace_back(x + 0.3 * t, 0.0, 0.0);
  in.base_velocity = {1.0, 0.0, 0.0};
  return in;
}

TEST(IglovRelease, ReleaseNeverLooksBehindOnATwoRegionMap) {
  const InformationMap map = TwoRegionMap();
  // The paper's sampling covers ±π and looks back at the rich region: the map does tempt.
  IglovOptions paper;
  auto p = CreateIglovPlanner(paper, std::make_unique<testing::ProjectedGradientSolver>());
  ASSERT_TRUE(p.ok());
  const PlanResult rp = (*p)->Plan(AtX(&map, 0.0));
  EXPECT_GT(std::abs(rp.yaw), pi / 2) << "paper: " << rp.message;

  for (IglovPreset preset : {IglovPreset::kRelease, IglovPreset::kReleaseFixed}) {
    SCOPED_TRACE(vantage::Name(preset));
    IglovOptions o;
    o.preset = preset;
    auto planner = CreateIglovPlanner(o, std::make_unique<testing::ProjectedGradientSolver>());
    ASSERT_TRUE(planner.ok()) << planner.status().ToString();
    int refined = 0;
    for (int cycle = 0; cycle < 6; ++cycle) {  // refinement starts at the third cycle
      const PlanningInput in = AtX(&map, 0.2 * cycle);
      const Eigen::Vector3d camera = in.base_pose.translation() + Eigen::Vector3d(0, 0, 0.5);
      for (const Eigen::Vector3d& s : ReleaseSamplePoints(o.release, camera, 0.0)) {
        ASSERT_GE(s.x() - camera.x(), 1.8 - 1e-12);
      }
      const PlanResult r = (*planner)->Plan(in);
      EXPECT_TRUE(r.status == PlanStatus::kOk || r.status == PlanStatus::kFallbackMotionDirection)
          << vantage::Name(r.status) << ": " << r.message;
      refined += cycle >= o.release.warmup_cycles && r.status == PlanStatus::kOk ? 1 : 0;
      EXPECT_GT(r.landing_point.x() - camera.x(), 1.0) << "cycle " << cycle << ": " << r.message;
      EXPECT_LT(std::abs(r.yaw), 1.2) << "cycle " << cycle;
    }
    EXPECT_GE(refined, 1) << "the refinement must have run on gains above the threshold";
  }
}

TEST(IglovRelease, ColumnInformationIsTheSumOverFiveStackedVoxels) {
  // Points in a vertical stack of voxels at (x, y) = (2.2, −0.6), z cells 0.2 + 0.4·k.
  auto created = InformationMap::Create({});
  ASSERT_TRUE(created.ok());
  InformationMap& map = *created;
  PointId id = 0;
  for (int k = -5; k <= 5; ++k) {
    for (int m = 0; m <= (k + 5) % 3; ++m) {
      ASSERT_TRUE(map.Insert(id++, {2.2 + 0.01 * m, -0.6, 0.2 + 0.4 * k + 0.01 * m}).ok());
    }
  }
  const Eigen::Vector3d camera(0.0, 0.0, 0.5);
  const LocalInformation local = LocalInformation::OnDemand(map, camera, 8.0);
  // Point inside the cell centred at z = 0.6 (k = 1): the column is k = 2, 1, 0, −1, −2.
  const Eigen::Vector3d p(2.25, -0.55, 0.7);
  double expected = 0.0;
  for (int k = -2; k <= 2; ++k) {
    map.ForEachVoxelWithin({2.2, -0.6, 0.2 + 0.4 * k}, 0.05,
                           [&](const VoxelView& v) { expected += map.Weighted(camera, v.key); });
  }
  ASSERT_GT(expected, 0.0);
  EXPECT_NEAR(local.ColumnInformation(camera, p, 1, 3), expected, 1e-12 * expected);
  // One cell over: nothing there.
  EXPECT_EQ(local.ColumnInformation(camera, p + Eigen::Vector3d(0.4, 0, 0), 1, 3), 0.0);
  // Outside the local box: 0.
  EXPECT_EQ(local.ColumnInformation(camera, {50.0, 0.0, 0.0}, 1, 3), 0.0);
}

TEST(IglovRelease, OptionsAreValidated) {
  ReleaseOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.predict_steps = 7;  // 7 + 5 − 1 > 10 lines
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("predict_steps"), std::string::npos);
  IglovOptions bad;
  bad.preset = IglovPreset::kRelease;
  bad.release.degree = 30;
  EXPECT_FALSE(CreateIglovPlanner(bad, std::make_unique<testing::ProjectedGradientSolver>()).ok());
}

}  // namespace
}  // namespace vantage
