#pragma once
// RgbdSlam: a feature-based RGB-D visual SLAM estimator without loop closure (the role
// ORB-SLAM2 plays in the paper's Sec. V runs), driven by the simulator's Frames.
//
// Model. A map point j has a world position p_j^w. A frame observes it as a Feature with a
// pixel u and (optionally) a depth d. With the camera pose T_cw = (R, t) (camera←world),
// p^c = R p_j^w + t and the whitened residual of one observation is
//     r = [ (π(p^c) - u) / σ_p ,  (p^c_z - d) / σ_z(d) ],   σ_z(d) = c_z · d²,
// π the pinhole projection of CameraIntrinsics; the depth row is dropped when d <= 0. σ_p
// and c_z follow the paper's Sec. V-B feature noise: δp² = 0.25 px² (σ_p = 0.5 px) and
// δz = 1.425e-6·z² read as a standard deviation in mm with z in mm (the Kinect model of
// Khoshelham & Elberink that Proença & Gao cite), i.e. σ_z = 1.425e-3·z² in metres.
// Each residual block goes through a Huber loss whose threshold is the χ² gate of its
// dimension (5.991 for 2 rows, 7.815 for 3 rows: 95 %), as ORB-SLAM2 does.
//
// Pipeline per frame (ProcessFrame):
//  1. Association: a Feature matches the map point created from a Feature with the same
//     `match_id` (the simulated descriptor match) if that point, at the predicted pose, is
//     in front of the camera and near the image (`association_margin`). Wrong ids that
//     pass are caught in step 2. A map point is fixed while tracking; its own uncertainty
//     is folded into the residual covariance as Σ(1 + 1/n), n its keyframe observations.
//  2. Tracking: the pose is predicted by constant velocity (optionally on the robot base,
//     using the known change of the gimbal angles, see SlamOptions::base_from_camera), then
//     min Σ ρ(‖r‖²) over the pose only (Ceres, EigenQuaternionManifold + R³), in
//     `tracking_rounds` rounds: after each round every match is χ²-tested at the new pose
//     and only inliers enter the next round. If fewer than `min_inliers` survive, tracking
//     is retried from the last pose (zero motion); if that fails too the estimator is LOST.
//  3. Keyframes: inliers < `keyframe_min_inliers`; or, at least `keyframe_min_interval`
//     frames after the last keyframe, any of: inliers among the points the last keyframe
//     observes < `keyframe_tracked_ratio` × that keyframe's observations; translation >
//     `keyframe_max_translation`; rotation > `keyframe_max_rotation`; at least
//     `keyframe_max_interval` frames since the last keyframe. A keyframe records its
//     inlier observations and creates a map point for every feature with a valid depth
//     whose match_id has no point yet, at T_wc·π⁻¹(u, d) with the ESTIMATED pose.
//  4. Local bundle adjustment at each keyframe: the last `ba_window_size` keyframes and all
//     points they observe are optimised with Ceres (SPARSE_SCHUR, SuiteSparse, points
//     eliminated first); up to `ba_max_fixed_keyframes` older keyframes that observe those
//     points contribute residuals with fixed poses (if none exists, the oldest window
//     keyframe is fixed: the gauge). Afterwards observations failing the χ² gate are removed,
//     points without observations or with an inlier ratio below `cull_min_inlier_ratio`
//     over at least `cull_min_matches` matches are removed.
//  5. Map updates: every insertion, every move of more than `map_update_min_move` since the
//     last reported position, and every removal is queued for TakeMapUpdates().
//
// Not modelled: loop closure, relocalisation (LOST is final — the paper's × markers), real
// descriptor matching / projection search, multi-threading (everything runs synchronously
// inside ProcessFrame, so results are deterministic).
//
// Usage:
//   vantage::SlamOptions options;                   // documented defaults
//   vantage::RgbdSlam slam(options, intrinsics);
//   for (const vantage::Frame& frame : frames) {
//     vantage::StatusOr<vantage::TrackResult> r = slam.ProcessFrame(frame);
//     if (!r.ok()) return r.status();                // bad options or malformed frame
//     for (const auto& u : slam.TakeMapUpdates()) ApplyToInformationMap(u);
//     if (r->status == vantage::TrackStatus::kLost) break;  // the run ends here
//   }
//   std::vector<vantage::StampedPose> trajectory = slam.Trajectory();

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/frame.h"

