#pragma once
// What the simulated RGB-D camera hands to the SLAM front end, and what the SLAM hands back.
//
// The simulator (vantage/experiments/sim/) renders landmarks into Frames; the SLAM estimator
// (vantage/experiments/slam/) consumes Frames and never sees ground truth. A Feature's
// `match_id` stands for the descriptor match a real front end would make: normally the id of
// the landmark that produced it, for a small configured fraction a wrong one.

#include <Eigen/Core>
#include <Eigen/Geometry>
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

struct Feature {
  std::uint64_t match_id = 0;  // front-end association (landmark id; may be wrong)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // noisy [px]
  double depth = 0.0;  // noisy depth along z [m]; <= 0 when the sensor gave none
};

struct Frame {
  int index = 0;
  double time = 0.0;  // [s]
  std::vector<Feature> features;
  // Gimbal encoder reading (yaw, pitch relative to the base, [rad]) at exposure — a real
  // robot knows its gimbal angles; the SLAM may use them for its motion prior.
  double gimbal_yaw = 0.0;
  double gimbal_pitch = 0.0;
};

}  // namespace vantage
