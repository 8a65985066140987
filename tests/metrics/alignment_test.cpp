// Umeyama alignment and its modes: closed-form recovery of known similarities, degenerate
// input, and properties on the real trajectory pairs.
#include "vantage/metrics/alignment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.h"
#include "vantage/metrics/evaluation.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
using testing_util::DataPath;

Sim3 KnownSim3() {
  Sim3 s;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  s.translation = Eigen::Vector3d(3.0, -1.5, 0.25);
  s.scale = 2.5;
  return s;
}

TEST(Sim3, ComposesAndAppliesAsMaps) {
  const Sim3 a = KnownSim3();
  Sim3 b;
  b.rotation = Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.translation = Eigen::Vector3d(0.1, 0.2, 0.3);
  b.scale = 0.5;
  const Eigen::Vector3d x(1.0, 2.0, -3.0);
  const Eigen::Vector4d xh(x.x(), x.y(), x.z(), 1.0);
  EXPECT_TRUE(((a * b).ToMatrix() * xh).isApprox(a.ToMatrix() * (b.ToMatrix() * xh), 1e-14));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = x;
  EXPECT_TRUE(a.Apply(pose).translation().isApprox((a.ToMatrix() * xh).head<3>(), 1e-14));
  EXPECT_TRUE(a.Apply(pose).linear().isApprox(a.rotation, 1e-15));
}

TEST(Umeyama, RecoversAKnownSimilarityExactly) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3Xd x(3, 50);
  for (Eigen::Index i = 0; i < x.cols(); ++i) x.col(i) = Eigen::Vector3d(g(rng), g(rng), g(rng));
  const Sim3 truth = KnownSim3();
  const Eigen::Matrix3Xd y = (truth.scale * truth.rotation * x).colwise() + truth.translation;
  StatusOr<Sim3> fit = UmeyamaAlignment(x, y, /*with_scale=*/true);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  EXPECT_NEAR(fit->scale, truth.scale, 1e-12);
  EXPECT_TRUE(fit->rotation.isApprox(truth.rotation, 1e-12));
  EXPECT_TRUE(fit->translation.isApprox(truth.translation, 1e-12));
  EXPECT_NEAR(fit->rotation.determinant(), 1.0, 1e-12);

  // Without scale on rigidly moved points: the rigid motion, scale exactly 1.
  const Eigen::Matrix3Xd y_rigid = (truth.rotation * x).colwise() + truth.translation;
  StatusOr<Sim3> rigid = UmeyamaAlignment(x, y_rigid, /*with_scale=*/false);
  ASSERT_TRUE(rigid.ok());
  EXPECT_EQ(rigid->scale, 1.0);
  EXPECT_TRUE(rigid->rotation.isApprox(truth.rotation, 1e-12));
}

TEST(Umeyama, ReflectionIsNeverReturned) {
  // Mirror-image targets: the best proper rotation has det +1 (Kabsch sign correction).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3Xd x(3, 30);
  for (Eigen::Index i = 0; i < x.cols(); ++i) x.col(i) = Eigen::Vector3d(g(rng), g(rng), g(rng));
  Eigen::Matrix3Xd y = x;
  y.row(2) *= -1.0;
  StatusOr<Sim3> fit = UmeyamaAlignment(x, y, true);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->rotation.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, DegenerateInputIsANumericalFailure) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3;
  StatusOr<Sim3> fit = UmeyamaAlignment(line, line, false);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), StatusCode::kNumericalFailure);
  EXPECT_THAT(fit.status().message(), HasSubstr("degenerate"));
  EXPECT_FALSE(UmeyamaAlignment(Eigen::Matrix3Xd(3, 2), Eigen::Matrix3Xd(3, 3), false).ok());
}

TEST(AlignmentOptions, Validation) {
  AlignmentOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.n_to_align = 0;
  EXPECT_FALSE(o.IsValid(&error));
  o.n_to_align = -1;
  o.type = AlignmentType::kSe3;
  o.align_origin = true;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("can't be combined"));
  o.type = AlignmentType::kScaleOnly;  // -s --align_origin is allowed, as in evo
  EXPECT_TRUE(o.IsValid(&error));
}

struct RealPair {
  const char* ref;
  TrajectoryFormat ref_format;
  const char* est;
  TrajectoryFormat est_format;
};

