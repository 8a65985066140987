// RPE pair selection with evo's all_pairs and angle deltas (evo.core.filters, see
// pose_error.h): hand-made trajectories with pairs worked out by hand, and properties on the
// vendored real trajectories checked against a direct O(n²) transcription of evo's loops.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.h"
#include "vantage/metrics/pose_error.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;
using testing_util::DataPath;

constexpr double kDeg = std::numbers::pi / 180.0;

StampedTrajectory OnXAxis(const std::vector<double>& xs) {
  StampedTrajectory t;
  for (double x : xs) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation().x() = x;
    t.poses.push_back(p);
  }
  return t;
}

// Poses R0 · Rz(yaw_i): R0 (90° about x) makes the absolute angles differ from the yaws, so
// only relative angles R_iᵀ R_j = Rz(yaw_j − yaw_i) give the hand-computed pairs.
StampedTrajectory Yaws(const std::vector<double>& yaws_deg) {
  StampedTrajectory t;
  const Eigen::Matrix3d r0 =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (double y : yaws_deg) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = r0 * Eigen::AngleAxisd(y * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.poses.push_back(p);
  }
  return t;
}

TEST(RpePairs, FramesAllPairs) {
  // evo: [(i, i + delta) for i in range(n) if i + delta < n]
  EXPECT_THAT(PairsByIndex(5, 2, /*all_pairs=*/true),
              ElementsAre(Pair(0, 2), Pair(1, 3), Pair(2, 4)));
  EXPECT_THAT(PairsByIndex(5, 2, /*all_pairs=*/false), ElementsAre(Pair(0, 2), Pair(2, 4)));
  EXPECT_TRUE(PairsByIndex(2, 2, true).empty());
}

TEST(RpePairs, PathAllPairsHandWorked) {
  // s = 0, 1, 2, 3, 5; delta 2, tol 0.2. i=0: s_j − s_0 = 1,2,3,5 → j=2. i=1: 1,2,4 → j=3.
  // i=2: 1,3 → |−1| = |1|, first is j=3, 1 > 0.2 rejected. i=3: 2 → j=4.
  EXPECT_THAT(PairsByPath(OnXAxis({0, 1, 2, 3, 5}), 2.0, 0.2, true),
              ElementsAre(Pair(0, 2), Pair(1, 3), Pair(3, 4)));
  // Plateaus (standing still): s = 0, 0, 1, 1, 2; delta 1, tol 0.1. i=0: 0,1,1,2 → first
  // minimiser j=2. i=1: 1,1,2 → j=2. i=2: 0,1 → j=4. i=3: 1 → j=4.
  EXPECT_THAT(PairsByPath(OnXAxis({0, 0, 1, 1, 2}), 1.0, 0.1, true),
              ElementsAre(Pair(0, 2), Pair(1, 2), Pair(2, 4), Pair(3, 4)));
}

TEST(RpePairs, AngleConsecutiveHandWorked) {
  // Relative steps 10, 10, 15, 5, 20 degrees; delta 19°: sums reach ≥ 19 at 20 (0→2),
  // 20 (2→4) and 20 (4→5).
  const StampedTrajectory t = Yaws({0, 10, 20, 35, 40, 60});
  EXPECT_THAT(PairsByAngle(t, 19 * kDeg, 0.0, false),
              ElementsAre(Pair(0, 2), Pair(2, 4), Pair(4, 5)));
  RpeOptions deg;
  deg.delta = 19;
  deg.delta_unit = DeltaUnit::kDegrees;
  EXPECT_THAT(RpePairs(t, deg), ElementsAre(Pair(0, 2), Pair(2, 4), Pair(4, 5)));
  RpeOptions rad;
  rad.delta = 0.3;  // 17.2°: the same sums cross it at the same poses
  rad.delta_unit = DeltaUnit::kRadians;
  EXPECT_THAT(RpePairs(t, rad), ElementsAre(Pair(0, 2), Pair(2, 4), Pair(4, 5)));
}

TEST(RpePairs, AngleAllPairsHandWorked) {
  // delta 25°, tol 2.5° (rel 0.1): |yaw_j − yaw_i| in [22.5, 27.5]: (1,3) = 25, (3,5) = 25.
  const StampedTrajectory t = Yaws({0, 10, 20, 35, 40, 60});
  RpeOptions o;
  o.delta = 25;
  o.delta_unit = DeltaUnit::kDegrees;
  o.all_pairs = true;
  EXPECT_THAT(RpePairs(t, o), ElementsAre(Pair(1, 3), Pair(3, 5)));
  // delta 20° (tol 2°): 20-degree gaps (0,2), (2,4), (4,5).
  o.delta = 20;
  EXPECT_THAT(RpePairs(t, o), ElementsAre(Pair(0, 2), Pair(2, 4), Pair(4, 5)));
}

