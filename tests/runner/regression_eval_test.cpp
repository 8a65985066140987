// regression-eval (Fig. 8): the evaluation on a hand-built map with a known gain curve, the
// CSV layout, config errors, and the closed-loop driver on a short run.
#include "vantage/experiments/regression_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "vantage/experiments/experiment.h"

namespace vantage {
namespace {

// Flat ground covered uniformly with points (4 per 0.1 m voxel) out to `disk_radius` around
// the origin: the information sum S(θ) along a circle around a camera above the origin is the
// same in every direction (up to the voxel lattice; a wide neighbourhood d_n keeps that wobble
// small), so the gain is the tent g(θ) = S·(1 − |θ|/π) of Eq. 12 with κ = 1: argmax θ ≈ 0,
// g(±π/2) ≈ g(0)/2.
constexpr double kResolution = 0.1;
constexpr double kNeighbourhood = 1.5;

InformationMap UniformDiskMap(double disk_radius) {
  InformationMapOptions options;
  options.resolution = kResolution;
  StatusOr<InformationMap> map = InformationMap::Create(options);
  EXPECT_TRUE(map.ok());
  constexpr double kSpacing = 0.05;
  PointId id = 0;
  const int n = static_cast<int>(disk_radius / kSpacing);
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector3d p(i * kSpacing + 0.025, j * kSpacing + 0.025, 0.05);
      if (p.head<2>().norm() > disk_radius) continue;
      EXPECT_TRUE(map->Insert(id++, p).ok());
    }
  }
  return std::move(*map);
}

RegressionEvalOptions DefaultOptions() {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  EXPECT_TRUE(c.ok());
  StatusOr<RegressionEvalOptions> o = ReadRegressionEvalOptions(*c);
  EXPECT_TRUE(o.ok()) << o.status().ToString();
  return *o;
}

RegressionEvalOptions WideNeighbourhood() {
  RegressionEvalOptions o = DefaultOptions();
  o.gain.neighborhood_radius = kNeighbourhood;
  o.gain.surface_search_radius = kResolution;
  return o;
}

RegressionLocation Origin() {
  RegressionLocation loc;
  loc.name = "E1";
  loc.distance = 10.0;
  loc.camera = Eigen::Vector3d(0.0, 0.0, 1.0);
  loc.motion_yaw = 0.4;
  loc.ground_height = 0.0;
  return loc;
}

// Independent Eq. 12 on the dense grid: direct map queries (no LocalInformation), the landing
// point on the voxel layer's centre height.
double BruteForceArgmax(const InformationMap& map, const RegressionLocation& loc, double radius,
                        double half_range, double step) {
  double best = -1.0, best_theta = 0.0;
  const int k = static_cast<int>(std::floor(std::numbers::pi / step + 1e-9));
  for (int j = -k; j <= k; ++j) {
    const double theta = j * step;
    if (std::abs(theta) > half_range + 1e-9) continue;
    const Eigen::Vector3d p(loc.camera.x() + radius * std::cos(loc.motion_yaw + theta),
                            loc.camera.y() + radius * std::sin(loc.motion_yaw + theta), 0.05);
    double s = 0.0;
    map.ForEachVoxelWithin(p, kNeighbourhood,
                           [&](const VoxelView& v) { s += map.Weighted(loc.camera, v); });
    const double g = s * (1.0 - std::abs(theta) / std::numbers::pi);
    if (g > best) {
      best = g;
      best_theta = theta;
    }
  }
  return best_theta;
}

TEST(RegressionEval, DefaultsAreTheIssueGrid) {
  const RegressionEvalOptions o = DefaultOptions();
  EXPECT_EQ(o.distances, (std::vector<double>{10, 30, 50, 70, 90}));
  EXPECT_EQ(o.degrees, (std::vector<int>{2, 4, 6, 8}));
  EXPECT_EQ(o.intervals_deg, (std::vector<double>{11.46, 20, 30}));
  EXPECT_FALSE(o.all_circles);
  EXPECT_DOUBLE_EQ(o.dense_step, 0.01);
}