const RealPair kRealPairs[] = {
    {"freiburg1_xyz-groundtruth.txt", TrajectoryFormat::kTum, "freiburg1_xyz-rgbdslam.txt",
     TrajectoryFormat::kTum},
    {"fr2_desk_groundtruth.txt", TrajectoryFormat::kTum, "fr2_desk_ORB.txt",
     TrajectoryFormat::kTum},
    {"KITTI_00_gt.txt", TrajectoryFormat::kKitti, "KITTI_00_ORB.txt", TrajectoryFormat::kKitti},
    {"V102_groundtruth.csv", TrajectoryFormat::kEuroc, "V102.txt", TrajectoryFormat::kTum},
};

double TranslationRmse(const StampedTrajectory& ref, const StampedTrajectory& est,
                       AlignmentType type) {
  EvaluationOptions opt;
  opt.alignment.type = type;
  StatusOr<Evaluation> ev = EvaluateApe(ref, est, opt, PoseRelation::kTranslationPart);
  EXPECT_TRUE(ev.ok()) << ev.status().ToString();
  return ev.ok() ? ev->result.stats.rmse : std::nan("");
}

// Umeyama minimises the sum of squared position errors, so on every pair:
// rmse(Sim3) <= rmse(SE3) <= rmse(none) and rmse(Sim3) <= rmse(scale only).
TEST(AlignTrajectory, AlignmentNeverIncreasesTranslationApeOnRealPairs) {
  constexpr double kRoundoff = 1e-12;  // relative slack for equal minima
  for (const RealPair& p : kRealPairs) {
    StatusOr<StampedTrajectory> ref = ReadTrajectory(DataPath(p.ref), p.ref_format);
    StatusOr<StampedTrajectory> est = ReadTrajectory(DataPath(p.est), p.est_format);
    ASSERT_TRUE(ref.ok() && est.ok()) << p.ref;
    const double none = TranslationRmse(*ref, *est, AlignmentType::kNone);
    const double se3 = TranslationRmse(*ref, *est, AlignmentType::kSe3);
    const double sim3 = TranslationRmse(*ref, *est, AlignmentType::kSim3);
    const double scale = TranslationRmse(*ref, *est, AlignmentType::kScaleOnly);
    EXPECT_LE(se3, none * (1 + kRoundoff)) << p.ref;
    EXPECT_LE(sim3, se3 * (1 + kRoundoff)) << p.ref;
    EXPECT_LE(sim3, scale * (1 + kRoundoff)) << p.ref;
    RecordProperty(std::string(p.est) + "_rmse_none_se3_sim3",
                   std::to_string(none) + " " + std::to_string(se3) + " " + std::to_string(sim3));
  }
}

// A trajectory moved by a known Sim(3) aligns back to ~0 error, recovering the inverse.
TEST(AlignTrajectory, KnownSim3IsUndoneOnRealTrajectories) {
  for (const RealPair& p : kRealPairs) {
    StatusOr<StampedTrajectory> ref = ReadTrajectory(DataPath(p.ref), p.ref_format);
    ASSERT_TRUE(ref.ok());
    const Sim3 truth = KnownSim3();
    StampedTrajectory moved = *ref;
    for (Eigen::Isometry3d& pose : moved.poses) pose = truth.Apply(pose);

    AlignmentOptions opt;
    opt.type = AlignmentType::kSim3;
    StampedTrajectory aligned = moved;
    StatusOr<Sim3> applied = AlignTrajectory(*ref, opt, &aligned);
    ASSERT_TRUE(applied.ok()) << applied.status().ToString();
    EXPECT_NEAR(applied->scale, 1.0 / truth.scale, 1e-9) << p.ref;
    EXPECT_TRUE(applied->rotation.isApprox(truth.rotation.transpose(), 1e-9)) << p.ref;
    StatusOr<PoseErrorResult> ape = ComputeApe(*ref, aligned, PoseRelation::kTranslationPart);
    ASSERT_TRUE(ape.ok());
    EXPECT_LT(ape->stats.max, 1e-9) << p.ref;
    // Orientations are rotated back too (KITTI rotations are not exactly orthonormal, so the
    // angle of R_ref^T R is only ~1e-7 rad there; TUM/EuRoC ones are orthonormal).
    StatusOr<PoseErrorResult> angle = ComputeApe(*ref, aligned, PoseRelation::kRotationAngleDeg);
    ASSERT_TRUE(angle.ok());
    EXPECT_LT(angle->stats.max, 1e-4) << p.ref;
  }
}