TEST(RpePairs, AngleDeltaRangeAsEvo) {
  RpeOptions o;
  o.delta_unit = DeltaUnit::kDegrees;
  o.delta = 180.5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("[0, 180]"));
  o.delta = 0;
  EXPECT_TRUE(o.IsValid(&error));
  o.delta_unit = DeltaUnit::kRadians;
  o.delta = 3.2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(ParseDeltaUnit("d").value(), DeltaUnit::kDegrees);
  EXPECT_EQ(ParseDeltaUnit("r").value(), DeltaUnit::kRadians);
  EXPECT_EQ(vantage::Name(DeltaUnit::kDegrees), "deg");
}

TEST(RpeAllPairs, ErrorsClosedForm) {
  // Reference moves 1 m per frame along x, the estimate 2 m: every frame pair (i, i+1) has
  // E = Q⁻¹P with translation 2 − 1 = 1 m, every (i, i+2) 2 m.
  const StampedTrajectory ref = OnXAxis({0, 1, 2, 3, 4});
  const StampedTrajectory est = OnXAxis({0, 2, 4, 6, 8});
  RpeOptions o;
  o.all_pairs = true;
  o.delta = 2;
  StatusOr<PoseErrorResult> r = ComputeRpe(ref, est, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->pairs.size(), 3u);
  EXPECT_DOUBLE_EQ(r->stats.rmse, 2.0);
  EXPECT_DOUBLE_EQ(r->stats.sse, 12.0);
}

// evo's filter_pairs_by_path(all_pairs=True), transcribed loop for loop (O(n²)).
std::vector<IndexPair> EvoPathAllPairs(const StampedTrajectory& t, double delta, double tol) {
  const std::size_t n = t.size();
  std::vector<double> d(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    d[k] = d[k - 1] + (t.poses[k].translation() - t.poses[k - 1].translation()).norm();
  }
  std::vector<IndexPair> out;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    std::size_t best = i + 1;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (std::abs((d[j] - d[i]) - delta) < std::abs((d[best] - d[i]) - delta)) best = j;
    }
    if (std::abs((d[best] - d[i]) - delta) > tol) continue;
    out.emplace_back(i, best);
  }
  return out;
}

TEST(RpeAllPairsRealData, PathPairsEqualEvosLoopOnKittiAndFr1) {
  for (const auto& [file, format, delta] :
       {std::tuple{"KITTI_00_gt.txt", TrajectoryFormat::kKitti, 100.0},
        std::tuple{"freiburg1_xyz-groundtruth.txt", TrajectoryFormat::kTum, 0.5}}) {
    StatusOr<StampedTrajectory> t = ReadTrajectory(DataPath(file), format);
    ASSERT_TRUE(t.ok()) << t.status().message();
    const std::vector<IndexPair> ours = PairsByPath(*t, delta, 0.1 * delta, true);
    EXPECT_EQ(ours, EvoPathAllPairs(*t, delta, 0.1 * delta)) << file;
    EXPECT_GT(ours.size(), 10u) << file;
  }
}

TEST(RpeAllPairsRealData, AnglePairsSatisfyTheirDefinition) {
  StatusOr<StampedTrajectory> t =
      ReadTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"), TrajectoryFormat::kTum);
  ASSERT_TRUE(t.ok());
  // Consecutive: pairs chain, each spans an accumulated relative angle ≥ delta whose sum
  // without the last step is < delta.
  const double delta = 5 * kDeg;
  const std::vector<IndexPair> c = PairsByAngle(*t, delta, 0.0, false);
  ASSERT_GT(c.size(), 5u);
  EXPECT_EQ(c.front().first, 0u);
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (k > 0) {
      EXPECT_EQ(c[k].first, c[k - 1].second);
    }
    double sum = 0.0;
    for (std::size_t m = c[k].first; m < c[k].second; ++m) {
      const double step =
          RotationAngle(t->poses[m].linear().transpose() * t->poses[m + 1].linear());
      if (m + 1 == c[k].second) {
        EXPECT_LT(sum, delta);
      }
      sum += step;
    }
    EXPECT_GE(sum, delta);
  }
  // All pairs on a 300-pose prefix: exactly the (i, j) with |θ_ij − delta| ≤ tol.
  StampedTrajectory prefix = *t;
  prefix.poses.resize(300);
  prefix.timestamps.resize(300);
  const std::vector<IndexPair> all = PairsByAngle(prefix, delta, 0.1 * delta, true);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < 300; ++i) {
    for (std::size_t j = i + 1; j < 300; ++j) {
      const double a =
          RotationAngle(prefix.poses[i].linear().transpose() * prefix.poses[j].linear());
      if (0.9 * delta <= a && a <= 1.1 * delta) ++expected;
    }
  }
  EXPECT_EQ(all.size(), expected);
  EXPECT_GT(expected, 100u);
}

TEST(RpeAllPairsRealData, DegreesAndRadiansAgree) {
  StatusOr<StampedTrajectory> t =
      ReadTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"), TrajectoryFormat::kTum);
  ASSERT_TRUE(t.ok());
  RpeOptions d;
  d.delta = 10;
  d.delta_unit = DeltaUnit::kDegrees;
  RpeOptions r = d;
  r.delta_unit = DeltaUnit::kRadians;
  r.delta = 10 * kDeg;
  EXPECT_EQ(RpePairs(*t, d), RpePairs(*t, r));
}

}  // namespace
}  // namespace vantage
