// Tests of the Fisher information (paper Eq. 2-5): Jacobians against central finite
// differences, the isotropic trace against its closed form, rotation invariance, the 2×6 and
// 3×6 forms, the closed-form spectrum against the eigen-decomposition, the RGB-D noise model.
#include "vantage/map/fisher.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace vantage {
namespace {

constexpr double kStep = 1e-6;  // central-difference step (truncation error O(h²))

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d RandomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Vector3d Bearing(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                        const Eigen::Vector3d& p) {
  return (R.transpose() * (p - t)).normalized();
}

Eigen::Vector3d Rgbd(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& p,
                     double f) {
  const Eigen::Vector3d pc = R.transpose() * (p - t);
  return {f * pc.x() / pc.z(), f * pc.y() / pc.z(), pc.z()};
}

// Central differences of h(R, t) for the documented perturbation t + δt, R·exp(δφ^).
template <typename H>
Eigen::Matrix<double, 3, 6> NumericJacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                            H&& h) {
  Eigen::Matrix<double, 3, 6> J;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * kStep;
    J.col(i) = (h(R, t + e) - h(R, t - e)) / (2 * kStep);
    J.col(3 + i) = (h(R * ExpSo3(e), t) - h(R * ExpSo3(-e), t)) / (2 * kStep);
  }
  return J;
}

Eigen::VectorXd Eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues();
}

TEST(BearingJacobian, MatchesCentralFiniteDifferences) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 5.0);
    const Eigen::Matrix<double, 3, 6> numeric = NumericJacobian(
        R, t,
        [&](const Eigen::Matrix3d& Rx, const Eigen::Vector3d& tx) { return Bearing(Rx, tx, p); });
    EXPECT_LT((BearingJacobian(R, t, p) - numeric).cwiseAbs().maxCoeff(), 1e-7) << trial;
  }
}

TEST(RgbdJacobian, MatchesCentralFiniteDifferences) {
  std::mt19937_64 rng(2);
  const double f = 466.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 5.0);
    // Look roughly at p (point in front of the camera), with a random tilt.
    const Eigen::Matrix3d R = LookAtRotation(t, p) * ExpSo3(RandomVector(rng, 0.3));
    const Eigen::Matrix<double, 3, 6> numeric = NumericJacobian(
        R, t,
        [&](const Eigen::Matrix3d& Rx, const Eigen::Vector3d& tx) { return Rgbd(Rx, tx, p, f); });
    const Eigen::Matrix<double, 3, 6> analytic = RgbdJacobian(R, t, p, f);
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6 * (1 + analytic.norm())) << trial;
  }
}

TEST(BearingFisher, IsotropicTraceMatchesClosedForm) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const double sigma = 0.1 + 0.1 * trial;
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 6.0);
    const double d = (p - t).norm();
    const Matrix6d fim = BearingFisherMatrix(R, t, p, sigma);
    EXPECT_NEAR(fim.trace(), (2.0 / (d * d) + 2.0) / (sigma * sigma), 1e-9 * fim.trace());
    const double position_trace = fim.topLeftCorner<3, 3>().trace();
    EXPECT_NEAR(position_trace, 2.0 / (sigma * sigma * d * d), 1e-9 * position_trace);
  }
}

TEST(BearingFisher, TangentAndFullJacobiansGiveTheSameFim) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 5.0);
    const Eigen::Matrix<double, 2, 6> J2 = BearingTangentJacobian(R, t, p);
    const Eigen::Matrix<double, 3, 6> J3 = BearingJacobian(R, t, p);
    const Matrix6d fim2 = J2.transpose() * J2;
    const Matrix6d fim3 = J3.transpose() * J3;
    EXPECT_LT((fim2 - fim3).cwiseAbs().maxCoeff(), 1e-12 * (1 + fim3.norm())) << trial;
  }
}

TEST(BearingFisher, SpectrumIsRotationInvariant) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 5.0);
    const Matrix6d a = BearingFisherMatrix(RandomRotation(rng), t, p, 0.7);
    const Matrix6d b = BearingFisherMatrix(RandomRotation(rng), t, p, 0.7);
    EXPECT_LT((Eigenvalues(a) - Eigenvalues(b)).cwiseAbs().maxCoeff(), 1e-10);
    // The position block does not depend on the rotation at all.
    EXPECT_LT((a.topLeftCorner<3, 3>() - b.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-12);
    for (FisherCriterion c :
         {FisherCriterion::kTrace, FisherCriterion::kLogDet, FisherCriterion::kMinEigenvalue}) {
      for (FisherBlock block : {FisherBlock::kFull, FisherBlock::kPosition}) {
        FisherOptions o;
        o.criterion = c;
        o.block = block;
        EXPECT_NEAR(EvaluateFisherCriterion(o, a), EvaluateFisherCriterion(o, b), 1e-9);
      }
    }
  }
}

