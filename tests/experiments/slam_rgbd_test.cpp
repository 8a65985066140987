// Tests of the RGB-D SLAM estimator against a synthetic world with known ground truth.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "slam_synthetic_world.h"
#include "vantage/experiments/slam/rgbd_slam.h"

namespace vantage {
namespace {

using slam_test::CameraPose;
using slam_test::ForwardDrive;
using slam_test::GroundPatch;
using slam_test::MakeGroundLandmarks;
using slam_test::RenderNoise;
using slam_test::RenderRun;
using slam_test::SyntheticRun;

constexpr double kFramePeriod = 1.0 / 15.0;   // [s], 15 Hz
constexpr double kStep = 1.0 * kFramePeriod;  // [m], 1 m/s
constexpr double kHeight = 1.0;               // [m] camera above ground
constexpr double kPitch = 0.5;                // [rad] looking down at the ground
constexpr double kRichDensity = 20.0;         // [1/m²] → ~600 features per frame
constexpr double kSparseDensity = 2.0;        // [1/m²] → ~80 features per frame
constexpr double kJitter = 0.15;              // [m] ground roughness

RenderNoise PaperNoise() {
  RenderNoise n;
  n.pixel_sigma = 0.5;                   // δp² = 0.25 px²
  n.depth_sigma_coefficient = 1.425e-3;  // 1.425e-6·z² [mm] → 1.425e-3·z² [m]
  return n;
}

struct RunOutput {
  std::vector<TrackResult> results;
  std::vector<MapPointUpdate> updates;
  std::vector<StampedPose> trajectory;
  std::vector<MapPoint> map_points;
};

RunOutput RunSlam(const SyntheticRun& run, SlamOptions options) {
  options.initial_pose = run.true_poses.front();
  RgbdSlam slam(options, CameraIntrinsics{});
  RunOutput out;
  for (const Frame& frame : run.frames) {
    StatusOr<TrackResult> r = slam.ProcessFrame(frame);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    if (!r.ok()) break;
    out.results.push_back(*r);
    for (const MapPointUpdate& u : slam.TakeMapUpdates()) out.updates.push_back(u);
  }
  out.trajectory = slam.Trajectory();
  out.map_points = slam.map_points();
  return out;
}

double PositionRmse(const std::vector<StampedPose>& estimate, const SyntheticRun& run) {
  double sum = 0.0;
  for (const StampedPose& p : estimate) {
    sum += (p.pose.translation() - run.true_poses[p.frame_index].translation()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(estimate.size()));
}

std::vector<Eigen::Vector3d> UniformWorld(double density, std::uint64_t seed) {
  return MakeGroundLandmarks({{-2.0, 16.0, -9.0, 9.0, density}}, kJitter, seed);
}

int CountOk(const RunOutput& out) {
  int ok = 0;
  for (const TrackResult& r : out.results) ok += r.status == TrackStatus::kOk;
  return ok;
}

TEST(RgbdSlam, NoiseFreeFramesGiveNearZeroError) {
  const auto landmarks = UniformWorld(kRichDensity, 1);
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(45, kStep, kHeight, kPitch),
                RenderNoise{}, kFramePeriod, 2);
  const RunOutput out = RunSlam(run, SlamOptions{});
  ASSERT_EQ(CountOk(out), 45);
  int keyframes = 0;
  for (const TrackResult& r : out.results) keyframes += r.is_keyframe;
  EXPECT_GE(keyframes, 3);  // bundle adjustment ran
  double max_translation = 0.0;
  double max_rotation = 0.0;
  for (const TrackResult& r : out.results) {
    const Eigen::Isometry3d& truth = run.true_poses[r.frame_index];
    max_translation =
        std::max(max_translation, (r.pose.translation() - truth.translation()).norm());
    max_rotation = std::max(
        max_rotation, Eigen::AngleAxisd(truth.rotation().transpose() * r.pose.rotation()).angle());
  }
  EXPECT_LT(max_translation, 1e-6);
  EXPECT_LT(max_rotation, 1e-6);
  EXPECT_LT(PositionRmse(out.trajectory, run), 1e-6);
}

TEST(RgbdSlam, ApeIsSmallOnRichWorldAndGrowsWhenDensityFalls) {
  const auto poses = ForwardDrive(90, kStep, kHeight, kPitch);
  const SyntheticRun rich = RenderRun(UniformWorld(kRichDensity, 3), CameraIntrinsics{}, poses,
                                      PaperNoise(), kFramePeriod, 4);
  const SyntheticRun sparse = RenderRun(UniformWorld(kSparseDensity, 3), CameraIntrinsics{}, poses,
                                        PaperNoise(), kFramePeriod, 4);
  const RunOutput rich_out = RunSlam(rich, SlamOptions{});
  const RunOutput sparse_out = RunSlam(sparse, SlamOptions{});
  ASSERT_EQ(CountOk(rich_out), 90);
  ASSERT_EQ(CountOk(sparse_out), 90);
  const double rich_rmse = PositionRmse(rich_out.trajectory, rich);
  const double sparse_rmse = PositionRmse(sparse_out.trajectory, sparse);
  RecordProperty("rich_rmse_m", std::to_string(rich_rmse));
  RecordProperty("sparse_rmse_m", std::to_string(sparse_rmse));
  EXPECT_GT(rich_rmse, 0.0);
  EXPECT_LT(rich_rmse, 0.02);  // 6 m drive: centimetre-level drift at most
  EXPECT_GT(sparse_rmse, 1.5 * rich_rmse) << "rich " << rich_rmse << " sparse " << sparse_rmse;
}

TEST(RgbdSlam, CameraSeeingFewFeaturesGetsLost) {
  // Grass up to x = 3 m, then "water" with a handful of landmarks.
  const auto landmarks = MakeGroundLandmarks(
      {{-2.0, 3.0, -9.0, 9.0, kRichDensity}, {3.0, 30.0, -9.0, 9.0, 0.3}}, kJitter, 5);
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(120, kStep, kHeight, kPitch),
                PaperNoise(), kFramePeriod, 6);
  SlamOptions options;
  options.initial_pose = run.true_poses.front();
  RgbdSlam slam(options, CameraIntrinsics{});
  std::optional<int> lost_at;
  for (const Frame& frame : run.frames) {
    StatusOr<TrackResult> r = slam.ProcessFrame(frame);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    if (r->status == TrackStatus::kLost && !lost_at) {
      lost_at = frame.index;
      EXPECT_LT(r->num_inliers, options.min_inliers);
    }
    if (lost_at) {
      EXPECT_EQ(r->status, TrackStatus::kLost);  // no relocalisation
    }
  }
  ASSERT_TRUE(lost_at.has_value());
  ASSERT_TRUE(slam.lost_event().has_value());
  EXPECT_EQ(slam.lost_event()->frame_index, *lost_at);
  EXPECT_DOUBLE_EQ(slam.lost_event()->time, run.frames[*lost_at].time);
  EXPECT_EQ(slam.state(), TrackStatus::kLost);
  // Lost only once the rich ground has left the view (the near edge of the footprint is
  // ~0.9 m ahead of the camera at this height and pitch).
  EXPECT_GT(run.true_poses[*lost_at].translation().x(), 1.5);
  const std::vector<StampedPose> trajectory = slam.Trajectory();
  ASSERT_FALSE(trajectory.empty());
  EXPECT_EQ(trajectory.back().frame_index, *lost_at - 1);
}

TEST(RgbdSlam, FrameWithTooFewFeaturesDoesNotInitialise) {
  const auto landmarks = MakeGroundLandmarks({{-2.0, 16.0, -9.0, 9.0, 0.3}}, kJitter, 7);
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(3, kStep, kHeight, kPitch),
                PaperNoise(), kFramePeriod, 8);
  RgbdSlam slam(SlamOptions{}, CameraIntrinsics{});
  for (const Frame& frame : run.frames) {
    ASSERT_LT(frame.features.size(), 30u);
    StatusOr<TrackResult> r = slam.ProcessFrame(frame);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->status, TrackStatus::kInitialising);
  }
  EXPECT_TRUE(slam.map_points().empty());
  EXPECT_TRUE(slam.TakeMapUpdates().empty());
}