namespace vantage {

// Stable SLAM map-point id (never reused); the information map's PointId.
using MapPointId = std::uint64_t;

struct SlamOptions {
  // World←camera pose given to the frame that initialises the map (evaluation aligns the
  // trajectories anyway; tests pass the true first pose). ORB-SLAM2 uses the identity.
  Eigen::Isometry3d initial_pose = Eigen::Isometry3d::Identity();

  // --- Sensor model (nominal, ORB-SLAM2's; never the simulator's true noise) ---
  // The extractor's pyramid (must match the Frames' octaves): TUM1.yaml nLevels 8,
  // scaleFactor 1.2. A feature of octave o has σ = scale_factor^o px (Frame::mvLevelSigma2).
  FeaturePyramid pyramid;
  // Virtual stereo baseline b [m]; bf = b·fx (Camera.bf). Kinect v1's projector–camera
  // baseline ≈ 7.5 cm (Khoshelham & Elberink 2012); TUM1.yaml: bf 40 / fx 517.3 = 0.077 m.
  double virtual_baseline = 0.075;
  // A depth is "close" below close_depth_baselines × b (TUM1.yaml ThDepth 40, Tracking.cc
  // mThDepth = bf·ThDepth/fx): 3 m by default.
  double close_depth_baselines = 40.0;

  // --- Initialisation (Tracking::StereoInitialization) ---
  int min_init_features = 500;  // a frame initialises only with more keypoints than this

  // --- Tracking (Tracking::TrackWithMotionModel, TrackLocalMap) ---
  double motion_search_radius = 15.0;  // th of TrackWithMotionModel for RGB-D [px @ level 0]
  int motion_min_matches = 20;         // < this: search again with 2·th; still < this: fail
  int motion_min_inliers = 10;         // TrackWithMotionModel needs nmatchesMap >= 10
  double local_search_radius = 3.0;    // th of SearchLocalPoints for RGB-D (× 2.5 or 4.0)
  int descriptor_max_distance = 100;   // ORBmatcher::TH_HIGH
  double nn_ratio = 0.8;               // SearchLocalPoints: ORBmatcher matcher(0.8)
  double view_cos_limit = 0.5;         // isInFrustum(pMP, 0.5)
  int local_map_neighbours = 10;       // UpdateLocalKeyFrames: GetBestCovisibilityKeyFrames(10)
  int local_map_max_keyframes = 80;    // UpdateLocalKeyFrames stops adding above 80
  int covisibility_min_weight = 15;    // KeyFrame::UpdateConnections: th = 15 shared points
  int min_inliers = 30;                // TrackLocalMap: fewer inliers → LOST
  int tracking_rounds = 4;             // Optimizer::PoseOptimization: 4 rounds …
  int tracking_iterations = 10;        // … of 10 iterations (its[4])
  int tracking_robust_rounds = 3;      // Huber in rounds 0..2, removed at it == 2
  double chi2_mono = 5.991;            // χ²(2) 95 % gate (chi2Mono)
  double chi2_rgbd = 7.815;            // χ²(3) 95 % gate (chi2Stereo)
  // Optional gimbal kinematics for the motion prior (not in ORB-SLAM2, OFF by default): the
  // camera pose relative to the robot base for encoder angles (yaw, pitch). Used only when
  // use_gimbal_prior is true: constant velocity is then applied to the base pose
  // T_wb = T_wc·T_bc⁻¹ and the new frame's T_bc is composed on.
  bool use_gimbal_prior = false;
  std::function<Eigen::Isometry3d(double yaw, double pitch)> base_from_camera;

  // --- Keyframes (Tracking::NeedNewKeyFrame, CreateNewKeyFrame) ---
  double keyframe_tracked_ratio = 0.75;  // thRefRatio (0.4 while the map has < 2 keyframes)
  int keyframe_max_interval = 15;        // mMaxFrames = camera fps (ours: 15 Hz) → c1a
  // [frames] after a keyframe before the local mapper counts as idle again (c1b). Local
  // mapping runs synchronously here (determinism); this stands in for ORB-SLAM2's mapper
  // being busy (mMinFrames = 0 there, the mapper's own run time gives the spacing).
  int keyframe_min_interval = 3;
  int keyframe_close_tracked = 100;   // bNeedToInsertClose: nTrackedClose < 100 …
  int keyframe_close_untracked = 70;  // … && nNonTrackedClose > 70
  int keyframe_min_new_points = 100;  // CreateNewKeyFrame: beyond ThDepth stop after 100 points