// The SE(3) right perturbation T·exp(ξ^) (t ← t + R ρ to first order) gives the same criteria.
TEST(BearingFisher, CriteriaAgreeWithSe3RightPerturbation) {
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = t + RandomVector(rng, 5.0);
    Eigen::Matrix<double, 3, 6> J_se3;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * kStep;
      J_se3.col(i) = (Bearing(R, t + R * e, p) - Bearing(R, t - R * e, p)) / (2 * kStep);
      J_se3.col(3 + i) =
          (Bearing(R * ExpSo3(e), t, p) - Bearing(R * ExpSo3(-e), t, p)) / (2 * kStep);
    }
    const Matrix6d fim_se3 = J_se3.transpose() * J_se3;
    const Matrix6d fim = BearingFisherMatrix(R, t, p, 1.0);
    EXPECT_LT((Eigenvalues(fim_se3) - Eigenvalues(fim)).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((Eigenvalues(fim_se3.topLeftCorner<3, 3>()) - Eigenvalues(fim.topLeftCorner<3, 3>()))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
  }
}

// FisherInformation's closed-form spectrum against the eigen-decomposition of the matrix.
TEST(FisherInformation, BearingClosedFormMatchesMatrixCriteria) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d camera = RandomVector(rng, 3.0);
    const Eigen::Vector3d p = camera + RandomVector(rng, 5.0);
    const Eigen::Matrix3d R = RandomRotation(rng);
    for (FisherCriterion c :
         {FisherCriterion::kTrace, FisherCriterion::kLogDet, FisherCriterion::kMinEigenvalue}) {
      for (FisherBlock block : {FisherBlock::kFull, FisherBlock::kPosition}) {
        FisherOptions o;
        o.criterion = c;
        o.block = block;
        o.bearing_sigma = 0.5;
        const double expected = EvaluateFisherCriterion(o, FisherMatrix(o, R, camera, p));
        EXPECT_NEAR(FisherInformation(o, camera, p), expected, 1e-9 * (1 + expected))
            << vantage::Name(c) << " " << vantage::Name(block);
      }
    }
  }
}

TEST(FisherInformation, BearingSpectrumClosedForms) {
  // Camera at the origin, point at distance d = 2: non-zero eigenvalues (1 + 1/4)/σ² (full)
  // and 1/(4σ²) (position), each with multiplicity 2.
  const Eigen::Vector3d camera(0, 0, 0), p(0, 2, 0);
  FisherOptions o;
  o.bearing_sigma = 2.0;
  const double full = (1.0 + 0.25) / 4.0, position = 0.25 / 4.0;
  const Eigen::VectorXd ev =
      Eigenvalues(BearingFisherMatrix(Eigen::Matrix3d::Identity(), camera, p, 2.0));
  EXPECT_NEAR(ev[5], full, 1e-12);
  EXPECT_NEAR(ev[4], full, 1e-12);
  EXPECT_NEAR(ev.head<4>().cwiseAbs().maxCoeff(), 0.0, 1e-12);
  o.criterion = FisherCriterion::kLogDet;
  EXPECT_NEAR(FisherInformation(o, camera, p), 2.0 * std::log(1.0 + full), 1e-12);
  o.criterion = FisherCriterion::kMinEigenvalue;
  EXPECT_NEAR(FisherInformation(o, camera, p), full, 1e-12);
  o.block = FisherBlock::kPosition;
  EXPECT_NEAR(FisherInformation(o, camera, p), position, 1e-12);
  o.criterion = FisherCriterion::kTrace;
  EXPECT_NEAR(FisherInformation(o, camera, p), 2.0 * position, 1e-12);
}

TEST(FisherInformation, NeverNanAndZeroInsideMinDistance) {
  FisherOptions o;
  const Eigen::Vector3d p(1, 2, 3);
  for (MeasurementModel m : {MeasurementModel::kBearing, MeasurementModel::kRgbd}) {
    for (FisherCriterion c :
         {FisherCriterion::kTrace, FisherCriterion::kLogDet, FisherCriterion::kMinEigenvalue}) {
      o.model = m;
      o.criterion = c;
      EXPECT_EQ(FisherInformation(o, p, p), 0.0);
      EXPECT_EQ(FisherInformation(o, p + Eigen::Vector3d(0, 0, 0.01), p), 0.0);
      EXPECT_EQ(FisherInformation(o, Eigen::Vector3d(NAN, 0, 0), p), 0.0);
      const double far = FisherInformation(o, p + Eigen::Vector3d(3, 0, 0), p);
      EXPECT_TRUE(std::isfinite(far));
      EXPECT_GT(far, 0.0);
    }
  }
}

