// Time association with evo's semantics, checked against a direct transcription of the rule
// (brute-force argmin) and on the real TUM / EuRoC / KITTI pairs.
#include "vantage/metrics/association.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::DataPath;

StampedTrajectory WithStamps(const std::vector<double>& stamps) {
  StampedTrajectory t;
  t.timestamps = stamps;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation().x() = static_cast<double>(i);  // identifies the source index
    t.poses.push_back(pose);
  }
  return t;
}

// The rule written out directly: for each short stamp, the first index of the minimal
// |(long + offset) - short|, kept when <= max_diff.
void ReferenceMatch(const std::vector<double>& s, const std::vector<double>& l, double max_diff,
                    double offset, std::vector<std::size_t>* si, std::vector<std::size_t>* li) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < l.size(); ++j) {
      if (std::abs((l[j] + offset) - s[i]) < std::abs((l[best] + offset) - s[i])) best = j;
    }
    if (std::abs((l[best] + offset) - s[i]) <= max_diff) {
      si->push_back(i);
      li->push_back(best);
    }
  }
}

TEST(MatchTimeIndices, TiesGoToTheFirstIndexAndMaxDiffIsInclusive) {
  // Dyadic stamps: every difference below is exact.
  const std::vector<double> long_stamps = {0.0, 1.0, 1.0, 2.0, 3.0};
  std::vector<std::size_t> si, li;
  // 0.5 is equidistant from 0 and 1 -> index 0; 1.0 duplicated -> index 1; 2.5 tie -> 3.
  MatchTimeIndices(std::vector<double>{0.5, 1.0, 2.5}, long_stamps, 0.5, 0.0, &si, &li);
  EXPECT_THAT(si, ElementsAre(0, 1, 2));
  EXPECT_THAT(li, ElementsAre(0, 1, 3));
  // |Δt| == max_diff is kept, just above is not.
  MatchTimeIndices(std::vector<double>{3.25, 3.5}, long_stamps, 0.25, 0.0, &si, &li);
  EXPECT_THAT(si, ElementsAre(0));
  EXPECT_THAT(li, ElementsAre(4));
}

TEST(MatchTimeIndices, NotOneToOne) {
  std::vector<std::size_t> si, li;
  MatchTimeIndices(std::vector<double>{0.9, 1.0, 1.1}, std::vector<double>{0.0, 1.0, 5.0}, 0.2, 0.0,
                   &si, &li);
  EXPECT_THAT(li, ElementsAre(1, 1, 1));
}

TEST(MatchTimeIndices, SortedFastPathEqualsTheRuleOnRandomData) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> l, s;
    double t = 1.3e9;
    for (int i = 0; i < 300; ++i) {
      // Coarse increments create exact duplicates and exact ties.
      t += 0.0025 * std::floor(4.0 * u(rng));
      l.push_back(t);
    }
    for (int i = 0; i < 100; ++i) s.push_back(1.3e9 - 0.05 + 0.8 * u(rng));
    const double offset = trial % 2 ? 0.003 : -0.0125;
    std::vector<std::size_t> si, li, rsi, rli;
    MatchTimeIndices(s, l, 0.01, offset, &si, &li);
    ReferenceMatch(s, l, 0.01, offset, &rsi, &rli);
    ASSERT_EQ(si, rsi) << trial;
    ASSERT_EQ(li, rli) << trial;
  }
}

TEST(MatchTimeIndices, UnsortedStampsFollowTheSameRule) {
  const std::vector<double> l = {5.0, 1.0, 3.0, 1.0, 0.0};
  const std::vector<double> s = {0.9, 3.2, 4.8, 10.0};
  std::vector<std::size_t> si, li, rsi, rli;
  MatchTimeIndices(s, l, 0.3, 0.0, &si, &li);
  ReferenceMatch(s, l, 0.3, 0.0, &rsi, &rli);
  EXPECT_EQ(si, rsi);
  EXPECT_EQ(li, rli);
  EXPECT_THAT(li, ElementsAre(1, 2, 0));
}

