// APE / RPE: evo's reference numbers on fr1/xyz (shared/data/trajectories/README.md), closed
// forms of every pose relation and statistic, and RPE pair selection.
#include "vantage/metrics/pose_error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "test_util.h"
#include "vantage/metrics/evaluation.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;
using testing_util::DataPath;

// Relative agreement required with evo's numbers (issue 4).
constexpr double kEvoRelativeTolerance = 1e-9;

void ExpectRelativelyNear(double actual, double expected, const char* what) {
  EXPECT_LE(std::abs(actual - expected), kEvoRelativeTolerance * std::abs(expected))
      << what << ": got " << actual << ", evo " << expected << " (rel. diff "
      << std::abs(actual - expected) / std::abs(expected) << ")";
}

struct EvoStats {
  double rmse, mean, median, std, min, max, sse;
};

void ExpectEvoStats(const ErrorStatistics& s, const EvoStats& evo) {
  ExpectRelativelyNear(s.rmse, evo.rmse, "rmse");
  ExpectRelativelyNear(s.mean, evo.mean, "mean");
  ExpectRelativelyNear(s.median, evo.median, "median");
  ExpectRelativelyNear(s.std, evo.std, "std");
  ExpectRelativelyNear(s.min, evo.min, "min");
  ExpectRelativelyNear(s.max, evo.max, "max");
  ExpectRelativelyNear(s.sse, evo.sse, "sse");
}

StatusOr<Evaluation> Freiburg1XyzApe(AlignmentType type) {
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(DataPath("freiburg1_xyz-groundtruth.txt"));
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"));
  if (!ref.ok()) return ref.status();
  if (!est.ok()) return est.status();
  EvaluationOptions opt;  // max_diff 0.01 s, offset 0
  opt.alignment.type = type;
  return EvaluateApe(*ref, *est, opt, PoseRelation::kTranslationPart);
}

TEST(EvoReference, Freiburg1XyzTranslationApeNotAligned) {
  StatusOr<Evaluation> ev = Freiburg1XyzApe(AlignmentType::kNone);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  EXPECT_EQ(ev->num_matched, 785u);
  ExpectEvoStats(ev->result.stats, {0.020079418378506592, 0.01806251843069654, 0.016517756173282164,
                                    0.008770887660884508, 0.0012561023047507462,
                                    0.04328943388403233, 0.31649868829899996});
}

TEST(EvoReference, Freiburg1XyzTranslationApeSe3Aligned) {
  StatusOr<Evaluation> ev = Freiburg1XyzApe(AlignmentType::kSe3);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  EXPECT_EQ(ev->num_matched, 785u);
  EXPECT_EQ(ev->alignment.scale, 1.0);
  EXPECT_NEAR(ev->alignment.rotation.determinant(), 1.0, 1e-12);
  ExpectEvoStats(
      ev->result.stats,
      {0.013470088849733684, 0.012024498709110232, 0.011183186775061124, 0.006070809205890603,
       0.0009550461813177855, 0.03475954589500919, 0.14243298549147998});
}

// evo's APE error pose is relative_se3(P_est, P_ref) = P_est⁻¹ P_ref, ours P_ref⁻¹ P_est: the
// errors agree for every relation (checked on the real SE(3)-aligned fr1/xyz pair, with evo's
// direction and evo's acos-of-trace angle written out here independently).
TEST(Ape, ErrorsEqualEvosDirectionOnRealData) {
  StatusOr<Evaluation> ev = Freiburg1XyzApe(AlignmentType::kSe3);
  ASSERT_TRUE(ev.ok());
  const StampedTrajectory& ref = ev->ref;
  const StampedTrajectory& est = ev->est_aligned;
  for (const PoseRelation r : {PoseRelation::kRotationPart, PoseRelation::kFullTransformation,
                               PoseRelation::kRotationAngleRad, PoseRelation::kRotationAngleDeg}) {
    StatusOr<PoseErrorResult> ape = ComputeApe(ref, est, r);
    ASSERT_TRUE(ape.ok());
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const Eigen::Matrix4d e = est.poses[i].matrix().inverse() * ref.poses[i].matrix();
      const Eigen::Matrix3d rot = e.topLeftCorner<3, 3>();
      const double angle = std::acos(std::clamp((rot.trace() - 1.0) / 2.0, -1.0, 1.0));
      double expected = 0.0;
      double tolerance = 1e-12;
      switch (r) {
        case PoseRelation::kRotationPart:
          expected = (rot - Eigen::Matrix3d::Identity()).norm();
          break;
        case PoseRelation::kFullTransformation:
          expected = (e - Eigen::Matrix4d::Identity()).norm();
          break;
        case PoseRelation::kRotationAngleRad:
          expected = angle;
          tolerance = 1e-7;  // acos loses ~sqrt(eps) near 0 (why evo moved to rotvec)
          break;
        default:
          expected = angle * 180.0 / std::numbers::pi;
          tolerance = 1e-5;
          break;
      }
      ASSERT_NEAR(ape->errors[i], expected, tolerance) << vantage::Name(r) << " pose " << i;
    }
  }
}