TEST(RgbdFisher, DepthNoiseFollowsSecVB) {
  FisherOptions o;
  // δz = 1.425e-6 · z² with z, δz in mm: z = 1 m → 1.425 mm; z = 4 m → 22.8 mm.
  EXPECT_NEAR(RgbdDepthStd(o, 1.0), 1.425e-3, 1e-15);
  EXPECT_NEAR(RgbdDepthStd(o, 4.0), 22.8e-3, 1e-14);
}

TEST(RgbdFisher, PositionTraceLookingAtThePoint) {
  FisherOptions o;
  o.model = MeasurementModel::kRgbd;
  o.block = FisherBlock::kPosition;
  const Eigen::Vector3d camera(0.5, -1.0, 2.0), p(3.0, 1.0, 0.0);
  const double d = (p - camera).norm();
  const double dz = RgbdDepthStd(o, d);
  const double f = o.focal_length_px;
  // Looking straight at p: ∂(u,v)/∂p^c = f/d on the image axes, ∂depth/∂p^c = optical axis.
  const double expected = 2.0 * f * f / (d * d * o.pixel_variance) + 1.0 / (dz * dz);
  EXPECT_NEAR(FisherInformation(o, camera, p), expected, 1e-9 * expected);
}

TEST(RgbdFisher, RollInvariantAndRankThree) {
  FisherOptions o;
  o.model = MeasurementModel::kRgbd;
  const Eigen::Vector3d camera(0, 0, 1.5), p(2.0, 1.0, 0.0);
  const Eigen::Matrix3d R = LookAtRotation(camera, p);
  EXPECT_NEAR((R.transpose() * (p - camera)).normalized().z(), 1.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const Matrix6d a = RgbdFisherMatrix(o, R, camera, p);
  const Matrix6d b = RgbdFisherMatrix(o, R * ExpSo3(Eigen::Vector3d(0, 0, 1.1)), camera, p);
  EXPECT_LT((Eigenvalues(a) - Eigenvalues(b)).cwiseAbs().maxCoeff(), 1e-6 * a.norm());
  const Eigen::VectorXd ev = Eigenvalues(a);
  EXPECT_LT(ev.head<3>().cwiseAbs().maxCoeff(), 1e-9 * ev[5]);
  EXPECT_GT(ev[3], 1.0);
}

TEST(LookAtRotation, HandlesVerticalAxis) {
  const Eigen::Matrix3d R = LookAtRotation(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(FisherOptions, ValidationNamesTheField) {
  FisherOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.bearing_sigma = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("bearing_sigma"), std::string::npos);
  o = FisherOptions{};
  o.min_distance = NAN;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_distance"), std::string::npos);
  o = FisherOptions{};
  o.focal_length_px = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("focal_length_px"), std::string::npos);
}

TEST(FisherNames, RoundTrip) {
  for (FisherCriterion c :
       {FisherCriterion::kTrace, FisherCriterion::kLogDet, FisherCriterion::kMinEigenvalue}) {
    EXPECT_EQ(vantage::Parse<FisherCriterion>(vantage::Name(c)), c);
  }
  for (FisherBlock b : {FisherBlock::kFull, FisherBlock::kPosition}) {
    EXPECT_EQ(vantage::Parse<FisherBlock>(vantage::Name(b)), b);
  }
  for (MeasurementModel m : {MeasurementModel::kBearing, MeasurementModel::kRgbd}) {
    EXPECT_EQ(vantage::Parse<MeasurementModel>(vantage::Name(m)), m);
  }
  EXPECT_FALSE(vantage::Parse<FisherCriterion>("det").has_value());
}

// ---- the release's computation (infomation_cal.cpp) ------------------------------------------

// Its J = ∂(p_c/‖p_c‖)/∂p_c · [I, −[p_w]×], here with the bearing derivative from central
// differences and the skew matrix written out.
Eigen::Matrix<double, 3, 6> ReleaseJacobianByDifferences(const Eigen::Vector3d& camera,
                                                         const Eigen::Vector3d& p_w) {
  Eigen::Matrix3d df;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = kStep;
    const Eigen::Vector3d a = p_w - camera + e, b = p_w - camera - e;
    df.col(k) = (a / a.norm() - b / b.norm()) / (2 * kStep);
  }
  Eigen::Matrix3d skew;
  skew << 0, -p_w.z(), p_w.y(), p_w.z(), 0, -p_w.x(), -p_w.y(), p_w.x(), 0;
  Eigen::Matrix<double, 3, 6> j;
  j << df, -df * skew;
  return j;
}