TEST(AssociateTrajectories, ShorterSideIsMatchedAndOffsetShiftsTheEstimate) {
  const StampedTrajectory ref = WithStamps({0.0, 1.0, 2.0, 3.0, 4.0});
  const StampedTrajectory est = WithStamps({1.5, 3.5});
  AssociationOptions opt;
  opt.max_diff = 0.0;
  opt.offset = 0.5;  // est + 0.5 = {2, 4}
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(ref, est, opt);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_THAT(a->ref_indices, ElementsAre(2, 4));
  EXPECT_THAT(a->est_indices, ElementsAre(0, 1));
  EXPECT_EQ(a->max_possible_matches, 2u);
  // Stamps are kept unshifted; the poses follow the indices.
  EXPECT_EQ(a->est.timestamps[0], 1.5);
  EXPECT_EQ(a->ref.position(1).x(), 4.0);

  // Estimate longer than reference: the same offset semantics from the other side.
  StatusOr<AssociatedTrajectories> b = AssociateTrajectories(est, ref, [] {
    AssociationOptions o;
    o.max_diff = 0.0;
    o.offset = -0.5;  // "est" (= ref above) - 0.5 = {-0.5, 0.5, 1.5, 2.5, 3.5}
    return o;
  }());
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_THAT(b->ref_indices, ElementsAre(0, 1));
  EXPECT_THAT(b->est_indices, ElementsAre(2, 4));
}

TEST(AssociateTrajectories, EqualSizesMatchEstimateStampsIntoReference) {
  // evo: traj_2 (estimate) is the short side unless strictly longer. Matching est into ref
  // gives est 0 -> ref 0 and est 1 -> ref 0 (not one-to-one); the other direction would give
  // ref 0 -> est 0 and ref 1 -> est 1.
  const StampedTrajectory ref = WithStamps({0.0, 1.0});
  const StampedTrajectory est = WithStamps({0.0, 0.25});
  AssociationOptions opt;
  opt.max_diff = 1.0;
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(ref, est, opt);
  ASSERT_TRUE(a.ok());
  EXPECT_THAT(a->est_indices, ElementsAre(0, 1));
  EXPECT_THAT(a->ref_indices, ElementsAre(0, 0));
}

TEST(AssociateTrajectories, NoMatchAndBadOptionsAreErrors) {
  const StampedTrajectory ref = WithStamps({0.0, 1.0});
  const StampedTrajectory est = WithStamps({10.0});
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(ref, est, AssociationOptions{});
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.status().message(), HasSubstr("found no matching timestamps"));
  AssociationOptions bad;
  bad.max_diff = -1.0;
  EXPECT_EQ(AssociateTrajectories(ref, est, bad).status().code(), StatusCode::kInvalidArgument);
  StampedTrajectory nan_stamp = WithStamps({0.0});
  nan_stamp.timestamps[0] = std::nan("");
  EXPECT_FALSE(AssociateTrajectories(ref, nan_stamp, AssociationOptions{}).ok());
}

TEST(AssociateTrajectories, Freiburg1XyzMatches785Poses) {
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(DataPath("freiburg1_xyz-groundtruth.txt"));
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(*ref, *est, AssociationOptions{});
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->ref.size(), 785u);  // evo's number (shared/data/trajectories/README.md)
  EXPECT_EQ(a->max_possible_matches, 788u);
  for (std::size_t k = 0; k < a->ref.size(); ++k) {
    EXPECT_LE(std::abs(a->ref.timestamps[k] - a->est.timestamps[k]), 0.01);
  }
}