TEST(RegressionEval, TentGainHasItsArgmaxAtZeroAndHighDegreesFindIt) {
  const InformationMap map = UniformDiskMap(7.0);
  const RegressionEvalOptions o = WideNeighbourhood();
  std::vector<RegressionRow> rows;
  std::vector<RegressionCurveRow> curves;
  ASSERT_TRUE(EvaluateRegressionAt(map, Origin(), o, &rows, &curves).ok());
  ASSERT_EQ(rows.size(), o.degrees.size() * o.intervals_deg.size());
  const double middle_radius = o.sampling.Radius(o.sampling.num_anchor_points / 2);
  for (const RegressionRow& r : rows) {
    EXPECT_EQ(r.location, "E1");
    EXPECT_DOUBLE_EQ(r.circle_radius, middle_radius);
    // θ_best is the dense argmax of Eq. 12 (checked by direct map queries), near the tent's 0.
    const double step = r.interval_deg * std::numbers::pi / 180.0;
    const double half = std::floor(std::numbers::pi / step + 1e-9) * step;
    EXPECT_NEAR(r.theta_best, BruteForceArgmax(map, Origin(), middle_radius, half, o.dense_step),
                1e-9);
    EXPECT_LE(std::abs(r.theta_best), 0.1) << "degree " << r.degree;
    EXPECT_GE(r.gain_max_err_dense, r.gain_rmse_dense);
    EXPECT_DOUBLE_EQ(r.theta_err, std::abs(WrapAngle(r.theta_best - r.theta_poly)));
    if (r.degree >= 6) {
      EXPECT_LE(r.theta_err, 0.15) << "degree " << r.degree << " Δθ " << r.interval_deg;
    }
  }
  // A higher degree fits the tent better over the dense grid (same interval).
  auto rmse = [&](int degree, double interval) {
    for (const RegressionRow& r : rows) {
      if (r.degree == degree && r.interval_deg == interval) return r.gain_rmse_dense;
    }
    return -1.0;
  };
  EXPECT_LT(rmse(8, 11.46), rmse(2, 11.46));
  // The dense curve is the tent, normalised: g(θ) ≈ 1 − |θ|/π.
  int checked = 0;
  for (const RegressionCurveRow& c : curves) {
    if (c.degree != 6 || c.interval_deg != 20) continue;
    EXPECT_NEAR(c.gain_dense, 1.0 - std::abs(c.theta) / std::numbers::pi, 0.05)
        << "θ = " << c.theta;
    ++checked;
  }
  EXPECT_GT(checked, 600);
}

TEST(RegressionEval, AllCirclesGiveOneRowPerCircle) {
  const InformationMap map = UniformDiskMap(7.0);
  RegressionEvalOptions o = WideNeighbourhood();
  o.all_circles = true;
  o.degrees = {6};
  o.intervals_deg = {20};
  std::vector<RegressionRow> rows;
  ASSERT_TRUE(EvaluateRegressionAt(map, Origin(), o, &rows, nullptr).ok());
  EXPECT_EQ(rows.size(), static_cast<size_t>(o.sampling.num_circles()));
}