TEST(RgbdSlam, FivePercentWrongAssociationsStillTrack) {
  const auto poses = ForwardDrive(90, kStep, kHeight, kPitch);
  const auto landmarks = UniformWorld(kRichDensity, 9);
  RenderNoise noise = PaperNoise();
  const SyntheticRun clean =
      RenderRun(landmarks, CameraIntrinsics{}, poses, noise, kFramePeriod, 10);
  noise.wrong_association_fraction = 0.05;
  const SyntheticRun wrong =
      RenderRun(landmarks, CameraIntrinsics{}, poses, noise, kFramePeriod, 10);
  const RunOutput clean_out = RunSlam(clean, SlamOptions{});
  const RunOutput wrong_out = RunSlam(wrong, SlamOptions{});
  ASSERT_EQ(CountOk(wrong_out), 90);
  // The wrong matches are rejected: inliers stay below matches by about the wrong share.
  int matches = 0;
  int inliers = 0;
  for (const TrackResult& r : wrong_out.results) {
    matches += r.num_matches;
    inliers += r.num_inliers;
  }
  EXPECT_LT(inliers, 0.98 * matches);
  EXPECT_GT(inliers, 0.85 * matches);
  int removed = 0;
  for (const MapPointUpdate& u : wrong_out.updates)
    removed += u.kind == MapPointUpdate::Kind::kRemoved;
  EXPECT_GT(removed, 0);  // points created from wrong associations are culled
  const double clean_rmse = PositionRmse(clean_out.trajectory, clean);
  const double wrong_rmse = PositionRmse(wrong_out.trajectory, wrong);
  EXPECT_LT(wrong_rmse, 2.0 * clean_rmse + 0.005) << "clean " << clean_rmse;
}

