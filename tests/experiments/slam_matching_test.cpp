// Mechanism tests of the SLAM front end on hand-made frames: initialisation threshold,
// descriptor gate (TH_HIGH), nearest-neighbour ratio test, the nominal per-octave σ, and
// option / frame validation.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "slam_synthetic_world.h"
#include "vantage/experiments/slam/rgbd_slam.h"

namespace vantage {
namespace {

using slam_test::FlipExactly;
using slam_test::RandomDescriptor;

constexpr double kFramePeriod = 1.0 / 15.0;  // [s]

// A static scene: n points in front of an identity camera (pixels uniform over the image
// with a margin, depth 1–3 m), each with a random descriptor.
struct Scene {
  std::vector<Eigen::Vector3d> points;  // camera = world frame
  std::vector<Descriptor> descriptors;
  std::vector<int> octaves;
};

Scene MakeScene(int n, int octave, std::uint64_t seed) {
  const CameraIntrinsics k;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(40.0, k.width - 40.0), v(40.0, k.height - 40.0),
      d(1.0, 3.0);
  Scene s;
  for (int i = 0; i < n; ++i) {
    s.points.push_back(k.Unproject({u(rng), v(rng)}, d(rng)));
    s.descriptors.push_back(RandomDescriptor(rng));
    s.octaves.push_back(octave);
  }
  return s;
}

Feature Observe(const Scene& s, int i) {
  const CameraIntrinsics k;
  Feature f;
  f.pixel = k.Project(s.points[i]);
  f.depth = s.points[i].z();
  f.octave = s.octaves[i];
  f.descriptor = s.descriptors[i];
  return f;
}

Frame SceneFrame(const Scene& s, int index) {
  Frame frame;
  frame.index = index;
  frame.time = index * kFramePeriod;
  for (int i = 0; i < static_cast<int>(s.points.size()); ++i) frame.features.push_back(Observe(s, i));
  return frame;
}

// Map point id of each scene point after initialisation, found by position (noise-free).
std::map<int, MapPointId> PointIds(const RgbdSlam& slam, const Scene& s) {
  std::map<int, MapPointId> ids;
  for (const MapPoint& p : slam.map_points()) {
    for (int i = 0; i < static_cast<int>(s.points.size()); ++i) {
      if ((p.position - s.points[i]).norm() < 1e-9) ids[i] = p.id;
    }
  }
  return ids;
}

bool Tracked(const TrackResult& r, MapPointId id) {
  return std::binary_search(r.tracked_points.begin(), r.tracked_points.end(), id);
}

TEST(SlamMatching, InitialisesOnlyWithMoreThan500Keypoints) {
  const Scene scene = MakeScene(501, 0, 1);
  RgbdSlam slam(SlamOptions{}, CameraIntrinsics{});
  Frame small = SceneFrame(scene, 0);
  small.features.pop_back();  // exactly 500
  StatusOr<TrackResult> r = slam.ProcessFrame(small);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, TrackStatus::kInitialising);
  EXPECT_TRUE(slam.map_points().empty());
  EXPECT_TRUE(slam.TakeMapUpdates().empty());
  // 501 keypoints, of which only some have depth: initialises with a point per depth.
  Frame enough = SceneFrame(scene, 1);
  for (int i = 0; i < 200; ++i) enough.features[i].depth = 0.0;
  r = slam.ProcessFrame(enough);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, TrackStatus::kOk);
  EXPECT_EQ(r->num_new_points, 301);
  EXPECT_EQ(slam.map_points().size(), 301u);
}

TEST(SlamMatching, DescriptorsBeyondThHighNeverMatch) {
  const Scene scene = MakeScene(600, 0, 2);
  RgbdSlam slam(SlamOptions{}, CameraIntrinsics{});
  ASSERT_EQ(slam.ProcessFrame(SceneFrame(scene, 0))->status, TrackStatus::kOk);
  const std::map<int, MapPointId> ids = PointIds(slam, scene);
  ASSERT_EQ(ids.size(), 600u);
  std::mt19937_64 rng(3);
  Frame next = SceneFrame(scene, 1);
  for (int i = 0; i < 100; ++i) next.features[i].descriptor = FlipExactly(scene.descriptors[i], 101, rng);
  for (int i = 100; i < 200; ++i) next.features[i].descriptor = FlipExactly(scene.descriptors[i], 100, rng);
  StatusOr<TrackResult> r = slam.ProcessFrame(next);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->status, TrackStatus::kOk);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(Tracked(*r, ids.at(i))) << "distance 101 matched, point " << i;
  for (int i = 100; i < 200; ++i) EXPECT_TRUE(Tracked(*r, ids.at(i))) << "distance 100 missed, point " << i;
  EXPECT_EQ(r->num_inliers, 500);
}

