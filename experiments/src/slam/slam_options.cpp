#include <cmath>
#include <string>

#include "vantage/experiments/slam/rgbd_slam.h"

namespace vantage {
namespace {

using O = SlamOptions;

// Tolerance on ‖RᵀR − I‖ for the initial pose's rotation to count as orthonormal.
constexpr double kOrthonormalityTolerance = 1e-6;
// ORB descriptors have 256 bits: Hamming distances lie in [0, 256].
constexpr int kDescriptorBits = 256;

// The rules on the members no key sets, in the order of the struct; messages name the member.
void RequireUnkeyed(OptionSchema<O>* s) {
  const auto positive = [s](const char* name, double O::*m) {
    s->Require({}, std::string("SlamOptions.") + name + " must be finite and > 0",
               [m](const O& o) { return std::isfinite(o.*m) && o.*m > 0.0; });
  };
  const auto at_least = [s](const char* name, int O::*m, int lo) {
    s->Require({}, std::string("SlamOptions.") + name + " must be >= " + std::to_string(lo),
               [m, lo](const O& o) { return o.*m >= lo; });
  };
  const auto in_unit = [s](const char* name, double O::*m) {
    s->Require({}, std::string("SlamOptions.") + name + " must be in [0, 1]",
               [m](const O& o) { return o.*m >= 0.0 && o.*m <= 1.0; });
  };
  s->Require({}, "SlamOptions.initial_pose must be finite",
             [](const O& o) { return o.initial_pose.matrix().allFinite(); });
  s->Require({},
             "SlamOptions.initial_pose must be a rigid transform (‖RᵀR−I‖ <= 1e-6, det R > 0)",
             [](const O& o) {
               const Eigen::Matrix3d r = o.initial_pose.linear();
               const double orthonormality =
                   (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
               return orthonormality <= kOrthonormalityTolerance && r.determinant() >= 0.0;
             });
  s->Require({}, "SlamOptions.pyramid.levels must be >= 1",
             [](const O& o) { return o.pyramid.levels >= 1; });
  s->Require({}, "SlamOptions.pyramid.scale_factor must be finite and > 1", [](const O& o) {
    return std::isfinite(o.pyramid.scale_factor) && o.pyramid.scale_factor > 1.0;
  });
  positive("close_depth_baselines", &O::close_depth_baselines);
  positive("motion_search_radius", &O::motion_search_radius);
  at_least("motion_min_matches", &O::motion_min_matches, 0);
  at_least("motion_min_inliers", &O::motion_min_inliers, 3);  // 3 points fix a 6-DoF RGB-D pose
  positive("local_search_radius", &O::local_search_radius);
  s->Require({}, "SlamOptions.descriptor_max_distance must be in [0, 256]", [](const O& o) {
    return o.descriptor_max_distance >= 0 && o.descriptor_max_distance <= kDescriptorBits;
  });
  in_unit("nn_ratio", &O::nn_ratio);
  s->Require({}, "SlamOptions.view_cos_limit must be in [-1, 1]",
             [](const O& o) { return o.view_cos_limit >= -1.0 && o.view_cos_limit <= 1.0; });
  at_least("local_map_neighbours", &O::local_map_neighbours, 0);
  at_least("local_map_max_keyframes", &O::local_map_max_keyframes, 1);
  at_least("covisibility_min_weight", &O::covisibility_min_weight, 1);
  at_least("tracking_rounds", &O::tracking_rounds, 1);
  at_least("tracking_iterations", &O::tracking_iterations, 1);
  at_least("tracking_robust_rounds", &O::tracking_robust_rounds, 0);
  positive("chi2_mono", &O::chi2_mono);
  positive("chi2_rgbd", &O::chi2_rgbd);
  in_unit("keyframe_tracked_ratio", &O::keyframe_tracked_ratio);
  at_least("keyframe_close_tracked", &O::keyframe_close_tracked, 0);
  at_least("keyframe_close_untracked", &O::keyframe_close_untracked, 0);
  at_least("keyframe_min_new_points", &O::keyframe_min_new_points, 0);
  in_unit("cull_min_found_ratio", &O::cull_min_found_ratio);
  at_least("cull_max_observations", &O::cull_max_observations, 0);
  at_least("ba_max_fixed_keyframes", &O::ba_max_fixed_keyframes, 0);
  at_least("ba_iterations", &O::ba_iterations, 1);
  at_least("ba_refine_iterations", &O::ba_refine_iterations, 0);
  s->Require({}, "SlamOptions.map_update_min_move must be finite and >= 0", [](const O& o) {
    return std::isfinite(o.map_update_min_move) && o.map_update_min_move >= 0.0;
  });
}

OptionSchema<O> MakeSchema() {
  OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "slam.min_inliers", .doc = "LOST below this many inliers after TrackLocalMap",
                .lo = 3, .hi = 10000},
               &O::min_inliers)
          .Add({.key = "slam.min_init_features",
                .doc = "a frame initialises the map only with more keypoints", .lo = 0, .hi = 100000},
               &O::min_init_features)
          .Add({.key = "slam.ba_max_local_keyframes", .doc = "keyframes optimised by local BA",
                .lo = 1, .hi = 1000},
               &O::ba_max_local_keyframes)
          .Add({.key = "slam.keyframe_min_interval",
                .doc = "frames before the synchronous local mapper counts as idle", .lo = 0,
                .hi = 1000},
               &O::keyframe_min_interval)
          .Add({.key = "slam.keyframe_max_interval", .doc = "mMaxFrames (= camera fps)", .lo = 1,
                .hi = 100000},
               &O::keyframe_max_interval)
          // The estimator's own nominal sensor model (ORB-SLAM2's), never the simulated noise.
          .Add({.key = "slam.virtual_baseline", .unit = "m", .doc = "b of bf = b·fx (Camera.bf)",
                .lo = 1e-3, .hi = 10.0},
               &O::virtual_baseline)
          // The gimbal-encoder motion prior is not part of ORB-SLAM2: off unless asked for.
          .Add({.key = "slam.use_gimbal_prior", .doc = "gimbal-encoder motion prior (not in ORB-SLAM2)"},
               &O::use_gimbal_prior);
  RequireUnkeyed(&s);
  return s;
}

}  // namespace

const OptionSchema<SlamOptions>& SlamOptions::Schema() {
  static const OptionSchema<SlamOptions> s = MakeSchema();
  return s;
}

}  // namespace vantage
