#pragma once
// What the simulated RGB-D camera hands to the SLAM front end, and what the SLAM hands back.
//
// The simulator (vantage/experiments/sim/) renders landmarks into Frames; the SLAM estimator
// (vantage/experiments/slam/) consumes Frames and never sees ground truth. A Feature is what
// an ORB front end (ORB-SLAM2's ORBextractor) gives per keypoint: the keypoint position at
// full resolution, the pyramid level it was detected at, a 256-bit binary descriptor and the
// registered depth. There is no landmark identity in a Feature: the SLAM must associate
// features with its map points by projection search and descriptor distance, as ORB-SLAM2
// does (the simulator keeps the true landmark of each feature for evaluation only).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vantage {

// Pinhole intrinsics. Table I: 640×480, FOV 69°×42° → fx = 320/tan(34.5°), fy = 240/tan(21°).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 465.6;
  double fy = 625.2;
  double cx = 320.0;
  double cy = 240.0;
  double max_range = 10.0;  // [m], Table I
  double min_range = 0.3;   // [m], RGB-D sensors return no depth closer than this

  // Camera frame: x right, y down, z forward (optical axis).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_c) const {
    return {fx * p_c.x() / p_c.z() + cx, fy * p_c.y() / p_c.z() + cy};
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv, double depth) const {
    return {(uv.x() - cx) / fx * depth, (uv.y() - cy) / fy * depth, depth};
  }
};

// The image pyramid of the feature extractor. Defaults: ORB-SLAM2's ORBextractor settings
// (Examples/RGB-D/TUM1.yaml: nLevels 8, scaleFactor 1.2). Level o is the image scaled by
// 1/scale_factor^o; a keypoint found there has size patch_size·scale_factor^o px at full
// resolution (ORB's PATCH_SIZE = 31).
struct FeaturePyramid {
  int levels = 8;
  double scale_factor = 1.2;
  double patch_size = 31.0;  // [px]

  double Scale(int octave) const { return std::pow(scale_factor, octave); }
};

// A 256-bit binary descriptor (the size of ORB's).
using Descriptor = std::array<std::uint64_t, 4>;

inline int HammingDistance(const Descriptor& a, const Descriptor& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

struct Feature {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // keypoint at full resolution [px]
  double depth = 0.0;  // registered depth along z [m]; <= 0 when the sensor gave none
  int octave = 0;      // pyramid level of detection, 0 <= octave < FeaturePyramid::levels
  Descriptor descriptor{};
};

struct Frame {
  int index = 0;
  double time = 0.0;  // [s]
  std::vector<Feature> features;
  // Gimbal encoder reading (yaw, pitch relative to the base, [rad]) at exposure — a real
  // robot knows its gimbal angles; the SLAM may use them for an optional motion prior.
  double gimbal_yaw = 0.0;
  double gimbal_pitch = 0.0;
};

}  // namespace vantage