TEST(SlamMatching, RatioTestRejectsAmbiguousCandidatesOnTheSameLevel) {
  // Points 0..99 are not seen in frame 1, so in frame 2 they are found only by the local-map
  // search (the last frame has no match for them). There, each has two candidate keypoints
  // on the same level ±1 px from its projection: at Hamming distance 20 and 24 (20 > 0.8·24:
  // ambiguous, rejected) for points 0..49, and 20 and 40 (accepted) for points 50..99.
  const Scene scene = MakeScene(700, 1, 4);
  RgbdSlam slam(SlamOptions{}, CameraIntrinsics{});
  ASSERT_EQ(slam.ProcessFrame(SceneFrame(scene, 0))->status, TrackStatus::kOk);
  const std::map<int, MapPointId> ids = PointIds(slam, scene);
  ASSERT_EQ(ids.size(), 700u);
  Frame without = SceneFrame(scene, 1);
  without.features.erase(without.features.begin(), without.features.begin() + 100);
  StatusOr<TrackResult> r1 = slam.ProcessFrame(without);
  ASSERT_TRUE(r1.ok());
  ASSERT_EQ(r1->status, TrackStatus::kOk);
  ASSERT_FALSE(Tracked(*r1, ids.at(0)));
  std::mt19937_64 rng(5);
  Frame twin = SceneFrame(scene, 2);
  twin.features.erase(twin.features.begin(), twin.features.begin() + 100);
  for (int i = 0; i < 100; ++i) {
    Feature a = Observe(scene, i);
    Feature b = a;
    a.pixel.x() -= 1.0;
    b.pixel.x() += 1.0;
    a.descriptor = FlipExactly(scene.descriptors[i], 20, rng);
    b.descriptor = FlipExactly(scene.descriptors[i], i < 50 ? 24 : 40, rng);
    twin.features.push_back(a);
    twin.features.push_back(b);
  }
  StatusOr<TrackResult> r2 = slam.ProcessFrame(twin);
  ASSERT_TRUE(r2.ok());
  ASSERT_EQ(r2->status, TrackStatus::kOk);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(Tracked(*r2, ids.at(i))) << "ambiguous point " << i;
  for (int i = 50; i < 100; ++i) EXPECT_TRUE(Tracked(*r2, ids.at(i))) << "clear point " << i;
  for (int i = 100; i < 700; ++i) EXPECT_TRUE(Tracked(*r2, ids.at(i))) << "point " << i;
}

// Tracks one frame of the static scene in which points 0..99 are displaced by 3 px along
// u (their virtual right coordinate moves with them): χ² = 2·3²/σ² with σ = 1.2^octave.
int InliersWithDisplacement(int octave) {
  const Scene scene = MakeScene(600, octave, 6);
  SlamOptions options;
  RgbdSlam slam(options, CameraIntrinsics{});
  EXPECT_EQ(slam.ProcessFrame(SceneFrame(scene, 0))->status, TrackStatus::kOk);
  Frame next = SceneFrame(scene, 1);
  for (int i = 0; i < 100; ++i) next.features[i].pixel.x() += 3.0;
  StatusOr<TrackResult> r = slam.ProcessFrame(next);
  EXPECT_TRUE(r.ok());
  return r.ok() ? r->num_inliers : -1;
}

TEST(SlamMatching, NominalSigmaIsOrbSlam2sPerOctaveSigmaNotTheSensorNoise) {
  // Level 0: σ = 1 px, χ² = 18 > 7.815 → the 100 displaced points are outliers. Level 3:
  // σ² = 1.2⁶ = 2.986 px², χ² = 6.03 < 7.815 → inliers. Nothing about the renderer's noise
  // reaches the estimator (SlamOptions has no such field); only the octave decides.
  EXPECT_EQ(InliersWithDisplacement(0), 500);
  EXPECT_EQ(InliersWithDisplacement(3), 600);
  const FeaturePyramid pyramid = SlamOptions{}.pyramid;  // TUM1.yaml: 8 levels, 1.2
  EXPECT_EQ(pyramid.levels, 8);
  EXPECT_DOUBLE_EQ(pyramid.scale_factor, 1.2);
}