  // --- Local mapping (LocalMapping::MapPointCulling, Optimizer::LocalBundleAdjustment) ---
  double cull_min_found_ratio = 0.25;  // found / visible below this → point removed
  int cull_max_observations = 3;       // nThObs (RGB-D): <= this after 2 keyframes → removed
  // Keyframes optimised by local BA: the new one and its best covisible ones (ORB-SLAM2:
  // all covisible; capped here to bound the cost).
  int ba_max_local_keyframes = 5;
  int ba_max_fixed_keyframes = 5;   // keyframes observing local points, held fixed (capped)
  int ba_iterations = 5;            // optimize(5) with Huber …
  int ba_refine_iterations = 10;    // … outliers removed, optimize(10) without it
  double map_update_min_move = 1e-3;  // [m] moves smaller than this are not reported

  // True iff every field is in range; otherwise *error (if non-null) names the field.
  bool IsValid(std::string* error) const;
};

enum class TrackStatus {
  kInitialising,  // no map yet: the frame had too few features with a valid depth
  kOk,            // pose tracked
  kLost,          // tracking lost at this or an earlier frame; no relocalisation
};
const char* TrackStatusName(TrackStatus status);

struct TrackResult {
  TrackStatus status = TrackStatus::kInitialising;
  int frame_index = 0;
  double time = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world←camera estimate (kOk)
  Eigen::Isometry3d predicted_pose = Eigen::Isometry3d::Identity();  // motion prior used
  int num_features = 0;                                              // features in the frame
  int num_matches = 0;  // features associated with a map point before the local-map pose
  int num_inliers = 0;  // matches passing the χ² gate after TrackLocalMap
  bool is_keyframe = false;
  int num_new_points = 0;      // map points created at this keyframe
  int num_moved_points = 0;    // map points whose move was reported after this frame's BA
  int num_removed_points = 0;  // map points culled at this keyframe
  std::vector<MapPointId> tracked_points;  // inlier map points of this frame, ascending
};

struct MapPointUpdate {
  enum class Kind { kInserted, kMoved, kRemoved };
  MapPointId id = 0;
  Kind kind = Kind::kInserted;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world; last position for kRemoved
};
const char* MapPointUpdateKindName(MapPointUpdate::Kind kind);

struct MapPoint {
  MapPointId id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, current estimate
  int num_observations = 0;                            // keyframes observing it
};

struct StampedPose {
  int frame_index = 0;
  double time = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world←camera
};

// Where tracking was lost (the paper's × markers).
struct LostEvent {
  int frame_index = 0;
  double time = 0.0;
  int num_inliers = 0;
  Eigen::Isometry3d last_pose = Eigen::Isometry3d::Identity();  // last tracked pose
};

class RgbdSlam {
 public:
  // Options are validated here; if invalid, every ProcessFrame returns the error.
  RgbdSlam(const SlamOptions& options, const CameraIntrinsics& intrinsics);
  ~RgbdSlam();
  RgbdSlam(const RgbdSlam&) = delete;
  RgbdSlam& operator=(const RgbdSlam&) = delete;
  RgbdSlam(RgbdSlam&&) noexcept;
  RgbdSlam& operator=(RgbdSlam&&) noexcept;

  // Tracks one frame (and runs keyframe insertion + local BA when selected). Non-OK for
  // invalid options or a malformed frame (non-finite values, non-increasing time); the
  // estimator state is then unchanged. After LOST every call returns kLost immediately.
  StatusOr<TrackResult> ProcessFrame(const Frame& frame);

  // Map-point insertions, moves and removals since the last call, in order.
  std::vector<MapPointUpdate> TakeMapUpdates();

  // Current map points, sorted by id.
  std::vector<MapPoint> map_points() const;

  // Tracked frames' poses as ORB-SLAM2 saves them: each frame's pose relative to its
  // reference keyframe composed with that keyframe's current (bundle-adjusted) pose.
  std::vector<StampedPose> Trajectory() const;
  // Tracked frames' poses as they were estimated online (what a planner saw).
  std::vector<StampedPose> OnlineTrajectory() const;
  // Keyframe poses (current estimates).
  std::vector<StampedPose> KeyframePoses() const;

  TrackStatus state() const;
  const std::optional<LostEvent>& lost_event() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