TEST(RgbdSlam, MapUpdateStreamReplaysToTheMap) {
  const auto landmarks = UniformWorld(kRichDensity, 11);
  RenderNoise noise = PaperNoise();
  noise.wrong_association_fraction = 0.05;
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(60, kStep, kHeight, kPitch), noise,
                kFramePeriod, 12);
  SlamOptions options;
  options.initial_pose = run.true_poses.front();
  RgbdSlam slam(options, CameraIntrinsics{});
  std::map<MapPointId, Eigen::Vector3d> replay;
  std::set<MapPointId> ever_inserted;
  int moves = 0;
  int removals = 0;
  for (const Frame& frame : run.frames) {
    StatusOr<TrackResult> r = slam.ProcessFrame(frame);
    ASSERT_TRUE(r.ok());
    int frame_moves = 0;
    for (const MapPointUpdate& u : slam.TakeMapUpdates()) {
      switch (u.kind) {
        case MapPointUpdate::Kind::kInserted:
          EXPECT_TRUE(ever_inserted.insert(u.id).second) << "id inserted twice: " << u.id;
          replay[u.id] = u.position;
          break;
        case MapPointUpdate::Kind::kMoved:
          ASSERT_TRUE(replay.count(u.id)) << "move of unknown id " << u.id;
          EXPECT_GT((replay[u.id] - u.position).norm(), options.map_update_min_move);
          replay[u.id] = u.position;
          ++frame_moves;
          break;
        case MapPointUpdate::Kind::kRemoved:
          ASSERT_TRUE(replay.count(u.id)) << "removal of unknown id " << u.id;
          replay.erase(u.id);
          ++removals;
          break;
      }
    }
    EXPECT_EQ(frame_moves, r->num_moved_points);
    if (frame_moves > 0) {
      EXPECT_TRUE(r->is_keyframe);  // only BA moves points
    }
    moves += frame_moves;
  }
  EXPECT_GT(moves, 0);
  EXPECT_GT(removals, 0);
  const std::vector<MapPoint> points = slam.map_points();
  ASSERT_EQ(points.size(), replay.size());
  for (const MapPoint& p : points) {
    ASSERT_TRUE(replay.count(p.id));
    EXPECT_LE((replay[p.id] - p.position).norm(), options.map_update_min_move + 1e-12);
    EXPECT_GE(p.num_observations, 1);
  }
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_LT(points[i - 1].id, points[i].id);
}

