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
  auto in_unit = [&](double v, const char* name) {
    return std::isfinite(v) && v >= 0.0 && v <= 1.0 ? true : Fail(error, name, "in [0, 1]", v);
  };
  auto in_range = [&](double v, double lo, double hi, const char* name) {
    if (std::isfinite(v) && v >= lo && v <= hi) return true;
    std::ostringstream os;
    os << "in [" << lo << ", " << hi << "]";
    return Fail(error, name, os.str(), v);
  };
  return at_least(pyramid.levels, 1, "pyramid.levels") &&
         (std::isfinite(pyramid.scale_factor) && pyramid.scale_factor > 1.0
              ? true
              : Fail(error, "pyramid.scale_factor", "finite and > 1", pyramid.scale_factor)) &&
         positive(virtual_baseline, "virtual_baseline") &&
         positive(close_depth_baselines, "close_depth_baselines") &&
         at_least(min_init_features, 0, "min_init_features") &&
         positive(motion_search_radius, "motion_search_radius") &&
         at_least(motion_min_matches, 0, "motion_min_matches") &&
         at_least(motion_min_inliers, 3, "motion_min_inliers") &&
         positive(local_search_radius, "local_search_radius") &&
         (descriptor_max_distance >= 0 && descriptor_max_distance <= 256
              ? true
              : Fail(error, "descriptor_max_distance", "in [0, 256]", descriptor_max_distance)) &&
         in_unit(nn_ratio, "nn_ratio") && in_range(view_cos_limit, -1.0, 1.0, "view_cos_limit") &&
         at_least(local_map_neighbours, 0, "local_map_neighbours") &&
         at_least(local_map_max_keyframes, 1, "local_map_max_keyframes") &&
         at_least(covisibility_min_weight, 1, "covisibility_min_weight") &&
         at_least(min_inliers, 3, "min_inliers") &&  // 3 points fix a 6-DoF RGB-D pose
         at_least(tracking_rounds, 1, "tracking_rounds") &&
         at_least(tracking_iterations, 1, "tracking_iterations") &&
         at_least(tracking_robust_rounds, 0, "tracking_robust_rounds") &&
         positive(chi2_mono, "chi2_mono") && positive(chi2_rgbd, "chi2_rgbd") &&
         in_unit(keyframe_tracked_ratio, "keyframe_tracked_ratio") &&
         at_least(keyframe_max_interval, 1, "keyframe_max_interval") &&
         at_least(keyframe_min_interval, 0, "keyframe_min_interval") &&
         at_least(keyframe_close_tracked, 0, "keyframe_close_tracked") &&
         at_least(keyframe_close_untracked, 0, "keyframe_close_untracked") &&
         at_least(keyframe_min_new_points, 0, "keyframe_min_new_points") &&
         in_unit(cull_min_found_ratio, "cull_min_found_ratio") &&
         at_least(cull_max_observations, 0, "cull_max_observations") &&
         at_least(ba_max_local_keyframes, 1, "ba_max_local_keyframes") &&
         at_least(ba_max_fixed_keyframes, 0, "ba_max_fixed_keyframes") &&
         at_least(ba_iterations, 1, "ba_iterations") &&
         at_least(ba_refine_iterations, 0, "ba_refine_iterations") &&
         (std::isfinite(map_update_min_move) && map_update_min_move >= 0.0
              ? true
              : Fail(error, "map_update_min_move", "finite and >= 0", map_update_min_move));
}

}  // namespace vantage
