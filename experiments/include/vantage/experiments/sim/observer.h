#pragma once
// The simulated RGB-D camera: turns world landmarks into a Frame of noisy features.
//
// For a camera pose T_wc (optical frame: x right, y down, z forward) and landmark p_w, with
// p_c = T_wc^-1 p_w, distance d = |p_c|:
//  1. Frustum and range: 0 < z_c <= max_range and the projection lies inside the image;
//     features with z_c < min_range are kept without depth (depth = 0, the sensor's blind zone).
//  2. Visibility: the landmark faces the camera (n . (c - p) > 0) and the segment camera →
//     landmark is not occluded by the terrain or objects (World::RayOccluded).
//  3. Detection with probability (drawn independently of visibility, so the costly ray test
//     runs only for landmarks that pass the draw; the result is the same in distribution)
//        P = texture * f_dist * f_angle * f_blur,
//        f_dist  = 1 / (1 + (d / distance_half)^2)              (patch shrinks as 1/d)
//        f_angle = cos(alpha)^viewing_angle_exponent            (foreshortening; alpha =
//                  angle between the surface normal and the direction to the camera)
//        f_blur  = 1 / (1 + (b / blur_half)^2)
//     where b [px] is the motion blur: the landmark's image velocity times the exposure time,
//        p_c' = -v_c - w_c x p_c                  (v_c, w_c: camera linear / angular velocity
//                                                  in the camera frame)
//        u' = fx (x' z - x z') / z^2,  v' = fy (y' z - y z') / z^2,   b = exposure * |(u', v')|.
//  4. At most max_features detections are kept with spatial bucketing: the image is split in
//     bucket_cols x bucket_rows cells, each detection gets a response (P * a uniform draw, the
//     stand-in for a corner score); cells are visited round-robin taking their best remaining
//     detection until max_features are taken (ORB-SLAM2's even spread over the image).
//  5. Noise: pixel += N(0, pixel_noise_variance I2); depth = z_c + N(0, sigma_z^2) with
//     sigma_z = depth_noise_coefficient * z_c^2 — the paper's δz = 1.425e-6 z^2 with z and δz
//     in millimetres (Kinect-type disparity noise, Proença & Gao 2018), i.e. 1.425e-3 z^2 in
//     metres: 3.6 cm at 5 m, 14 cm at 10 m.
//  6. Wrong associations: each kept feature, with probability wrong_association_fraction,
//     takes the id of another (uniformly chosen) kept feature's landmark.
// All randomness of a frame comes from mt19937_64(Mix(seed, frame_index)), so a frame does not
// depend on which frames were rendered before it.
//
//   Observer cam(ObserverOptions{}, /*seed=*/11);
//   Observation o = cam.Observe(world, T_wc, CameraTwist{}, /*frame_index=*/0, /*time=*/0.0);
//   slam.Track(o.frame);   // o.true_ids / o.summary are for evaluation only

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/experiments/frame.h"
#include "vantage/experiments/sim/world.h"

namespace vantage::sim {

struct ObserverOptions {
  CameraIntrinsics intrinsics;   // Table I: 640x480, 69°x42°, 10 m
  double exposure_time = 0.005;  // [s], a sunlit outdoor exposure (docs/simulation.md)
  // Detection model (see above). distance_half: probability halves at 10 m (an ORB pyramid of
  // 8 levels x 1.2 covers a ~4x scale range). exponent 0.25: mild, grass and bark are 3-D
  // textures that stay detectable at grazing angles, though ORB is not affine-invariant.
  // blur_half: 3 px of smear halves the detection rate (FAST/ORB on 640x480).
  double distance_half = 10.0;  // [m]
  double viewing_angle_exponent = 0.25;
  double blur_half = 3.0;   // [px]
  int max_features = 1000;  // ORB-SLAM2's default nFeatures
  int bucket_cols = 8;      // 80 px cells
  int bucket_rows = 6;
  double pixel_noise_variance = 0.25;         // [px^2], the paper's δp^2
  double depth_noise_coefficient = 1.425e-3;  // [1/m], sigma_z = c z^2
  double wrong_association_fraction = 0.01;
  // Temporal coherence of detection. A detector fires on the same strong corners frame after
  // frame; independent draws per frame would make a landmark seen now reappear only with
  // probability P next frame (about 1 in 4 on grass), which no real front end shows. The
  // detection draw is U = Φ(√ρ·z_landmark + √(1−ρ)·z_frame) with z_landmark fixed per
  // landmark (from the seed) and z_frame fresh per frame: U stays uniform, so P is unchanged,
  // while draws of one landmark correlate with ρ across frames. ρ = 0: independent frames;
  // ρ = 1: a landmark's fate depends only on P (how conditions change). 0.8: an assumption,
  // not measured; docs/simulation.md.
  double detection_repeatability = 0.8;
  // Occlusion ray test (World::RayOccluded): minimum march step 2 cm; the last 0.15 m before
  // the landmark are skipped (a landmark on a surface does not occlude itself; grazing rays
  // over rough ground would otherwise hide their own endpoint).
  double occlusion_min_step = 0.02;    // [m]
  double occlusion_end_margin = 0.15;  // [m]

  bool IsValid(std::string* error) const;
};

// Camera velocity in the camera (optical) frame.
struct CameraTwist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // [m/s]
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // [rad/s]
};

// Twist in the frame of `current` from two poses `dt` apart (world <- camera).
CameraTwist TwistFromPoses(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                           double dt);

struct ObservationSummary {
  int in_frustum = 0;   // in frustum and range
  int back_facing = 0;  // of those, facing away from the camera
  int occluded = 0;     // of those passing the detection draw, occluded (ray test)
  int detected = 0;     // facing, passed the detection draw and not occluded
  int kept = 0;         // after the max_features budget (== frame.features.size())
  int wrong_associations = 0;
  double mean_blur_px = 0.0;  // over the in-frustum, facing landmarks
};

struct Observation {
  Frame frame;                          // what the SLAM gets
  std::vector<std::uint64_t> true_ids;  // ground-truth landmark of each feature (evaluation)
  ObservationSummary summary;
};

class Observer {
 public:
  Observer(const ObserverOptions& options, std::uint64_t seed);

  Observation Observe(const World& world, const Eigen::Isometry3d& T_world_camera,
                      const CameraTwist& twist, int frame_index, double time) const;

  // Pieces of the model, exposed for tests and tools.
  double DetectionProbability(double texture, double distance, double cos_view_angle,
                              double blur_px) const;
  double BlurPixels(const Eigen::Vector3d& p_c, const CameraTwist& twist) const;
  double DepthSigma(double z) const { return options_.depth_noise_coefficient * z * z; }
  // The landmark's fixed standard-normal detection variate z_landmark (detection_repeatability).
  double LandmarkNormal(std::uint64_t landmark_id) const;
  const ObserverOptions& options() const { return options_; }

 private:
  ObserverOptions options_;
  std::uint64_t seed_;
};

}  // namespace vantage::sim