TEST(RegressionEval, RadiusAndThetaRangeOptions) {
  // Fig. 8's unstated choices: one circle of a given radius, and the fitted half-range ±π/2.
  const InformationMap map = UniformDiskMap(7.0);
  RegressionEvalOptions o = WideNeighbourhood();
  o.degrees = {6};
  o.intervals_deg = {20};
  o.radius = 3.3;
  o.theta_range = std::numbers::pi / 2;
  std::vector<RegressionRow> rows;
  std::vector<RegressionCurveRow> curves;
  ASSERT_TRUE(EvaluateRegressionAt(map, Origin(), o, &rows, &curves).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].circle_radius, 3.3);
  // The dense curve spans exactly the dense points within ±80° (4 samples of 20° fit in ±90°).
  double max_theta = 0.0;
  for (const RegressionCurveRow& c : curves) max_theta = std::max(max_theta, std::abs(c.theta));
  EXPECT_LE(max_theta, 80.0 * std::numbers::pi / 180.0 + 1e-9);
  EXPECT_GT(max_theta, 80.0 * std::numbers::pi / 180.0 - 0.01);
  // The tent's argmax stays at 0 on the narrower range; the brute force agrees.
  EXPECT_NEAR(rows[0].theta_best,
              BruteForceArgmax(map, Origin(), 3.3, 80.0 * std::numbers::pi / 180.0, 0.01), 1e-12);
  RegressionEvalOptions bad = o;
  bad.theta_range = 4.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "key 'regression.theta_range_deg' = 229.183118052 is out of range [1, 180]");
  bad = o;
  bad.intervals_deg = {20.0, -3.0};
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "key 'regression.intervals_deg': must be a non-empty list of finite intervals > 0 "
                 "[deg]");
  StatusOr<Config> c = LoadExperimentConfig("", {"regression.theta_range_deg=0"});
  ASSERT_TRUE(c.ok());
  const StatusOr<RegressionEvalOptions> r = ReadRegressionEvalOptions(*c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("regression.theta_range_deg"), std::string::npos);
}

TEST(RegressionEval, EmptyMapIsAnErrorNotANaN) {
  StatusOr<InformationMap> map = InformationMap::Create(InformationMapOptions{});
  ASSERT_TRUE(map.ok());
  std::vector<RegressionRow> rows;
  Status s = EvaluateRegressionAt(*map, Origin(), DefaultOptions(), &rows, nullptr);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no information"), std::string::npos) << s.message();
}

TEST(RegressionEval, OfAllCirclesTheEmptyOnesAreLeftOutAndNamed) {
  // A disk of radius 2.5 m: with d_n = 1.5 m (+ 0.1 m surface search) circles beyond ~4.1 m see
  // nothing. Of all circles (2.0, 2.4, ..., 6.0 m) those are skipped, the others evaluated.
  const InformationMap map = UniformDiskMap(2.5);
  RegressionEvalOptions o = WideNeighbourhood();
  o.all_circles = true;
  std::vector<RegressionRow> rows;
  std::vector<RegressionCurveRow> curves;
  std::vector<std::string> skipped;
  ASSERT_TRUE(EvaluateRegressionAt(map, Origin(), o, &rows, &curves, &skipped).ok());
  std::set<double> evaluated;
  for (const RegressionRow& r : rows) evaluated.insert(r.circle_radius);
  ASSERT_FALSE(evaluated.empty());
  ASSERT_FALSE(skipped.empty());
  EXPECT_EQ(evaluated.size() + skipped.size(), static_cast<size_t>(o.sampling.num_circles()));
  EXPECT_LE(*evaluated.rbegin(), 2.5 + kNeighbourhood + kResolution + 0.5);
  EXPECT_EQ(skipped.back(), "E1: r = 6 m");
  EXPECT_FALSE(curves.empty()) << "curves come from the first informative circle";
  for (const RegressionRow& r : rows) EXPECT_TRUE(std::isfinite(r.theta_err));

  // No informative circle at all: an error, not an empty table.
  StatusOr<InformationMap> empty = InformationMap::Create(InformationMapOptions{});
  ASSERT_TRUE(empty.ok());
  rows.clear();
  skipped.clear();
  const Status s = EvaluateRegressionAt(*empty, Origin(), o, &rows, nullptr, &skipped);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("nor on any other of the 11 circles"), std::string::npos)
      << s.message();
  EXPECT_TRUE(rows.empty());
}