TEST(Statistics, ClosedForms) {
  const std::vector<double> e = {4.0, 1.0, 3.0, 2.0};
  StatusOr<ErrorStatistics> s = ComputeStatistics(e);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->max, 4.0);
  EXPECT_EQ(s->min, 1.0);
  EXPECT_EQ(s->mean, 2.5);
  EXPECT_EQ(s->median, 2.5);  // even count: mean of the middle two
  EXPECT_EQ(s->sse, 30.0);
  EXPECT_DOUBLE_EQ(s->rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s->std, std::sqrt(1.25));  // population, not sample (sqrt(5/3))
  const std::vector<double> odd = {5.0, 1.0, 3.0};
  EXPECT_EQ(ComputeStatistics(odd)->median, 3.0);
  EXPECT_FALSE(ComputeStatistics(std::vector<double>{}).ok());
  EXPECT_FALSE(ComputeStatistics(std::vector<double>{1.0, std::nan("")}).ok());
}

Eigen::Isometry3d MakePose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

TEST(Ape, PoseRelationsMatchClosedForms) {
  // est_i = ref_i · E with E a rotation by θ about z and a translation d: every relation has a
  // closed form in θ and d, whatever ref_i is.
  constexpr double kTheta = 0.3;
  const Eigen::Vector3d d(0.1, -0.2, 0.05);
  const Eigen::Isometry3d e = MakePose(kTheta, Eigen::Vector3d::UnitZ(), d);
  StampedTrajectory ref, est;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Isometry3d r = MakePose(g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)),
                                         Eigen::Vector3d(g(rng), g(rng), g(rng)));
    ref.poses.push_back(r);
    est.poses.push_back(r * e);
  }
  auto ape = [&](PoseRelation r) { return ComputeApe(ref, est, r)->stats.max; };
  EXPECT_NEAR(ape(PoseRelation::kTranslationPart), d.norm(), 1e-14);
  EXPECT_NEAR(ape(PoseRelation::kRotationAngleRad), kTheta, 1e-14);
  EXPECT_NEAR(ape(PoseRelation::kRotationAngleDeg), kTheta * 180.0 / std::numbers::pi, 1e-12);
  // ‖R_z(θ) − I‖_F² = 4 − 4 cos θ; full adds ‖d‖².
  EXPECT_NEAR(ape(PoseRelation::kRotationPart), std::sqrt(4 - 4 * std::cos(kTheta)), 1e-14);
  EXPECT_NEAR(ape(PoseRelation::kFullTransformation),
              std::sqrt(4 - 4 * std::cos(kTheta) + d.squaredNorm()), 1e-14);
}

TEST(Ape, RotationAngleIsAccurateNearZeroAndPi) {
  for (const double angle : {1e-9, 1e-5, 0.5, std::numbers::pi - 1e-7, std::numbers::pi}) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    EXPECT_NEAR(RotationAngle(r), angle, 1e-15 + 1e-12 * angle) << angle;
  }
}