// Counts at 0.005 / 0.01 / 0.02 s on every stamped pair: monotone in max_diff, bounded by the
// shorter trajectory, and each one equal to the brute-force rule.
TEST(AssociateTrajectories, CountsGrowWithMaxDiffOnAllStampedPairs) {
  struct Pair {
    const char* ref;
    TrajectoryFormat ref_format;
    const char* est;
  };
  const Pair pairs[] = {
      {"freiburg1_xyz-groundtruth.txt", TrajectoryFormat::kTum, "freiburg1_xyz-rgbdslam.txt"},
      {"fr2_desk_groundtruth.txt", TrajectoryFormat::kTum, "fr2_desk_ORB.txt"},
      {"V102_groundtruth.csv", TrajectoryFormat::kEuroc, "V102.txt"},
  };
  for (const Pair& p : pairs) {
    StatusOr<StampedTrajectory> ref = ReadTrajectory(DataPath(p.ref), p.ref_format);
    StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath(p.est));
    ASSERT_TRUE(ref.ok() && est.ok()) << p.ref;
    std::size_t previous = 0;
    for (const double max_diff : {0.005, 0.01, 0.02}) {
      AssociationOptions opt;
      opt.max_diff = max_diff;
      StatusOr<AssociatedTrajectories> a = AssociateTrajectories(*ref, *est, opt);
      ASSERT_TRUE(a.ok()) << p.ref << " " << a.status().ToString();
      const std::size_t count = a->ref.size();
      EXPECT_GE(count, previous) << p.ref << " max_diff " << max_diff;
      EXPECT_LE(count, std::min(ref->size(), est->size())) << p.ref;
      std::vector<std::size_t> rsi, rli;
      ReferenceMatch(est->timestamps, ref->timestamps, max_diff, 0.0, &rsi, &rli);
      EXPECT_EQ(a->est_indices, rsi) << p.ref << " max_diff " << max_diff;
      EXPECT_EQ(a->ref_indices, rli) << p.ref << " max_diff " << max_diff;
      RecordProperty(std::string(p.est) + "@" + std::to_string(max_diff), std::to_string(count));
      previous = count;
    }
    EXPECT_GT(previous, 0u) << p.ref;
  }
}

TEST(AssociateTrajectories, DuplicateStampInFr2DeskGroundTruthResolvesToFirstOccurrence) {
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(DataPath("fr2_desk_groundtruth.txt"));
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath("fr2_desk_ORB.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  // The duplicated stamp (lines 10862 and 10863 of the file, data indices 10858 and 10859).
  std::size_t dup = 0;
  for (std::size_t i = 1; i < ref->size(); ++i) {
    if (ref->timestamps[i] == ref->timestamps[i - 1]) dup = i;
  }
  ASSERT_EQ(dup, 10859u);
  // An estimate stamp exactly at the duplicated time must take the first of the two poses.
  StampedTrajectory probe;
  probe.timestamps = {ref->timestamps[dup]};
  probe.poses = {Eigen::Isometry3d::Identity()};
  AssociationOptions exact;
  exact.max_diff = 0.0;
  StatusOr<AssociatedTrajectories> p = AssociateTrajectories(*ref, probe, exact);
  ASSERT_TRUE(p.ok());
  EXPECT_THAT(p->ref_indices, ElementsAre(dup - 1));

  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(*ref, *est, AssociationOptions{});
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_GT(a->ref.size(), 2000u);
  for (std::size_t k = 0; k < a->ref.size(); ++k) {
    EXPECT_NE(a->ref_indices[k], dup);
    EXPECT_LE(std::abs(a->ref.timestamps[k] - a->est.timestamps[k]), 0.01);
    if (k > 0) {
      EXPECT_GT(a->est_indices[k], a->est_indices[k - 1]);
    }
  }
}

TEST(PairByIndex, KittiPairsByLineAndRejectsCountMismatch) {
  StatusOr<StampedTrajectory> ref = ReadKittiPoses(DataPath("KITTI_00_gt.txt"));
  StatusOr<StampedTrajectory> est = ReadKittiPoses(DataPath("KITTI_00_ORB.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  StatusOr<AssociatedTrajectories> a = PairByIndex(*ref, *est);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->ref.size(), 4541u);
  StampedTrajectory shorter = *est;
  shorter.poses.pop_back();
  StatusOr<AssociatedTrajectories> b = PairByIndex(*ref, shorter);
  ASSERT_FALSE(b.ok());
  EXPECT_THAT(b.status().message(), HasSubstr("4541"));
  EXPECT_THAT(b.status().message(), HasSubstr("4540"));
}

}  // namespace
}  // namespace vantage