TEST(RgbdSlam, BundleAdjustmentImprovesTheMap) {
  // Map points are born from noisy depth at the estimated pose; local BA fuses later
  // observations, so the surviving points end closer to their landmarks than at birth.
  const auto landmarks = UniformWorld(kRichDensity, 13);
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(60, kStep, kHeight, kPitch),
                PaperNoise(), kFramePeriod, 14);
  const RunOutput out = RunSlam(run, SlamOptions{});
  std::map<MapPointId, Eigen::Vector3d> born;
  for (const MapPointUpdate& u : out.updates) {
    if (u.kind == MapPointUpdate::Kind::kInserted) born[u.id] = u.position;
  }
  double born_error = 0.0;
  double final_error = 0.0;
  int counted = 0;
  for (const MapPoint& p : out.map_points) {
    if (p.num_observations < 3) continue;  // only points BA could refine
    const Eigen::Vector3d& truth = landmarks[p.match_id];
    born_error += (born.at(p.id) - truth).squaredNorm();
    final_error += (p.position - truth).squaredNorm();
    ++counted;
  }
  ASSERT_GT(counted, 100);
  EXPECT_LT(final_error, 0.8 * born_error) << "born " << std::sqrt(born_error / counted)
                                           << " final " << std::sqrt(final_error / counted);
}

TEST(RgbdSlam, KeyframesFollowTheTranslationAndIntervalCriteria) {
  const auto landmarks = UniformWorld(kRichDensity, 21);
  SlamOptions o;
  o.keyframe_min_inliers = 0;  // only translation and the intervals can trigger
  o.keyframe_tracked_ratio = 0.0;
  o.keyframe_max_rotation = 1e9;
  o.keyframe_max_translation = 0.05;  // < one 1 m/s step: min_interval must hold it back
  o.keyframe_max_interval = 4;
  o.keyframe_min_interval = 2;
  for (const double speed_scale : {1.0, 0.1}) {  // 0.1: the max interval decides
    const SyntheticRun scaled = RenderRun(landmarks, CameraIntrinsics{},
                                          ForwardDrive(60, kStep * speed_scale, kHeight, kPitch),
                                          RenderNoise{}, kFramePeriod, 22);
    const RunOutput out = RunSlam(scaled, o);
    ASSERT_EQ(CountOk(out), 60);
    int last_kf = 0;
    for (std::size_t i = 1; i < out.results.size(); ++i) {
      const double moved =
          (out.results[i].pose.translation() - out.results[last_kf].pose.translation()).norm();
      const int since = static_cast<int>(i) - last_kf;
      const bool expected =
          since >= o.keyframe_min_interval &&
          (moved > o.keyframe_max_translation || since >= o.keyframe_max_interval);
      EXPECT_EQ(out.results[i].is_keyframe, expected) << "frame " << i << " moved " << moved;
      if (out.results[i].is_keyframe) last_kf = static_cast<int>(i);
    }
  }
}

