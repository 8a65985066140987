#include "vantage/experiments/sim/observer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "random.h"

namespace vantage::sim {
namespace {
// TEMP compile shim (discarded at merge): a descriptor hashed from the landmark id.
Descriptor ShimDescriptor(std::uint64_t id) {
  Descriptor d{};
  std::uint64_t x = id * 4 + 0x9E3779B97F4A7C15ull;
  for (auto& w : d) {
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    w = z ^ (z >> 31);
  }
  return d;
}
}  // namespace

namespace {

struct Candidate {
  std::uint64_t id;
  Eigen::Vector3d p_c;
  Eigen::Vector2d uv;
  double response;
  int cell;
};

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool Positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

bool ObserverOptions::IsValid(std::string* error) const {
  const CameraIntrinsics& k = intrinsics;
  if (k.width <= 0 || k.height <= 0) return Fail(error, "intrinsics: width/height must be > 0");
  if (!Positive(k.fx) || !Positive(k.fy) || !std::isfinite(k.cx) || !std::isfinite(k.cy))
    return Fail(error, "intrinsics: fx, fy must be > 0 and cx, cy finite");
  if (!Positive(k.max_range) || !(k.min_range >= 0.0) || !(k.min_range < k.max_range))
    return Fail(error, "intrinsics: need 0 <= min_range < max_range");
  if (!(exposure_time >= 0.0) || !std::isfinite(exposure_time))
    return Fail(error, "exposure_time must be >= 0");
  if (!Positive(distance_half)) return Fail(error, "distance_half must be > 0");
  if (!(viewing_angle_exponent >= 0.0) || !std::isfinite(viewing_angle_exponent))
    return Fail(error, "viewing_angle_exponent must be >= 0");
  if (!Positive(blur_half)) return Fail(error, "blur_half must be > 0");
  if (max_features < 1) return Fail(error, "max_features must be >= 1");
  if (bucket_cols < 1 || bucket_rows < 1 || bucket_cols > k.width || bucket_rows > k.height)
    return Fail(error, "bucket_cols/bucket_rows must be in [1, image size]");
  if (!(pixel_noise_variance >= 0.0) || !std::isfinite(pixel_noise_variance))
    return Fail(error, "pixel_noise_variance must be >= 0");
  if (!(depth_noise_coefficient >= 0.0) || !std::isfinite(depth_noise_coefficient))
    return Fail(error, "depth_noise_coefficient must be >= 0");
  if (!(wrong_association_fraction >= 0.0 && wrong_association_fraction <= 1.0))
    return Fail(error, "wrong_association_fraction must be in [0, 1]");
  if (!(detection_repeatability >= 0.0 && detection_repeatability <= 1.0))
    return Fail(error, "detection_repeatability must be in [0, 1]");
  if (!Positive(occlusion_min_step)) return Fail(error, "occlusion_min_step must be > 0");
  if (!(occlusion_end_margin >= 0.0) || !std::isfinite(occlusion_end_margin))
    return Fail(error, "occlusion_end_margin must be >= 0");
  return true;
}

CameraTwist TwistFromPoses(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                           double dt) {
  CameraTwist t;
  if (!(dt > 0.0)) return t;
  const Eigen::Matrix3d R_cw = current.linear().transpose();
  t.linear = R_cw * (current.translation() - previous.translation()) / dt;
  const Eigen::AngleAxisd rel(previous.linear().transpose() * current.linear());
  t.angular = rel.axis() * rel.angle() / dt;  // body rates (previous ~ current frame)
  return t;
}

Observer::Observer(const ObserverOptions& options, std::uint64_t seed)
    : options_(options), seed_(internal::MixSeed(seed, internal::kCameraStream)) {}

double Observer::DetectionProbability(double texture, double distance, double cos_view_angle,
                                      double blur_px) const {
  if (cos_view_angle <= 0.0) return 0.0;
  const double dr = distance / options_.distance_half;
  const double br = blur_px / options_.blur_half;
  return std::clamp(texture, 0.0, 1.0) / (1.0 + dr * dr) *
         std::pow(std::min(cos_view_angle, 1.0), options_.viewing_angle_exponent) / (1.0 + br * br);
}

double Observer::BlurPixels(const Eigen::Vector3d& p_c, const CameraTwist& twist) const {
  const Eigen::Vector3d dp = -twist.linear - twist.angular.cross(p_c);
  const double z = p_c.z();
  const double du = options_.intrinsics.fx * (dp.x() * z - p_c.x() * dp.z()) / (z * z);
  const double dv = options_.intrinsics.fy * (dp.y() * z - p_c.y() * dp.z()) / (z * z);
  return options_.exposure_time * std::hypot(du, dv);
}

double Observer::LandmarkNormal(std::uint64_t landmark_id) const {
  // Box–Muller from two hashed uniforms in (0, 1): fixed per landmark and seed, no state.
  constexpr double kTwoPow53 = 9007199254740992.0;
  const std::uint64_t a = internal::SplitMix64(seed_ ^ (landmark_id * 0x9E3779B97F4A7C15ULL));
  const std::uint64_t b = internal::SplitMix64(a);
  const double u1 = (static_cast<double>(a >> 11) + 0.5) / kTwoPow53;
  const double u2 = (static_cast<double>(b >> 11) + 0.5) / kTwoPow53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Observation Observer::Observe(const World& world, const Eigen::Isometry3d& T_world_camera,
                              const CameraTwist& twist, int frame_index, double time) const {
  const CameraIntrinsics& K = options_.intrinsics;
  std::mt19937_64 rng(internal::MixSeed(seed_, static_cast<std::uint64_t>(frame_index)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double rho = options_.detection_repeatability;
  const double w_landmark = std::sqrt(rho), w_frame = std::sqrt(1.0 - rho);
  const Eigen::Isometry3d T_cw = T_world_camera.inverse();
  const Eigen::Vector3d c = T_world_camera.translation();
  const double cell_w = static_cast<double>(K.width) / options_.bucket_cols;
  const double cell_h = static_cast<double>(K.height) / options_.bucket_rows;

  Observation out;
  out.frame.index = frame_index;
  out.frame.time = time;
  ObservationSummary& sum = out.summary;
  std::vector<Candidate> detected;
  double blur_total = 0.0;
  int facing = 0;
  // Farthest point of the frustum with z <= max_range: an image corner at full depth.
  const double tan_x = std::max(K.cx, K.width - K.cx) / K.fx;
  const double tan_y = std::max(K.cy, K.height - K.cy) / K.fy;
  const double query_radius = K.max_range * std::sqrt(1.0 + tan_x * tan_x + tan_y * tan_y);
  world.ForEachLandmarkNear(c.head<2>(), query_radius, [&](const Landmark& l) {
    const Eigen::Vector3d p_c = T_cw * l.position;
    if (!(p_c.z() > 0.0) || p_c.z() > K.max_range) return;
    const Eigen::Vector2d uv = K.Project(p_c);
    if (uv.x() < 0.0 || uv.y() < 0.0 || uv.x() >= K.width || uv.y() >= K.height) return;
    ++sum.in_frustum;
    const Eigen::Vector3d to_camera = c - l.position;
    const double distance = to_camera.norm();
    const double cos_view = l.normal.dot(to_camera) / distance;
    if (cos_view <= 0.0) {
      ++sum.back_facing;
      return;
    }
    ++facing;
    const double blur = BlurPixels(p_c, twist);
    blur_total += blur;
    const double p = DetectionProbability(l.texture, distance, cos_view, blur);
    const double z = w_landmark * LandmarkNormal(l.id) + w_frame * normal(rng);
    if (0.5 * std::erfc(-z / std::sqrt(2.0)) >= p) return;  // Φ(z) >= P: not detected
    if (world.RayOccluded(c, l.position, options_.occlusion_min_step,
                          options_.occlusion_end_margin)) {
      ++sum.occluded;
      return;
    }
    const int cell = std::min(static_cast<int>(uv.y() / cell_h), options_.bucket_rows - 1) *
                         options_.bucket_cols +
                     std::min(static_cast<int>(uv.x() / cell_w), options_.bucket_cols - 1);
    detected.push_back({l.id, p_c, uv, p * unit(rng), cell});
  });
  sum.detected = static_cast<int>(detected.size());
  sum.mean_blur_px = facing > 0 ? blur_total / facing : 0.0;

  // Bucketing: each cell's detections by decreasing response, cells visited round-robin.
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(options_.bucket_cols) *
                                      options_.bucket_rows);
  for (int i = 0; i < static_cast<int>(detected.size()); ++i) cells[detected[i].cell].push_back(i);
  for (auto& cell : cells)
    std::sort(cell.begin(), cell.end(), [&](int a, int b) {
      if (detected[a].response != detected[b].response)
        return detected[a].response > detected[b].response;
      return detected[a].id < detected[b].id;
    });
  std::vector<int> kept;
  const std::size_t budget = std::min<std::size_t>(options_.max_features, detected.size());
  for (std::size_t round = 0; kept.size() < budget; ++round)
    for (const auto& cell : cells)
      if (round < cell.size() && kept.size() < budget) kept.push_back(cell[round]);

  // Noise and wrong associations.
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sigma_px = std::sqrt(options_.pixel_noise_variance);
  out.frame.features.reserve(kept.size());
  out.true_ids.reserve(kept.size());
  for (int i : kept) {
    const Candidate& cand = detected[i];
    Feature f;
    f.octave = 0;  // TEMP compile shim: discarded at merge
    f.descriptor = ShimDescriptor(cand.id);
    f.pixel = cand.uv + sigma_px * Eigen::Vector2d(gauss(rng), gauss(rng));
    const double z = cand.p_c.z();
    const double noisy_depth = z + DepthSigma(z) * gauss(rng);
    f.depth = (z >= K.min_range && noisy_depth > 0.0) ? noisy_depth : 0.0;
    out.frame.features.push_back(f);
    out.true_ids.push_back(cand.id);
  }
  const std::size_t n = out.frame.features.size();
  if (n >= 2 && options_.wrong_association_fraction > 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (unit(rng) >= options_.wrong_association_fraction) continue;
      // Uniform over the other n - 1 features.
      std::size_t j = std::uniform_int_distribution<std::size_t>(0, n - 2)(rng);
      if (j >= i) ++j;
      out.frame.features[i].descriptor = ShimDescriptor(out.true_ids[j]);  // TEMP shim
      ++sum.wrong_associations;
    }
  }
  sum.kept = static_cast<int>(n);
  return out;
}

}  // namespace vantage::sim