TEST(Ape, NeedsAssociatedTrajectories) {
  StampedTrajectory a, b;
  a.poses.resize(3, Eigen::Isometry3d::Identity());
  b.poses.resize(2, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(ComputeApe(a, b, PoseRelation::kTranslationPart).ok());
  EXPECT_FALSE(
      ComputeApe(StampedTrajectory{}, StampedTrajectory{}, PoseRelation::kTranslationPart).ok());
}

TEST(Rpe, PairsByIndexAreConsecutiveMultiplesOfDelta) {
  EXPECT_THAT(PairsByIndex(7, 3), ElementsAre(Pair(0, 3), Pair(3, 6)));
  EXPECT_THAT(PairsByIndex(7, 1).size(), 6u);
  EXPECT_TRUE(PairsByIndex(3, 3).empty());
}

TEST(Rpe, PairsByPathFollowEvoAccumulation) {
  // Steps along x: 0.4, 0.4, 0.4, 0.4, 1.0, 0.2. With delta 0.8 the accumulated path reaches
  // 0.8 at index 2, then (reset) at 4, then at 5 (1.0); the first id is 2, not 0.
  StampedTrajectory t;
  double x = 0.0;
  for (const double step : {0.0, 0.4, 0.4, 0.4, 0.4, 1.0, 0.2}) {
    x += step;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation().x() = x;
    t.poses.push_back(p);
  }
  EXPECT_THAT(PairsByPath(t, 0.8), ElementsAre(Pair(2, 4), Pair(4, 5)));
}

TEST(Rpe, IsZeroForAGloballyMovedCopyAndSeesPerStepDrift) {
  StatusOr<StampedTrajectory> ref = ReadKittiPoses(DataPath("KITTI_00_gt.txt"));
  ASSERT_TRUE(ref.ok());
  // A rigid global motion does not change relative poses.
  StampedTrajectory moved = *ref;
  const Eigen::Isometry3d g = MakePose(1.0, Eigen::Vector3d(0.3, 1, 0), Eigen::Vector3d(5, 6, 7));
  for (Eigen::Isometry3d& p : moved.poses) p = g * p;
  RpeOptions opt;
  StatusOr<PoseErrorResult> rpe = ComputeRpe(*ref, moved, opt);
  ASSERT_TRUE(rpe.ok()) << rpe.status().ToString();
  EXPECT_EQ(rpe->errors.size(), ref->size() - 1);
  EXPECT_LT(rpe->stats.max, 1e-9);

  // Right-multiplying every relative motion by a constant D: Q⁻¹P = D for delta 1 frame
  // (estimate built from the reference's relative poses). On a TUM trajectory, whose rotations
  // are orthonormal (KITTI's 7-digit matrices are not, so their transpose is not the inverse).
  StatusOr<StampedTrajectory> tum = ReadTumTrajectory(DataPath("freiburg1_xyz-groundtruth.txt"));
  ASSERT_TRUE(tum.ok());
  constexpr double kDriftAngle = 0.01;
  const Eigen::Isometry3d drift =
      MakePose(kDriftAngle, Eigen::Vector3d::UnitY(), Eigen::Vector3d(0.02, 0.0, -0.01));
  StampedTrajectory drifted = *tum;
  for (std::size_t i = 1; i < tum->size(); ++i) {
    drifted.poses[i] = drifted.poses[i - 1] * (tum->poses[i - 1].inverse() * tum->poses[i]) * drift;
  }
  opt.relation = PoseRelation::kTranslationPart;
  rpe = ComputeRpe(*tum, drifted, opt);
  ASSERT_TRUE(rpe.ok());
  EXPECT_NEAR(rpe->stats.min, drift.translation().norm(), 1e-12);
  EXPECT_NEAR(rpe->stats.max, drift.translation().norm(), 1e-12);
  opt.relation = PoseRelation::kRotationAngleRad;
  rpe = ComputeRpe(*tum, drifted, opt);
  ASSERT_TRUE(rpe.ok());
  EXPECT_NEAR(rpe->stats.min, kDriftAngle, 1e-12);
  EXPECT_NEAR(rpe->stats.max, kDriftAngle, 1e-12);
  // Delta 10 frames: the drift compounds to D^10 up to the interleaved motions, so the error
  // is larger than one step's.
  opt.delta = 10;
  rpe = ComputeRpe(*tum, drifted, opt);
  ASSERT_TRUE(rpe.ok());
  EXPECT_EQ(rpe->errors.size(), (tum->size() - 1) / 10);
  EXPECT_GT(rpe->stats.mean, kDriftAngle);
}

TEST(Rpe, OptionsAndEmptyPairsAreErrors) {
  RpeOptions opt;
  std::string error;
  opt.delta = 1.5;
  EXPECT_FALSE(opt.IsValid(&error));
  opt.delta = 1e300;  // would overflow the index step
  EXPECT_FALSE(opt.IsValid(&error));
  opt.delta = 0.0;
  EXPECT_FALSE(opt.IsValid(&error));
  opt.delta_unit = DeltaUnit::kMeters;
  EXPECT_FALSE(opt.IsValid(&error));
  opt.delta = 1.5;
  EXPECT_TRUE(opt.IsValid(&error));
  StampedTrajectory t;
  t.poses.resize(3, Eigen::Isometry3d::Identity());  // no motion: no pair reaches 1.5 m
  StatusOr<PoseErrorResult> r = ComputeRpe(t, t, opt);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("produced no pose pairs"));
}

TEST(Rpe, PairsAreChosenOnTheEstimate) {
  // Reference static, estimate moving 1 m per pose: 1 m pairs exist only on the estimate.
  StampedTrajectory ref, est;
  for (int i = 0; i < 5; ++i) {
    ref.poses.push_back(Eigen::Isometry3d::Identity());
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation().x() = i;
    est.poses.push_back(p);
  }
  RpeOptions opt;
  opt.delta = 1.0;
  opt.delta_unit = DeltaUnit::kMeters;
  StatusOr<PoseErrorResult> r = ComputeRpe(ref, est, opt);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_THAT(r->pairs, ElementsAre(Pair(1, 2), Pair(2, 3), Pair(3, 4)));
  EXPECT_NEAR(r->stats.mean, 1.0, 1e-15);
}

TEST(PoseRelation, NamesRoundTrip) {
  for (const PoseRelation r : {PoseRelation::kTranslationPart, PoseRelation::kRotationPart,
                               PoseRelation::kFullTransformation, PoseRelation::kRotationAngleRad,
                               PoseRelation::kRotationAngleDeg}) {
    EXPECT_EQ(*ParsePoseRelation(vantage::Name(r)), r);
  }
  EXPECT_FALSE(ParsePoseRelation("angle").ok());
  EXPECT_EQ(*ParseDeltaUnit("f"), DeltaUnit::kFrames);
  EXPECT_EQ(*ParseDeltaUnit("m"), DeltaUnit::kMeters);
  EXPECT_FALSE(ParseDeltaUnit("s").ok());
}

}  // namespace
}  // namespace vantage