TEST(RegressionEval, CsvHasTheIssueColumnsAndOneLinePerRow) {
  const InformationMap map = UniformDiskMap(7.0);
  const RegressionEvalOptions o = WideNeighbourhood();
  std::vector<RegressionRow> rows;
  std::vector<RegressionCurveRow> curves;
  ASSERT_TRUE(EvaluateRegressionAt(map, Origin(), o, &rows, &curves).ok());
  std::istringstream csv(RegressionRowsCsv(rows));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "location,distance_m,circle_radius,degree,interval_deg,theta_best,theta_poly,theta_err,"
            "gain_rmse_samples,gain_rmse_dense,gain_max_err_dense,fit_time_us");
  size_t n = 0;
  while (std::getline(csv, line)) {
    ++n;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 11) << line;
  }
  EXPECT_EQ(n, rows.size());
  std::istringstream curves_csv(RegressionCurvesCsv(curves));
  std::getline(curves_csv, line);
  EXPECT_EQ(line, "location,degree,interval_deg,theta,gain_dense,gain_poly");
  // One dense curve per degree × interval: the dense points within each interval's range.
  size_t expected = 0;
  for (double iv : o.intervals_deg) {
    const double step = iv * std::numbers::pi / 180.0;
    const double half = std::floor(o.sampling.max_angle() / step + 1e-9) * step;
    const int k = static_cast<int>(std::floor(o.sampling.max_angle() / o.dense_step + 1e-9));
    size_t points = 0;
    for (int j = -k; j <= k; ++j) points += std::abs(j * o.dense_step) <= half + 1e-9 ? 1 : 0;
    expected += points * o.degrees.size();
  }
  EXPECT_EQ(curves.size(), expected);
  const std::string table = RegressionSummaryTable(rows);
  EXPECT_NE(table.find("0.133"), std::string::npos);
  EXPECT_NE(table.find("| 6 |"), std::string::npos) << table;
}

TEST(RegressionEval, BadConfigNamesTheKey) {
  for (const auto& [assignment, key] : std::vector<std::pair<std::string, std::string>>{
           {"regression.degrees=[2, 4.5]", "regression.degrees"},
           {"regression.degrees=[20]", "regression.degrees"},  // needs 21 samples at 30°
           {"regression.circles=outer", "regression.circles"},
           {"regression.dense_step=0", "regression.dense_step"},
           {"regression.intervals_deg=[-3]", "regression.intervals_deg"},
           {"regression.distances=[]", "regression.distances"}}) {
    StatusOr<Config> c = LoadExperimentConfig("", {assignment});
    ASSERT_TRUE(c.ok()) << assignment << ": " << c.status().ToString();
    StatusOr<RegressionEvalOptions> o = ReadRegressionEvalOptions(*c);
    ASSERT_FALSE(o.ok()) << assignment;
    EXPECT_NE(o.status().message().find(key), std::string::npos) << o.status().message();
  }
}

// The closed-loop driver on the first metres of Sim2 (rsdt: the fastest informed planner).
TEST(RegressionEval, ClosedLoopEvaluatesEachLocationOnTheSlamMap) {
  StatusOr<Config> c = LoadExperimentConfig(
      "sim2", {"planner.name=rsdt", "experiment.max_time=3.5", "regression.distances=[1.0, 2.5]",
               "regression.degrees=[6]", "regression.intervals_deg=[11.46]"});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  StatusOr<RegressionEvalResult> r = RunRegressionEval(*c, 0);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->locations.size(), 2u);
  EXPECT_EQ(r->locations[1].name, "E2");
  EXPECT_GT((r->locations[1].camera - r->locations[0].camera).head<2>().norm(), 1.0);
  ASSERT_EQ(r->rows.size(), 2u);
  for (const RegressionRow& row : r->rows) EXPECT_TRUE(std::isfinite(row.theta_err));

  // A location the run never reaches names the key.
  c = LoadExperimentConfig(
      "sim2", {"planner.name=rsdt", "experiment.max_time=1.0", "regression.distances=[50]",
               "regression.degrees=[6]", "regression.intervals_deg=[20]"});
  ASSERT_TRUE(c.ok());
  r = RunRegressionEval(*c, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("regression.distances"), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace vantage