TEST(SlamMatching, InvalidOptionsNameTheField) {
  struct Case {
    const char* field;
    // The message: the key's range where a key sets the field, else the field's rule.
    const char* expected;
    std::function<void(SlamOptions&)> corrupt;
  };
  const std::vector<Case> cases = {
      {"pyramid.levels",
       "SlamOptions.pyramid.levels must be >= 1",
       [](SlamOptions& o) { o.pyramid.levels = 0; }},
      {"pyramid.scale_factor",
       "SlamOptions.pyramid.scale_factor must be finite and > 1",
       [](SlamOptions& o) { o.pyramid.scale_factor = 1.0; }},
      {"virtual_baseline",
       "key 'slam.virtual_baseline' = 0 is out of range [0.001, 10]",
       [](SlamOptions& o) { o.virtual_baseline = 0.0; }},
      {"close_depth_baselines",
       "SlamOptions.close_depth_baselines must be finite and > 0",
       [](SlamOptions& o) { o.close_depth_baselines = NAN; }},
      {"min_init_features",
       "key 'slam.min_init_features' = -1 is out of range [0, 100000]",
       [](SlamOptions& o) { o.min_init_features = -1; }},
      {"motion_search_radius",
       "SlamOptions.motion_search_radius must be finite and > 0",
       [](SlamOptions& o) { o.motion_search_radius = -1.0; }},
      {"motion_min_matches",
       "SlamOptions.motion_min_matches must be >= 0",
       [](SlamOptions& o) { o.motion_min_matches = -1; }},
      {"motion_min_inliers",
       "SlamOptions.motion_min_inliers must be >= 3",
       [](SlamOptions& o) { o.motion_min_inliers = 2; }},
      {"local_search_radius",
       "SlamOptions.local_search_radius must be finite and > 0",
       [](SlamOptions& o) { o.local_search_radius = 0.0; }},
      {"descriptor_max_distance",
       "SlamOptions.descriptor_max_distance must be in [0, 256]",
       [](SlamOptions& o) { o.descriptor_max_distance = 257; }},
      {"nn_ratio",
       "SlamOptions.nn_ratio must be in [0, 1]",
       [](SlamOptions& o) { o.nn_ratio = 1.5; }},
      {"view_cos_limit",
       "SlamOptions.view_cos_limit must be in [-1, 1]",
       [](SlamOptions& o) { o.view_cos_limit = 2.0; }},
      {"local_map_neighbours",
       "SlamOptions.local_map_neighbours must be >= 0",
       [](SlamOptions& o) { o.local_map_neighbours = -1; }},
      {"local_map_max_keyframes",
       "SlamOptions.local_map_max_keyframes must be >= 1",
       [](SlamOptions& o) { o.local_map_max_keyframes = 0; }},
      {"covisibility_min_weight",
       "SlamOptions.covisibility_min_weight must be >= 1",
       [](SlamOptions& o) { o.covisibility_min_weight = 0; }},
      {"min_inliers",
       "key 'slam.min_inliers' = 2 is out of range [3, 10000]",
       [](SlamOptions& o) { o.min_inliers = 2; }},
      {"tracking_rounds",
       "SlamOptions.tracking_rounds must be >= 1",
       [](SlamOptions& o) { o.tracking_rounds = 0; }},
      {"tracking_iterations",
       "SlamOptions.tracking_iterations must be >= 1",
       [](SlamOptions& o) { o.tracking_iterations = 0; }},
      {"tracking_robust_rounds",
       "SlamOptions.tracking_robust_rounds must be >= 0",
       [](SlamOptions& o) { o.tracking_robust_rounds = -1; }},
      {"chi2_mono",
       "SlamOptions.chi2_mono must be finite and > 0",
       [](SlamOptions& o) { o.chi2_mono = -1.0; }},
      {"chi2_rgbd",
       "SlamOptions.chi2_rgbd must be finite and > 0",
       [](SlamOptions& o) { o.chi2_rgbd = 0.0; }},
      {"keyframe_tracked_ratio",
       "SlamOptions.keyframe_tracked_ratio must be in [0, 1]",
       [](SlamOptions& o) { o.keyframe_tracked_ratio = 1.5; }},
      {"keyframe_max_interval",
       "key 'slam.keyframe_max_interval' = 0 is out of range [1, 100000]",
       [](SlamOptions& o) { o.keyframe_max_interval = 0; }},
      {"keyframe_min_interval",
       "key 'slam.keyframe_min_interval' = -1 is out of range [0, 1000]",
       [](SlamOptions& o) { o.keyframe_min_interval = -1; }},
      {"keyframe_close_tracked",
       "SlamOptions.keyframe_close_tracked must be >= 0",
       [](SlamOptions& o) { o.keyframe_close_tracked = -1; }},
      {"keyframe_close_untracked",
       "SlamOptions.keyframe_close_untracked must be >= 0",
       [](SlamOptions& o) { o.keyframe_close_untracked = -1; }},
      {"keyframe_min_new_points",
       "SlamOptions.keyframe_min_new_points must be >= 0",
       [](SlamOptions& o) { o.keyframe_min_new_points = -1; }},
      {"cull_min_found_ratio",
       "SlamOptions.cull_min_found_ratio must be in [0, 1]",
       [](SlamOptions& o) { o.cull_min_found_ratio = -0.1; }},
      {"cull_max_observations",
       "SlamOptions.cull_max_observations must be >= 0",
       [](SlamOptions& o) { o.cull_max_observations = -1; }},
      {"ba_max_local_keyframes",
       "key 'slam.ba_max_local_keyframes' = 0 is out of range [1, 1000]",
       [](SlamOptions& o) { o.ba_max_local_keyframes = 0; }},
      {"ba_max_fixed_keyframes",
       "SlamOptions.ba_max_fixed_keyframes must be >= 0",
       [](SlamOptions& o) { o.ba_max_fixed_keyframes = -1; }},
      {"ba_iterations",
       "SlamOptions.ba_iterations must be >= 1",
       [](SlamOptions& o) { o.ba_iterations = 0; }},
      {"ba_refine_iterations",
       "SlamOptions.ba_refine_iterations must be >= 0",
       [](SlamOptions& o) { o.ba_refine_iterations = -1; }},
      {"map_update_min_move",
       "SlamOptions.map_update_min_move must be finite and >= 0",
       [](SlamOptions& o) { o.map_update_min_move = -1.0; }},
      {"initial_pose",
       "SlamOptions.initial_pose must be a rigid transform (‖RᵀR−I‖ <= 1e-6, det R > 0)",
       [](SlamOptions& o) { o.initial_pose.linear() *= 2.0; }},
  };
  std::string error;
  EXPECT_TRUE(SlamOptions{}.IsValid(&error)) << error;
  for (const Case& c : cases) {
    SlamOptions options;
    c.corrupt(options);
    error.clear();
    EXPECT_FALSE(options.IsValid(&error)) << c.field;
    EXPECT_EQ(error, c.expected) << c.field;
    RgbdSlam slam(options, CameraIntrinsics{});
    StatusOr<TrackResult> r = slam.ProcessFrame(Frame{});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.field), std::string::npos);
  }
  CameraIntrinsics bad_camera;
  bad_camera.fx = 0.0;
  RgbdSlam slam(SlamOptions{}, bad_camera);
  StatusOr<TrackResult> r = slam.ProcessFrame(Frame{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("CameraIntrinsics"), std::string::npos);
}