TEST(RgbdSlam, SameInputGivesBitIdenticalTrajectory) {
  const auto landmarks = UniformWorld(kRichDensity, 15);
  RenderNoise noise = PaperNoise();
  noise.wrong_association_fraction = 0.05;
  const SyntheticRun run =
      RenderRun(landmarks, CameraIntrinsics{}, ForwardDrive(40, kStep, kHeight, kPitch), noise,
                kFramePeriod, 16);
  const RunOutput a = RunSlam(run, SlamOptions{});
  const RunOutput b = RunSlam(run, SlamOptions{});
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(std::memcmp(a.trajectory[i].pose.matrix().data(),
                          b.trajectory[i].pose.matrix().data(), 16 * sizeof(double)),
              0)
        << "frame " << i;
  }
  ASSERT_EQ(a.updates.size(), b.updates.size());
  for (std::size_t i = 0; i < a.updates.size(); ++i) {
    EXPECT_EQ(a.updates[i].id, b.updates[i].id);
    EXPECT_EQ(a.updates[i].kind, b.updates[i].kind);
    EXPECT_EQ(
        std::memcmp(a.updates[i].position.data(), b.updates[i].position.data(), 3 * sizeof(double)),
        0);
  }
}

TEST(RgbdSlam, GimbalPriorPredictsCommandedTurns) {
  // The base drives straight; the gimbal yaw jumps by ±0.25 rad every 10 frames. With the
  // gimbal kinematics the constant-velocity prediction absorbs the turn.
  const Eigen::Vector3d mount(0.1, 0.0, 0.5);  // camera centre in the base frame [m]
  auto base_from_camera = [mount](double yaw, double pitch) {
    Eigen::Isometry3d t = CameraPose(mount, yaw, pitch);
    return t;
  };
  constexpr int kFrames = 60;
  constexpr double kBaseHeight = 0.5;  // [m]
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::pair<double, double>> gimbal;
  for (int i = 0; i < kFrames; ++i) {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(kStep * i, 0.0, kBaseHeight);
    const double yaw = ((i / 10) % 2 == 0 ? 0.25 : -0.25);
    gimbal.emplace_back(yaw, kPitch);
    poses.push_back(base * base_from_camera(yaw, kPitch));
  }
  SyntheticRun run = RenderRun(UniformWorld(kRichDensity, 17), CameraIntrinsics{}, poses,
                               PaperNoise(), kFramePeriod, 18);
  for (int i = 0; i < kFrames; ++i) {
    run.frames[i].gimbal_yaw = gimbal[i].first;
    run.frames[i].gimbal_pitch = gimbal[i].second;
  }
  auto worst_prediction_error = [&](const SlamOptions& options) {
    const RunOutput out = RunSlam(run, options);
    EXPECT_EQ(CountOk(out), kFrames);
    double worst = 0.0;
    for (std::size_t i = 2; i < out.results.size(); ++i) {
      const Eigen::Isometry3d& truth = run.true_poses[out.results[i].frame_index];
      worst = std::max(worst, Eigen::AngleAxisd(truth.rotation().transpose() *
                                                out.results[i].predicted_pose.rotation())
                                  .angle());
    }
    return worst;
  };
  SlamOptions with_prior;
  with_prior.base_from_camera = base_from_camera;
  const double plain = worst_prediction_error(SlamOptions{});
  const double prior = worst_prediction_error(with_prior);
  EXPECT_GT(plain, 0.4);   // a 0.5 rad jump is predicted as no turn (or worse)
  EXPECT_LT(prior, 0.05);  // only the tracking noise of the previous frames remains
}