TEST(ReleaseFisher, TraceMatchesTheFiniteDifferenceJacobian) {
  std::mt19937_64 rng(11);
  FisherOptions o;
  o.computation = FisherComputation::kRelease;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d camera = RandomVector(rng, 20.0);
    const Eigen::Vector3d p = camera + RandomVector(rng, 5.0);
    const Eigen::Matrix<double, 3, 6> j = ReleaseJacobianByDifferences(camera, p);
    const double expected = (j.transpose() * j).trace();
    EXPECT_NEAR(FisherInformation(o, camera, p), expected, 1e-6 * expected);
    EXPECT_NEAR(ReleaseFisherMatrix(o, camera, p).trace(), expected, 1e-6 * expected);
  }
}

TEST(ReleaseFisher, EqualsThePaperOnlyAtTheWorldOriginAndGrowsAwayFromIt) {
  // Camera at the world origin: p_w = p_c, ‖(I − uuᵀ)[p_w]×‖²_F / d² = 2, so the trace is the
  // paper's 2/d² + 2. Shifting camera and point together changes the release's value only.
  FisherOptions paper, release;
  release.computation = FisherComputation::kRelease;
  const Eigen::Vector3d offset(3.0, -1.0, 0.5);
  const double d = offset.norm();
  EXPECT_NEAR(FisherInformation(release, Eigen::Vector3d::Zero(), offset), 2 / (d * d) + 2, 1e-12);
  EXPECT_NEAR(FisherInformation(paper, Eigen::Vector3d::Zero(), offset), 2 / (d * d) + 2, 1e-12);
  double last = 0.0;
  for (double shift : {0.0, 10.0, 30.0, 100.0}) {
    const Eigen::Vector3d camera(shift, 0.0, 0.0);
    EXPECT_NEAR(FisherInformation(paper, camera, camera + offset), 2 / (d * d) + 2, 1e-12);
    const double r = FisherInformation(release, camera, camera + offset);
    EXPECT_GT(r, last);
    last = r;
  }
  EXPECT_GT(last, 100.0) << "100 m from the origin the rotational part dominates";
  // The position block drops the rotation: the release equals the paper's 2/d² there.
  release.block = FisherBlock::kPosition;
  EXPECT_NEAR(FisherInformation(release, {100, 0, 0}, Eigen::Vector3d(100, 0, 0) + offset),
              2 / (d * d), 1e-12);
}

TEST(ReleaseFisher, UncertaintyModelAtTheDistanceWhereQzIsIsotropic) {
  // δz = 0.001425·d² = 0.01 makes Q_z = 0.01·I (its off-diagonals vanish): FIM = 100·JᵀJ.
  FisherOptions release, with_q;
  release.computation = FisherComputation::kRelease;
  with_q.computation = FisherComputation::kReleaseUncertainty;
  const double d = std::sqrt(0.01 / 0.001425);
  const Eigen::Vector3d camera(4.0, 2.0, 1.0);
  const Eigen::Vector3d p = camera + d * Eigen::Vector3d(0.6, 0.0, -0.8);
  EXPECT_NEAR(FisherInformation(with_q, camera, p), 100.0 * FisherInformation(release, camera, p),
              1e-9 * FisherInformation(with_q, camera, p));
  // Elsewhere Q_z is not a multiple of I: the two differ.
  const Eigen::Vector3d q = camera + 2 * d * Eigen::Vector3d(0.6, 0.0, -0.8);
  EXPECT_GT(std::abs(FisherInformation(with_q, camera, q) -
                     100.0 * FisherInformation(release, camera, q)),
            1e-3);
  for (FisherComputation c : {FisherComputation::kPaper, FisherComputation::kRelease,
                              FisherComputation::kReleaseUncertainty}) {
    EXPECT_EQ(vantage::Parse<FisherComputation>(vantage::Name(c)), c);
  }
  FisherOptions rgbd_release;
  rgbd_release.model = MeasurementModel::kRgbd;
  rgbd_release.computation = FisherComputation::kRelease;
  std::string why;
  EXPECT_FALSE(rgbd_release.IsValid(&why));
}

}  // namespace
}  // namespace vantage