TEST(SlamMatching, MalformedFramesAreRejectedWithoutChangingState) {
  const Scene scene = MakeScene(600, 0, 7);
  RgbdSlam slam(SlamOptions{}, CameraIntrinsics{});
  ASSERT_TRUE(slam.ProcessFrame(SceneFrame(scene, 0)).ok());
  const std::size_t points = slam.map_points().size();

  Frame nan_pixel = SceneFrame(scene, 1);
  nan_pixel.features[7].pixel.x() = NAN;
  StatusOr<TrackResult> r = slam.ProcessFrame(nan_pixel);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("frame 1: feature 7"), std::string::npos) << r.status().message();

  Frame bad_octave = SceneFrame(scene, 1);
  bad_octave.features[3].octave = 8;
  r = slam.ProcessFrame(bad_octave);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("feature 3 has octave 8"), std::string::npos) << r.status().message();

  Frame stale = SceneFrame(scene, 1);
  stale.time = 0.0;
  r = slam.ProcessFrame(stale);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("does not increase"), std::string::npos);

  EXPECT_EQ(slam.map_points().size(), points);
  EXPECT_EQ(slam.Trajectory().size(), 1u);
  r = slam.ProcessFrame(SceneFrame(scene, 1));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, TrackStatus::kOk);
}

}  // namespace
}  // namespace vantage
