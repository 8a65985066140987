#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "vantage/experiments/sim/gimbal.h"
#include "vantage/experiments/sim/observer.h"

namespace vantage::sim {
namespace {

// Camera at (0, 0, 1) looking along world +x (optical z = world x, x = -world y, y = -world z).
Eigen::Isometry3d ForwardCamera() {
  Eigen::Isometry3d T =
      Gimbal::CameraPose(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), 0.0, 0.0);
  T.translation() = Eigen::Vector3d(0, 0, 1);
  return T;
}

// Detection certain, no noise, no wrong associations.
ObserverOptions Ideal() {
  ObserverOptions o;
  o.distance_half = 1e12;
  o.viewing_angle_exponent = 0.0;
  o.blur_half = 1e12;
  o.pixel_noise_variance = 0.0;
  o.depth_noise_coefficient = 0.0;
  o.wrong_association_fraction = 0.0;
  return o;
}

Landmark FacingCamera(const Eigen::Vector3d& p) {
  Landmark l;
  l.position = p;
  l.normal = (Eigen::Vector3d(0, 0, 1) - p).normalized();
  l.texture = 1.0;
  return l;
}

WorldOptions Empty() {
  WorldOptions o;
  o.grass.density = 0.0;
  o.textureless.density = 0.0;
  o.background = SurfaceClass::kWater;
  return o;
}

TEST(SimObserver, ProjectionAndFrustumAgainstHandComputedCases) {
  WorldOptions wo = Empty();
  wo.fixed_landmarks = {
      FacingCamera({5, -1, 0.5}),          // id 1: p_c = (1, 0.5, 5) → (413.12, 302.52), depth 5
      FacingCamera({5, -3.5, 1}),          // id 2: u = 465.6 * 0.7 + 320 = 645.92 > 640: out
      FacingCamera({5, -3.3, 1}),          // id 3: u = 465.6 * 0.66 + 320 = 627.296: in
      FacingCamera({-5, 0, 1}),            // id 4: behind
      FacingCamera({10.5, 0, 1}),          // id 5: beyond 10 m
      FacingCamera({9.9, 0, 1}),           // id 6: in range, centre pixel
      FacingCamera({5, 0, 1 + 5 * 0.39}),  // id 7: v = 240 - 625.2 * 0.39 = -3.8: out (top)
      FacingCamera({0.2, 0, 1}),           // id 8: closer than min_range: kept without depth
  };
  StatusOr<World> w = World::Create(wo);
  ASSERT_TRUE(w.ok());
  Observer cam(Ideal(), 1);
  const Observation obs = cam.Observe(*w, ForwardCamera(), CameraTwist{}, 0, 0.0);
  std::map<std::uint64_t, Feature> by_id;
  for (const Feature& f : obs.frame.features) by_id[f.match_id] = f;
  ASSERT_EQ(by_id.size(), 4u);
  ASSERT_TRUE(by_id.count(1) && by_id.count(3) && by_id.count(6) && by_id.count(8));
  EXPECT_NEAR(by_id[1].pixel.x(), 465.6 / 5 + 320, 1e-9);
  EXPECT_NEAR(by_id[1].pixel.y(), 625.2 * 0.5 / 5 + 240, 1e-9);
  EXPECT_NEAR(by_id[1].depth, 5.0, 1e-12);
  EXPECT_NEAR(by_id[3].pixel.x(), 465.6 * 3.3 / 5 + 320, 1e-9);
  EXPECT_NEAR((by_id[6].pixel - Eigen::Vector2d(320, 240)).norm(), 0, 1e-9);
  EXPECT_EQ(by_id[8].depth, 0.0);
  EXPECT_EQ(obs.summary.in_frustum, 4);
  EXPECT_EQ(obs.true_ids.size(), 4u);
  EXPECT_EQ(obs.frame.index, 0);
}

TEST(SimObserver, OccludedAndBackFacingLandmarksAreNotSeen) {
  WorldOptions wo = Empty();
  wo.terrain.hills = {{{5, 0}, 2.0, 0.7}};
  Landmark behind_hill = FacingCamera({9.5, 0, 0});
  Landmark beside = FacingCamera({9.5, 5, 0});
  Landmark back_facing = FacingCamera({6, 3, 1});
  back_facing.normal = -back_facing.normal;
  wo.fixed_landmarks = {behind_hill, beside, back_facing};
  StatusOr<World> w = World::Create(wo);
  ASSERT_TRUE(w.ok());
  Observer cam(Ideal(), 1);
  const Observation obs = cam.Observe(*w, ForwardCamera(), CameraTwist{}, 0, 0.0);
  ASSERT_EQ(obs.frame.features.size(), 1u);
  EXPECT_EQ(obs.frame.features[0].match_id, 2u);
  EXPECT_EQ(obs.summary.in_frustum, 3);
  EXPECT_EQ(obs.summary.back_facing, 1);
  EXPECT_EQ(obs.summary.occluded, 1);
}

TEST(SimObserver, BlurMatchesFiniteDifferenceOfTheProjection) {
  ObserverOptions o;
  Observer cam(o, 1);
  const CameraIntrinsics& K = o.intrinsics;
  CameraTwist tw;
  tw.linear = Eigen::Vector3d(0.3, -0.1, 1.0);
  tw.angular = Eigen::Vector3d(0.2, 1.5, -0.4);
  const Eigen::Vector3d p_c(1.2, -0.4, 4.0);
  // Static world point seen from a camera moving with the twist for a small h:
  // p_c(h) = exp(-[w] h) (p_c - v h) to first order.
  const double h = 1e-6;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tw.angular.norm() * h, tw.angular.normalized()).toRotationMatrix();
  const Eigen::Vector3d p_h = R.transpose() * (p_c - tw.linear * h);
  const double pixel_speed = (K.Project(p_h) - K.Project(p_c)).norm() / h;
  EXPECT_NEAR(cam.BlurPixels(p_c, tw), o.exposure_time * pixel_speed, 1e-5);
}