TEST(AlignTrajectory, ScaleOnlyAppliesOnlyTheUmeyamaScale) {
  StatusOr<StampedTrajectory> ref = ReadKittiPoses(DataPath("KITTI_00_gt.txt"));
  StatusOr<StampedTrajectory> est = ReadKittiPoses(DataPath("KITTI_00_ORB.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  AlignmentOptions opt;
  opt.type = AlignmentType::kScaleOnly;
  StampedTrajectory scaled = *est;
  StatusOr<Sim3> applied = AlignTrajectory(*ref, opt, &scaled);
  ASSERT_TRUE(applied.ok());
  Eigen::Matrix3Xd x(3, static_cast<Eigen::Index>(est->size()));
  Eigen::Matrix3Xd y(3, x.cols());
  for (std::size_t i = 0; i < est->size(); ++i) {
    x.col(static_cast<Eigen::Index>(i)) = est->position(i);
    y.col(static_cast<Eigen::Index>(i)) = ref->position(i);
  }
  StatusOr<Sim3> fit = UmeyamaAlignment(x, y, true);
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(applied->scale, fit->scale);
  EXPECT_EQ(applied->rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(applied->translation, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < est->size(); i += 500) {
    EXPECT_TRUE(scaled.position(i).isApprox(fit->scale * est->position(i), 1e-15));
    EXPECT_EQ(scaled.poses[i].linear(), est->poses[i].linear());
  }
}

TEST(AlignTrajectory, OriginAlignmentMovesTheFirstPoseOntoTheReference) {
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(DataPath("freiburg1_xyz-groundtruth.txt"));
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  EvaluationOptions opt;
  opt.alignment.align_origin = true;
  StatusOr<Evaluation> ev = EvaluateApe(*ref, *est, opt, PoseRelation::kFullTransformation);
  ASSERT_TRUE(ev.ok()) << ev.status().ToString();
  EXPECT_TRUE(ev->est_aligned.poses[0].matrix().isApprox(ev->ref.poses[0].matrix(), 1e-12));
  EXPECT_LT(ev->result.errors[0], 1e-12);
  EXPECT_NEAR(ev->alignment.scale, 1.0, 0.0);
  // The reported transform is what was applied.
  const Eigen::Isometry3d first_est = ev->est_aligned.poses[0];
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(*ref, *est, AssociationOptions{});
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(ev->alignment.Apply(a->est.poses[0]).matrix().isApprox(first_est.matrix(), 1e-12));
}

TEST(AlignTrajectory, NToAlignFitsOnTheLeadingPosesOnly) {
  StatusOr<StampedTrajectory> ref = ReadTumTrajectory(DataPath("fr2_desk_groundtruth.txt"));
  StatusOr<StampedTrajectory> est = ReadTumTrajectory(DataPath("fr2_desk_ORB.txt"));
  ASSERT_TRUE(ref.ok() && est.ok());
  StatusOr<AssociatedTrajectories> a = AssociateTrajectories(*ref, *est, AssociationOptions{});
  ASSERT_TRUE(a.ok());
  constexpr int kN = 300;
  AlignmentOptions opt;
  opt.type = AlignmentType::kSe3;
  opt.n_to_align = kN;
  StampedTrajectory est_n = a->est;
  StatusOr<Sim3> applied = AlignTrajectory(a->ref, opt, &est_n);
  ASSERT_TRUE(applied.ok());
  // Same as fitting on truncated copies.
  StampedTrajectory ref_head = a->ref, est_head = a->est;
  ref_head.poses.resize(kN);
  ref_head.timestamps.resize(kN);
  est_head.poses.resize(kN);
  est_head.timestamps.resize(kN);
  opt.n_to_align = -1;
  StatusOr<Sim3> head = AlignTrajectory(ref_head, opt, &est_head);
  ASSERT_TRUE(head.ok());
  EXPECT_TRUE(applied->ToMatrix().isApprox(head->ToMatrix(), 1e-14));
  // More poses than available: all are used (Python slicing semantics).
  opt.n_to_align = 1000000;
  StampedTrajectory est_all = a->est;
  StatusOr<Sim3> all = AlignTrajectory(a->ref, opt, &est_all);
  opt.n_to_align = -1;
  StampedTrajectory est_default = a->est;
  StatusOr<Sim3> dflt = AlignTrajectory(a->ref, opt, &est_default);
  ASSERT_TRUE(all.ok() && dflt.ok());
  EXPECT_EQ(all->ToMatrix(), dflt->ToMatrix());
}

}  // namespace
}  // namespace vantage
