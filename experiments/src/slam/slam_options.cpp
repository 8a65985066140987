#include <cmath>
#include <sstream>
#include <string>

#include "vantage/experiments/slam/rgbd_slam.h"

namespace vantage {
namespace {

// Tolerance on ‖RᵀR − I‖ for the initial pose's rotation to count as orthonormal.
constexpr double kOrthonormalityTolerance = 1e-6;

bool Fail(std::string* error, const std::string& field, const std::string& requirement,
          double value) {
  if (error != nullptr) {
    std::ostringstream os;
    os << "SlamOptions." << field << " must be " << requirement << " (got " << value << ")";
    *error = os.str();
  }
  return false;
}

}  // namespace

bool SlamOptions::IsValid(std::string* error) const {
  const Eigen::Matrix4d m = initial_pose.matrix();
  if (!m.allFinite()) return Fail(error, "initial_pose", "finite", m.sum());
  const Eigen::Matrix3d r = initial_pose.linear();
  const double orthonormality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (orthonormality > kOrthonormalityTolerance || r.determinant() < 0.0) {
    return Fail(error, "initial_pose", "a rigid transform (‖RᵀR−I‖, det R > 0)", orthonormality);
  }
  auto positive = [&](double v, const char* name) {
    return std::isfinite(v) && v > 0.0 ? true : Fail(error, name, "finite and > 0", v);
  };
  auto at_least = [&](int v, int lo, const char* name) {
    return v >= lo ? true : Fail(error, name, ">= " + std::to_string(lo), v);
  };
  return positive(pixel_sigma, "pixel_sigma") &&
         positive(depth_sigma_coefficient, "depth_sigma_coefficient") &&
         at_least(min_inliers, 3, "min_inliers") &&  // 3 points fix a 6-DoF RGB-D pose
         at_least(tracking_rounds, 1, "tracking_rounds") &&
         at_least(tracking_iterations, 1, "tracking_iterations") &&
         (std::isfinite(association_margin) && association_margin >= 0.0
              ? true
              : Fail(error, "association_margin", "finite and >= 0", association_margin)) &&
         positive(chi2_threshold_2dof, "chi2_threshold_2dof") &&
         positive(chi2_threshold_3dof, "chi2_threshold_3dof") &&
         at_least(keyframe_min_inliers, 0, "keyframe_min_inliers") &&
         (std::isfinite(keyframe_tracked_ratio) && keyframe_tracked_ratio >= 0.0 &&
                  keyframe_tracked_ratio <= 1.0
              ? true
              : Fail(error, "keyframe_tracked_ratio", "in [0, 1]", keyframe_tracked_ratio)) &&
         positive(keyframe_max_translation, "keyframe_max_translation") &&
         positive(keyframe_max_rotation, "keyframe_max_rotation") &&
         at_least(keyframe_max_interval, 1, "keyframe_max_interval") &&
         at_least(keyframe_min_interval, 1, "keyframe_min_interval") &&
         (keyframe_min_interval <= keyframe_max_interval
              ? true
              : Fail(error, "keyframe_min_interval", "<= keyframe_max_interval",
                     keyframe_min_interval)) &&
         at_least(ba_window_size, 2, "ba_window_size") &&
         at_least(ba_max_fixed_keyframes, 0, "ba_max_fixed_keyframes") &&
         at_least(ba_max_iterations, 1, "ba_max_iterations") &&
         at_least(cull_min_matches, 1, "cull_min_matches") &&
         (std::isfinite(cull_min_inlier_ratio) && cull_min_inlier_ratio >= 0.0 &&
                  cull_min_inlier_ratio <= 1.0
              ? true
              : Fail(error, "cull_min_inlier_ratio", "in [0, 1]", cull_min_inlier_ratio)) &&
         (std::isfinite(map_update_min_move) && map_update_min_move >= 0.0
              ? true
              : Fail(error, "map_update_min_move", "finite and >= 0", map_update_min_move));
}

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kInitialising:
      return "initialising";
    case TrackStatus::kOk:
      return "ok";
    case TrackStatus::kLost:
      return "lost";
  }
  return "unknown";
}

const char* MapPointUpdateKindName(MapPointUpdate::Kind kind) {
  switch (kind) {
    case MapPointUpdate::Kind::kInserted:
      return "inserted";
    case MapPointUpdate::Kind::kMoved:
      return "moved";
    case MapPointUpdate::Kind::kRemoved:
      return "removed";
  }
  return "unknown";
}

}  // namespace vantage