TEST(SimObserver, DetectionProbabilityFactors) {
  ObserverOptions o;
  Observer cam(o, 1);
  EXPECT_DOUBLE_EQ(cam.DetectionProbability(1.0, 0.0, 1.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(cam.DetectionProbability(0.4, 0.0, 1.0, 0.0), 0.4);
  EXPECT_DOUBLE_EQ(cam.DetectionProbability(1.0, o.distance_half, 1.0, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(cam.DetectionProbability(1.0, 0.0, 1.0, o.blur_half), 0.5);
  EXPECT_DOUBLE_EQ(cam.DetectionProbability(1.0, 0.0, 0.0625, 0.0), 0.5);  // 0.0625^0.25
  EXPECT_EQ(cam.DetectionProbability(1.0, 0.0, -0.1, 0.0), 0.0);
  double previous = 2.0;
  for (double blur = 0.0; blur < 40.0; blur += 0.5) {
    const double p = cam.DetectionProbability(0.8, 3.0, 0.6, blur);
    EXPECT_LT(p, previous);
    previous = p;
  }
}

// A grass plane seen by a forward camera pitched 0.3 rad down.
StatusOr<World> GrassPlane() {
  WorldOptions wo;
  wo.seed = 5;
  wo.bounds_min = {-15, -15};
  wo.bounds_max = {15, 15};
  return World::Create(wo);
}

Eigen::Isometry3d PitchedCamera() {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0, 0, 0.3);
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = Eigen::Vector3d(0.1, 0, 0.4);
  return Gimbal::CameraPose(base, mount, 0.0, 0.3);
}

TEST(SimObserver, DetectionsFallMonotonicallyWithAngularRate) {
  StatusOr<World> w = GrassPlane();
  ASSERT_TRUE(w.ok());
  ObserverOptions o;
  o.max_features = 100000;  // count detections, not the budget
  Observer cam(o, 3);
  int previous = std::numeric_limits<int>::max();
  for (double rate : {0.0, 0.25, 0.5, 1.0, 2.0, 4.0}) {
    CameraTwist tw;
    tw.angular = Eigen::Vector3d(0, rate, 0);  // panning (about the image y axis)
    int total = 0;
    for (int frame = 0; frame < 10; ++frame)
      total +=
          static_cast<int>(cam.Observe(*w, PitchedCamera(), tw, frame, 0.0).frame.features.size());
    EXPECT_LT(total, previous) << "rate " << rate;
    previous = total;
  }
}

TEST(SimObserver, BudgetAndBucketingSpreadFeaturesOverTheImage) {
  StatusOr<World> w = GrassPlane();
  ASSERT_TRUE(w.ok());
  ObserverOptions all = ObserverOptions{};
  all.max_features = 100000;
  ObserverOptions o;
  o.max_features = 200;
  // Same seed and frame: the detection draws happen before the budget, so `everything` holds
  // exactly the detections the budgeted frame chose from.
  const Observation everything = Observer(all, 3).Observe(*w, PitchedCamera(), {}, 0, 0.0);
  const Observation obs = Observer(o, 3).Observe(*w, PitchedCamera(), {}, 0, 0.0);
  ASSERT_GT(everything.frame.features.size(), 400u);
  EXPECT_EQ(obs.summary.detected, static_cast<int>(everything.frame.features.size()));
  EXPECT_EQ(obs.frame.features.size(), 200u);
  EXPECT_EQ(obs.summary.kept, 200);
  const double cw = 640.0 / o.bucket_cols, ch = 480.0 / o.bucket_rows;
  auto cell_counts = [&](const Observation& x) {
    std::vector<int> count(o.bucket_cols * o.bucket_rows, 0);
    for (std::uint64_t id : x.true_ids) {
      const Eigen::Vector2d uv =
          o.intrinsics.Project(PitchedCamera().inverse() * w->FindLandmark(id)->position);
      ++count[std::min(int(uv.y() / ch), o.bucket_rows - 1) * o.bucket_cols +
              std::min(int(uv.x() / cw), o.bucket_cols - 1)];
    }
    return count;
  };
  const std::vector<int> detected = cell_counts(everything), kept = cell_counts(obs);
  const int rounds = *std::max_element(kept.begin(), kept.end());
  int nonempty = 0;
  for (std::size_t c = 0; c < kept.size(); ++c) {
    EXPECT_LE(kept[c], detected[c]);
    // Round-robin: a cell is either exhausted or got at least rounds - 1 features.
    EXPECT_GE(kept[c], std::min(detected[c], rounds - 1)) << "cell " << c;
    nonempty += kept[c] > 0;
  }
  EXPECT_GT(nonempty, 10);
}

TEST(SimObserver, NoiseStatisticsAndWrongAssociationFraction) {
  StatusOr<World> w = GrassPlane();
  ASSERT_TRUE(w.ok());
  ObserverOptions o;
  o.wrong_association_fraction = 0.05;
  Observer cam(o, 3);
  const CameraIntrinsics& K = o.intrinsics;
  double sum_px2 = 0.0, sum_z2 = 0.0;
  int n = 0, wrong = 0, wrong_reported = 0;
  for (int frame = 0; frame < 30; ++frame) {
    const Observation obs = cam.Observe(*w, PitchedCamera(), CameraTwist{}, frame, 0.0);
    wrong_reported += obs.summary.wrong_associations;
    for (std::size_t i = 0; i < obs.frame.features.size(); ++i) {
      const Feature& f = obs.frame.features[i];
      wrong += f.match_id != obs.true_ids[i];
      const Eigen::Vector3d p_c =
          PitchedCamera().inverse() * w->FindLandmark(obs.true_ids[i])->position;
      sum_px2 += (f.pixel - K.Project(p_c)).squaredNorm() / 2.0;
      if (f.depth > 0.0) {
        const double s = cam.DepthSigma(p_c.z());
        sum_z2 += (f.depth - p_c.z()) * (f.depth - p_c.z()) / (s * s);
      }
      ++n;
    }
  }
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(sum_px2 / n, 0.25, 0.02);  // per-axis variance δp^2
  EXPECT_NEAR(sum_z2 / n, 1.0, 0.08);    // normalised depth error
  EXPECT_EQ(wrong, wrong_reported);
  EXPECT_NEAR(static_cast<double>(wrong) / n, 0.05, 4 * std::sqrt(0.05 * 0.95 / n));
  // The paper's depth model: 1.425e-6 z^2 with z, sigma in mm.
  EXPECT_NEAR(cam.DepthSigma(5.0) * 1000.0, 1.425e-6 * 5000.0 * 5000.0, 1e-9);
}

TEST(SimObserver, FrameDependsOnlyOnSeedAndIndex) {
  StatusOr<World> w = GrassPlane();
  ASSERT_TRUE(w.ok());
  Observer a(ObserverOptions{}, 7), b(ObserverOptions{}, 7), c(ObserverOptions{}, 8);
  for (int i = 0; i < 4; ++i) a.Observe(*w, PitchedCamera(), CameraTwist{}, i, 0.0);
  const Observation x = a.Observe(*w, PitchedCamera(), CameraTwist{}, 9, 0.6);
  const Observation y = b.Observe(*w, PitchedCamera(), CameraTwist{}, 9, 0.6);
  const Observation z = c.Observe(*w, PitchedCamera(), CameraTwist{}, 9, 0.6);
  ASSERT_EQ(x.frame.features.size(), y.frame.features.size());
  for (std::size_t i = 0; i < x.frame.features.size(); ++i) {
    EXPECT_EQ(x.frame.features[i].match_id, y.frame.features[i].match_id);
    EXPECT_EQ(x.frame.features[i].pixel, y.frame.features[i].pixel);
    EXPECT_EQ(x.frame.features[i].depth, y.frame.features[i].depth);
  }
  bool differs = x.frame.features.size() != z.frame.features.size();
  for (std::size_t i = 0; !differs && i < x.frame.features.size(); ++i)
    differs = x.frame.features[i].pixel != z.frame.features[i].pixel;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace vantage::sim

namespace vantage::sim {
namespace {

// Fraction of frame k's detected landmarks that frame k+1 detects again, static camera.
double ReobservedFraction(double repeatability, double* detection_rate) {
  StatusOr<World> w = GrassPlane();
  EXPECT_TRUE(w.ok());
  ObserverOptions o;
  o.max_features = 100000;  // count detections, not the budget
  o.wrong_association_fraction = 0.0;
  o.detection_repeatability = repeatability;
  Observer cam(o, 5);
  int again = 0, total = 0, in_view = 0;
  for (int frame = 0; frame < 20; frame += 2) {
    const Observation a = cam.Observe(*w, PitchedCamera(), {}, frame, 0.0);
    const Observation b = cam.Observe(*w, PitchedCamera(), {}, frame + 1, 0.0);
    std::set<std::uint64_t> seen(b.true_ids.begin(), b.true_ids.end());
    for (std::uint64_t id : a.true_ids) again += seen.count(id) ? 1 : 0;
    total += static_cast<int>(a.true_ids.size());
    in_view += a.summary.in_frustum - a.summary.back_facing;
  }
  *detection_rate = static_cast<double>(total) / in_view;
  return static_cast<double>(again) / total;
}

TEST(SimObserver, RepeatabilityCorrelatesDetectionsWithoutChangingTheirRate) {
  double rate0 = 0.0, rate8 = 0.0, rate1 = 0.0;
  const double independent = ReobservedFraction(0.0, &rate0);
  const double coherent = ReobservedFraction(0.8, &rate8);
  const double fixed = ReobservedFraction(1.0, &rate1);
  // Independent draws: re-detection happens at about the detection rate itself.
  EXPECT_LT(independent, rate0 + 0.1);
  EXPECT_GT(coherent, independent + 0.2);
  EXPECT_NEAR(fixed, 1.0, 1e-12);  // same conditions, same landmarks
  // The marginal detection probability (hence the expected count) does not change.
  EXPECT_NEAR(rate8, rate0, 0.03);
  EXPECT_NEAR(rate1, rate0, 0.03);
}

}  // namespace
}  // namespace vantage::sim
