#pragma once
// slam-check: how far the simulated RGB-D camera + SLAM estimator drift, in the terms published
// visual-odometry evaluations use — relative translation error over path segments of fixed
// length, in % of the distance (the KITTI odometry metric; Geiger et al., CVPR 2012) — for a set
// of fixed camera behaviours on a straight path over rough grass:
//   forward        the default camera (yaw 0, depression = the config's initial pitch),
//   pitched_down   45° depression,
//   backward       looking against the motion (yaw π),
//   yaw_sine       yaw(t) = A sin(ω t) with A ω = 1 rad/s peak rate (A = 0.5 rad, ω = 2 rad/s),
//   half_water     forward, over ground that is water on the right half (y < 0),
//   water_dominated  forward, from 10 m on water everywhere but beyond 1.5 m left of the path.
// No planner runs; the gimbal holds (or sweeps) its command. The SLAM never sees ground truth;
// drift is RPE (translation part, delta `segment` m along the true path, evo's pairing) between
// its trajectory (keyframe-relative, as ORB-SLAM2 saves it) and the true camera poses.
//
//   StatusOr<Config> config = LoadExperimentConfig("", {});
//   SlamCheckOptions options;                       // 100 m, 10 m segments, every case
//   StatusOr<std::vector<SlamCheckResult>> r = RunSlamCheck(*config, options);

#include <cstdint>
#include <string>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/experiments/config.h"

namespace vantage {

struct SlamCheckOptions {
  double length = 100.0;   // [m] straight path along +x
  double segment = 10.0;   // [m] RPE segment length
  std::uint64_t seed = 1;  // sensor noise and vibration (the world has its own seed)
  std::vector<std::string> cases = {"forward",  "pitched_down", "backward",
                                    "yaw_sine", "half_water",   "water_dominated"};
  bool IsValid(std::string* error) const;
};

struct SlamCheckResult {
  std::string name;
  int frames = 0;          // frames rendered
  int tracked_frames = 0;  // frames with a pose (until lost)
  bool lost = false;
  double lost_at = 0.0;        // [m] true distance travelled when tracking was lost
  double mean_features = 0.0;  // keypoints per frame (tracked frames)
  double mean_inliers = 0.0;   // inliers per tracked frame
  int segments = 0;            // RPE pairs
  double drift_mean = 0.0;     // [% of distance] mean segment translation error / segment
  double drift_rmse = 0.0;     // [% of distance] RMSE of the same
  double ape_rmse = 0.0;       // [m] APE translation RMSE after SE(3) alignment
};

// The cases in options.cases ("forward", ...; unknown names are an InvalidArgument error), with
// the camera and SLAM settings of `config` (camera.*, gimbal.*, robot.*, slam.*).
StatusOr<std::vector<SlamCheckResult>> RunSlamCheck(const Config& config,
                                                    const SlamCheckOptions& options);

// One line per case, tab separated, with a header.
std::string FormatSlamCheck(const std::vector<SlamCheckResult>& results);

// sensing-check (issue 14): the same cases, poses and seed through each camera backend
// (camera.model: features, the fast feature-level model, and images, rendered frames through
// OpenCV ORB), so that the feature model can be compared with real detection and matching:
//   StatusOr<std::vector<SensingCheckRow>> r =
//       RunSensingCheck(*config, SlamCheckOptions{}, {"features", "images"});
struct SensingCheckRow {
  std::string backend;  // the camera.model value
  SlamCheckResult result;
};
// Each backend name must be a camera.model value (an error names the key otherwise).
StatusOr<std::vector<SensingCheckRow>> RunSensingCheck(const Config& config,
                                                       const SlamCheckOptions& options,
                                                       const std::vector<std::string>& backends);
// One line per case and backend (the FormatSlamCheck columns after `case` and `backend`),
// then per case the ratio of each later backend's mean features and inliers to the first's.
std::string FormatSensingCheck(const std::vector<SensingCheckRow>& rows);

}  // namespace vantage