TEST(RgbdSlam, InvalidOptionsNameTheField) {
  struct Case {
    const char* field;
    std::function<void(SlamOptions&)> corrupt;
  };
  const std::vector<Case> cases = {
      {"pixel_sigma", [](SlamOptions& o) { o.pixel_sigma = 0.0; }},
      {"depth_sigma_coefficient", [](SlamOptions& o) { o.depth_sigma_coefficient = NAN; }},
      {"min_inliers", [](SlamOptions& o) { o.min_inliers = 2; }},
      {"tracking_rounds", [](SlamOptions& o) { o.tracking_rounds = 0; }},
      {"tracking_iterations", [](SlamOptions& o) { o.tracking_iterations = 0; }},
      {"association_margin", [](SlamOptions& o) { o.association_margin = -0.5; }},
      {"chi2_threshold_2dof", [](SlamOptions& o) { o.chi2_threshold_2dof = -1.0; }},
      {"chi2_threshold_3dof", [](SlamOptions& o) { o.chi2_threshold_3dof = 0.0; }},
      {"keyframe_min_inliers", [](SlamOptions& o) { o.keyframe_min_inliers = -1; }},
      {"keyframe_tracked_ratio", [](SlamOptions& o) { o.keyframe_tracked_ratio = 1.5; }},
      {"keyframe_max_translation", [](SlamOptions& o) { o.keyframe_max_translation = 0.0; }},
      {"keyframe_max_rotation", [](SlamOptions& o) { o.keyframe_max_rotation = INFINITY; }},
      {"keyframe_max_interval", [](SlamOptions& o) { o.keyframe_max_interval = 0; }},
      {"keyframe_min_interval", [](SlamOptions& o) { o.keyframe_min_interval = 0; }},
      {"keyframe_min_interval", [](SlamOptions& o) { o.keyframe_min_interval = 31; }},
      {"ba_window_size", [](SlamOptions& o) { o.ba_window_size = 1; }},
      {"ba_max_fixed_keyframes", [](SlamOptions& o) { o.ba_max_fixed_keyframes = -1; }},
      {"ba_max_iterations", [](SlamOptions& o) { o.ba_max_iterations = 0; }},
      {"cull_min_matches", [](SlamOptions& o) { o.cull_min_matches = 0; }},
      {"cull_min_inlier_ratio", [](SlamOptions& o) { o.cull_min_inlier_ratio = -0.1; }},
      {"map_update_min_move", [](SlamOptions& o) { o.map_update_min_move = -1.0; }},
      {"initial_pose", [](SlamOptions& o) { o.initial_pose.linear() *= 2.0; }},
  };
  std::string error;
  EXPECT_TRUE(SlamOptions{}.IsValid(&error)) << error;
  for (const Case& c : cases) {
    SlamOptions options;
    c.corrupt(options);
    error.clear();
    EXPECT_FALSE(options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(std::string("SlamOptions.") + c.field), std::string::npos)
        << c.field << ": " << error;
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

TEST(RgbdSlam, MalformedFramesAreRejectedWithoutChangingState) {
  const SyntheticRun run =
      RenderRun(UniformWorld(kRichDensity, 19), CameraIntrinsics{},
                ForwardDrive(3, kStep, kHeight, kPitch), PaperNoise(), kFramePeriod, 20);
  SlamOptions options;
  options.initial_pose = run.true_poses.front();
  RgbdSlam slam(options, CameraIntrinsics{});
  ASSERT_TRUE(slam.ProcessFrame(run.frames[0]).ok());
  const std::size_t points = slam.map_points().size();

  Frame nan_pixel = run.frames[1];
  nan_pixel.features[7].pixel.x() = NAN;
  StatusOr<TrackResult> r = slam.ProcessFrame(nan_pixel);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("frame 1: feature 7"), std::string::npos)
      << r.status().message();

  Frame stale = run.frames[1];
  stale.time = run.frames[0].time;
  r = slam.ProcessFrame(stale);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("does not increase"), std::string::npos);

  EXPECT_EQ(slam.map_points().size(), points);
  EXPECT_EQ(slam.Trajectory().size(), 1u);
  r = slam.ProcessFrame(run.frames[1]);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, TrackStatus::kOk);
}

}  // namespace
}  // namespace vantage
