// The renderer's sensor effects: the depth noise of the disparity model, the display encoding
// and motion blur.
#include <cmath>
#include <numbers>

#include "../random.h"
#include "renderer_impl.h"

namespace vantage::sim {
namespace {

// Display gamma of the encoding table (sRGB-like).
constexpr double kDisplayGamma = 2.2;
// Blur below this [px] is not rendered (a sub-half-pixel smear changes no FAST test).
constexpr double kMinBlurPx = 0.5;

// Adds the bilinear sample at (x, y) [px] (clamped to the image) of the W x H linear RGB image
// to rgb[0..2].
void AddBilinearSample(const std::vector<float>& linear, int W, int H, double x, double y,
                       float* rgb) {
  x = std::clamp(x, 0.0, W - 1.0);
  y = std::clamp(y, 0.0, H - 1.0);
  const int x0 = std::min(static_cast<int>(x), W - 2), y0 = std::min(static_cast<int>(y), H - 2);
  const double tx = x - x0, ty = y - y0;
  for (int k = 0; k < 3; ++k) {
    auto at = [&](int xx, int yy) {
      return linear[3 * (static_cast<std::size_t>(yy) * W + xx) + k];
    };
    const double a = at(x0, y0) + tx * (at(x0 + 1, y0) - at(x0, y0));
    const double b = at(x0, y0 + 1) + tx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
    rgb[k] += static_cast<float>(a + ty * (b - a));
  }
}

// The image-space track [px] of pixel (u, v) at sharp depth z_true (0: none, taken as
// far_distance) over the exposure. Observer::ImageVelocity written out for
// p_c = z·(x_n, y_n, 1): with c = ω × (x_n, y_n, 1),
// u' = fx (−v_x/z − c_x + x_n (v_z/z + c_z)), v' = fy (−v_y/z − c_y + y_n (v_z/z + c_z)).
Eigen::Vector2d ExposureTrack(const CameraIntrinsics& K, const CameraTwist& twist, double exposure,
                              double far_distance, int u, int v, float z_true) {
  const double inv_z = 1.0 / (z_true > 0.0f ? z_true : far_distance);
  const double xn = (u - K.cx) / K.fx, yn = (v - K.cy) / K.fy;
  const Eigen::Vector3d c = twist.angular.cross(Eigen::Vector3d(xn, yn, 1.0));
  const double common = twist.linear.z() * inv_z + c.z();
  return Eigen::Vector2d(exposure * K.fx * (-twist.linear.x() * inv_z - c.x() + xn * common),
                         exposure * K.fy * (-twist.linear.y() * inv_z - c.y() + yn * common));
}

}  // namespace

void Renderer::Impl::BuildSensorTables() {
  // Persistent depth noise per pixel.
  const CameraIntrinsics& K = sensor.intrinsics;
  persistent_depth_noise.resize(static_cast<std::size_t>(K.width) * K.height);
  for (std::size_t p = 0; p < persistent_depth_noise.size(); ++p)
    persistent_depth_noise[p] = static_cast<float>(internal::HashNormal(seed, p, 1));
  for (int k = 0; k <= kGammaTable; ++k)
    gamma[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(
        std::lround(255.0 * std::pow(static_cast<double>(k) / kGammaTable, 1.0 / kDisplayGamma)));
}

// The feature backend's disparity model (observer.h step 7).
void Renderer::Impl::AddDepthNoise(int frame_index, std::vector<float>* depth) const {
  const ObserverOptions& s = sensor;
  const CameraIntrinsics& K = s.intrinsics;
  std::vector<float>& z_out = *depth;
  const double fb = s.depth_focal * s.depth_baseline;
  // Per-frame normals hashed from (frame seed, pixel pair): order-free; Box–Muller's two
  // outputs serve the pixel pair (2q, 2q + 1).
  const std::uint64_t frame_seed = internal::MixSeed(seed, static_cast<std::uint64_t>(frame_index));
  double pair_normal[2] = {0.0, 0.0};
  for (std::size_t p = 0; p < z_out.size(); ++p) {
    if (z_out[p] <= 0.0f) continue;
    if (p % 2 == 0 || z_out[p - 1] <= 0.0f) {
      const std::uint64_t a = internal::HashKey(frame_seed, p / 2);
      const double r = std::sqrt(-2.0 * std::log(internal::UnitOpen(a)));
      const double theta = 2.0 * std::numbers::pi * internal::UnitOpen(internal::SplitMix64(a));
      pair_normal[0] = r * std::cos(theta);
      pair_normal[1] = r * std::sin(theta);
    }
    const double frame_normal = pair_normal[p % 2];
    double disparity = fb / z_out[p] + s.disparity_noise_persistent * persistent_depth_noise[p] +
                       s.disparity_noise_frame * frame_normal;
    if (s.disparity_step > 0.0)
      disparity = std::round(disparity / s.disparity_step) * s.disparity_step;
    const double z = disparity > 0.0 ? (1.0 + s.depth_scale_error) * fb / disparity : 0.0;
    z_out[p] = (z >= K.min_range && z <= K.max_range) ? static_cast<float>(z) : 0.0f;
  }
}

std::vector<float> Renderer::Impl::MotionBlur(const std::vector<float>& linear,
                                              const std::vector<float>& z_true,
                                              const CameraTwist& twist) const {
  const CameraIntrinsics& K = sensor.intrinsics;
  const int W = K.width, H = K.height;
  const double exposure = sensor.exposure_time;
  const bool moving = twist.linear.squaredNorm() > 0.0 || twist.angular.squaredNorm() > 0.0;
  if (!options.motion_blur || !(exposure > 0.0) || !moving) return {};
  std::vector<float> blurred = linear;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * W + u;
      const Eigen::Vector2d track =
          ExposureTrack(K, twist, exposure, options.far_distance, u, v, z_true[p]);
      const double b = track.norm();
      if (b < kMinBlurPx) continue;
      const int n = std::min(options.max_blur_samples, static_cast<int>(std::ceil(b)) + 1);
      float acc[3] = {0.0f, 0.0f, 0.0f};
      for (int s = 0; s < n; ++s) {
        const double f = static_cast<double>(s) / (n - 1);
        AddBilinearSample(linear, W, H, u + f * track.x(), v + f * track.y(), acc);
      }
      for (int k = 0; k < 3; ++k) blurred[3 * p + k] = acc[k] / static_cast<float>(n);
    }
  return blurred;
}

}  // namespace vantage::sim
