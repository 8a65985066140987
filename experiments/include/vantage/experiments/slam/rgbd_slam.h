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
  // trajectories anyway; tests pass the true first pose).
  Eigen::Isometry3d initial_pose = Eigen::Isometry3d::Identity();

  // --- Measurement model (paper Sec. V-B) ---
  double pixel_sigma = 0.5;                   // σ_p [px]: δp² = 0.25 px²
  double depth_sigma_coefficient = 1.425e-3;  // c_z [1/m]: σ_z = c_z·z² (1.425e-6·z², mm)

  // --- Tracking ---
  int min_inliers = 30;          // fewer inliers after tracking → LOST (issue 5 default)
  int tracking_rounds = 4;       // optimise / χ²-test rounds (ORB-SLAM2 PoseOptimization)
  int tracking_iterations = 10;  // Levenberg-Marquardt iterations per round
  // A match is a candidate only if its map point, at the predicted pose, lies in front of
  // the camera and projects inside the image grown by this fraction of its size per side
  // (the projection-search gate of a real front end; generous, so a gimbal jerk without the
  // prior keeps its matches).
  double association_margin = 0.5;
  double chi2_threshold_2dof = 5.991;  // 95 % gate of χ²(2), pixel-only observations
  double chi2_threshold_3dof = 7.815;  // 95 % gate of χ²(3), pixel + depth observations
  // Optional gimbal kinematics for the motion prior: the camera pose relative to the robot
  // base for the encoder angles (yaw, pitch) of a Frame. When set, constant velocity is
  // applied to the base pose T_wb = T_wc·T_bc⁻¹ and the new frame's T_bc is composed on, so
  // a commanded gimbal turn does not look like a motion. Empty: constant velocity of the
  // camera itself (ORB-SLAM2).
  std::function<Eigen::Isometry3d(double yaw, double pitch)> base_from_camera;

  // --- Keyframe selection (ORB-SLAM2-like; see the header comment, step 3) ---
  int keyframe_min_inliers = 100;          // fewer tracked points → keyframe (new points needed)
  double keyframe_tracked_ratio = 0.75;    // ORB-SLAM2 thRefRatio for RGB-D
  double keyframe_max_translation = 0.25;  // [m] since the last keyframe
  double keyframe_max_rotation = 0.26;     // [rad] (≈15°) since the last keyframe
  int keyframe_max_interval = 30;          // [frames] (ORB-SLAM2: fps)
  // [frames] the ratio, translation, rotation and interval triggers wait this long after a
  // keyframe (the min-inliers trigger does not). It stands in for ORB-SLAM2's busy local
  // mapper, and keeps a frame-capped feature set whose subset changes every frame (more
  // landmarks visible than max features) from making every frame a keyframe.
  int keyframe_min_interval = 3;

  // --- Local bundle adjustment ---
  int ba_window_size = 5;          // keyframes optimised (including the new one), >= 2
  int ba_max_fixed_keyframes = 2;  // older keyframes contributing fixed-pose residuals
  int ba_max_iterations = 5;       // LM iterations (ORB-SLAM2 local BA: 5 + 10)

  // --- Map maintenance ---
  int cull_min_matches = 5;            // matches before the inlier-ratio test applies
  double cull_min_inlier_ratio = 0.5;  // inliers / matches below this → point removed
  double map_update_min_move = 1e-3;   // [m] moves smaller than this are not reported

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
  int num_matches = 0;  // features associated with an existing map point
  int num_inliers = 0;  // matches passing the χ² gate after tracking
  bool is_keyframe = false;
  int num_new_points = 0;      // map points created at this keyframe
  int num_moved_points = 0;    // map points whose move was reported after this frame's BA
  int num_removed_points = 0;  // map points culled at this keyframe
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
  std::uint64_t match_id = 0;  // descriptor (Feature::match_id) it was created from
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
