#pragma once
// A small synthetic RGB-D world for the SLAM tests and benchmark, independent of the
// simulator: landmarks on a rough ground plane, true camera poses, and Frames rendered from
// them with the paper's noise (Sec. V-B) and optional wrong associations.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include "vantage/experiments/frame.h"

namespace vantage::slam_test {

struct GroundPatch {
  double x_min, x_max, y_min, y_max;
  double density;  // landmarks per m²
};

// Landmarks on z ≈ 0 with ±height_jitter (rough grass); landmark i has match id i.
inline std::vector<Eigen::Vector3d> MakeGroundLandmarks(const std::vector<GroundPatch>& patches,
                                                        double height_jitter, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> landmarks;
  for (const GroundPatch& p : patches) {
    const int n =
        static_cast<int>(std::lround((p.x_max - p.x_min) * (p.y_max - p.y_min) * p.density));
    std::uniform_real_distribution<double> ux(p.x_min, p.x_max), uy(p.y_min, p.y_max),
        uz(-height_jitter, height_jitter);
    for (int i = 0; i < n; ++i) {
      const double x = ux(rng);
      const double y = uy(rng);
      landmarks.emplace_back(x, y, uz(rng));
    }
  }
  return landmarks;
}

// Camera frame (x right, y down, z forward) of a camera looking along world +x (z up).
inline Eigen::Matrix3d OpticalFromForwardLeftUp() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  return r;
}

// World←camera pose at `position`, heading `yaw` about world z, pitched down by `pitch`.
inline Eigen::Isometry3d CameraPose(const Eigen::Vector3d& position, double yaw, double pitch) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               OpticalFromForwardLeftUp() *
               Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.translation() = position;
  return t;
}

struct RenderNoise {
  double pixel_sigma = 0.0;              // [px]
  double depth_sigma_coefficient = 0.0;  // σ_z = c·z² [m]
  double wrong_association_fraction = 0.0;
  int max_features = 1000;
};

inline Frame RenderFrame(const std::vector<Eigen::Vector3d>& landmarks, const CameraIntrinsics& k,
                         const Eigen::Isometry3d& world_from_camera, int index, double time,
                         const RenderNoise& noise, std::mt19937_64& rng) {
  Frame frame;
  frame.index = index;
  frame.time = time;
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<std::uint64_t> any_landmark(0, landmarks.size() - 1);
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const Eigen::Vector3d p_c = camera_from_world * landmarks[i];
    if (p_c.z() < k.min_range || p_c.norm() > k.max_range) continue;
    const Eigen::Vector2d uv = k.Project(p_c);
    if (uv.x() < 0 || uv.y() < 0 || uv.x() >= k.width || uv.y() >= k.height) continue;
    Feature f;
    f.match_id = i;
    f.pixel = uv;
    f.depth = p_c.z();
    frame.features.push_back(f);
  }
  std::shuffle(frame.features.begin(), frame.features.end(), rng);
  if (static_cast<int>(frame.features.size()) > noise.max_features) {
    frame.features.resize(noise.max_features);
  }
  for (Feature& f : frame.features) {
    const double z = f.depth;
    f.pixel += noise.pixel_sigma * Eigen::Vector2d(unit(rng), unit(rng));
    f.depth = z + noise.depth_sigma_coefficient * z * z * unit(rng);
    if (uniform(rng) < noise.wrong_association_fraction) f.match_id = any_landmark(rng);
  }
  return frame;
}

struct SyntheticRun {
  std::vector<Frame> frames;
  std::vector<Eigen::Isometry3d> true_poses;  // world←camera, per frame
};

inline SyntheticRun RenderRun(const std::vector<Eigen::Vector3d>& landmarks,
                              const CameraIntrinsics& k,
                              const std::vector<Eigen::Isometry3d>& poses, const RenderNoise& noise,
                              double frame_period, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  SyntheticRun run;
  run.true_poses = poses;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    run.frames.push_back(RenderFrame(landmarks, k, poses[i], static_cast<int>(i),
                                     static_cast<double>(i) * frame_period, noise, rng));
  }
  return run;
}

// A forward drive at `height` with a gently sweeping heading and slight bobbing.
inline std::vector<Eigen::Isometry3d> ForwardDrive(int num_frames, double step, double height,
                                                   double pitch) {
  // Sweep amplitude and period chosen to excite rotation without leaving the patch.
  constexpr double kYawAmplitude = 0.2;   // [rad]
  constexpr double kYawPeriod = 40.0;     // [frames]
  constexpr double kBobAmplitude = 0.03;  // [m]
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < num_frames; ++i) {
    const double phase = 2.0 * M_PI * i / kYawPeriod;
    poses.push_back(CameraPose(
        {step * i, 0.3 * std::sin(0.5 * phase), height + kBobAmplitude * std::sin(phase)},
        kYawAmplitude * std::sin(phase), pitch));
  }
  return poses;
}

}  // namespace vantage::slam_test
