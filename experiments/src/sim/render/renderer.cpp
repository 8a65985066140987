// The public Renderer and RenderOptions::IsValid; the steps live in scene.cpp, shading.cpp
// and sensor_effects.cpp (renderer_impl.h).
#include <cmath>
#include <string>

#include "../random.h"
#include "renderer_impl.h"

namespace vantage::sim {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

}  // namespace

bool RenderOptions::IsValid(std::string* error) const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(terrain_mesh_step) || !positive(surface_raster_step))
    return Fail(error, "terrain_mesh_step and surface_raster_step must be > 0");
  if (object_segments < 8 || object_segments > 1024)
    return Fail(error, "object_segments must be in [8, 1024]");
  if (!positive(texture_min_wavelength) || !(texture_max_wavelength > texture_min_wavelength) ||
      !std::isfinite(texture_max_wavelength))
    return Fail(error, "texture wavelengths must satisfy 0 < min < max");
  for (double c : {grass_contrast, textureless_contrast, bark_contrast, foliage_contrast})
    if (!(c >= 0.0 && c <= 2.0)) return Fail(error, "texture contrasts must be in [0, 2]");
  if (!sun_direction.allFinite() || !(sun_direction.norm() > 0.0))
    return Fail(error, "sun_direction must be a finite non-zero vector");
  if (!(ambient >= 0.0 && ambient <= 1.0)) return Fail(error, "ambient must be in [0, 1]");
  if (!(water_refractive_index >= 1.0 && water_refractive_index < 10.0))
    return Fail(error, "water_refractive_index must be in [1, 10)");
  if (max_blur_samples < 2 || max_blur_samples > 1024)
    return Fail(error, "max_blur_samples must be in [2, 1024]");
  if (!positive(far_distance)) return Fail(error, "far_distance must be > 0");
  return true;
}

StatusOr<Renderer> Renderer::Create(const World* world, const RenderOptions& options,
                                    const ObserverOptions& sensor, std::uint64_t seed) {
  if (world == nullptr) return Status::InvalidArgument("renderer: world is null");
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("renderer: " + error);
  if (!sensor.IsValid(&error)) return Status::InvalidArgument("renderer: sensor: " + error);
  auto impl = std::make_unique<Impl>();
  impl->world = world;
  impl->options = options;
  impl->sensor = sensor;
  impl->seed = internal::MixSeed(seed, internal::kRenderStream);
  impl->sun = options.sun_direction.normalized();

  // One thread: a run uses one core, and the BVH (hence every hit) is then built the same way.
  impl->device = rtcNewDevice("threads=1");
  if (impl->device == nullptr) return Status::Internal("renderer: Embree device creation failed");
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
  VANTAGE_RETURN_IF_ERROR(impl->BuildTerrainMesh());
  VANTAGE_RETURN_IF_ERROR(impl->BuildObjectMeshes());
  rtcCommitScene(impl->scene);
  if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE)
    return Status::Internal("renderer: Embree scene build failed");

  VANTAGE_RETURN_IF_ERROR(impl->BuildSurfaceRaster());
  impl->BuildTexture();
  impl->BuildSensorTables();
  return Renderer(std::move(impl));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

const RenderOptions& Renderer::options() const {
  return impl_->options;
}
const ObserverOptions& Renderer::sensor() const {
  return impl_->sensor;
}

double Renderer::TrueDepth(const Eigen::Isometry3d& T_world_camera, int u, int v) const {
  const CameraIntrinsics& K = impl_->sensor.intrinsics;
  const Eigen::Vector3d d_c((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
  const Eigen::Vector3d d = (T_world_camera.linear() * d_c).normalized();
  const Impl::Hit h =
      impl_->Intersect(T_world_camera.translation(), d, impl_->options.far_distance);
  return h.hit ? h.t / d_c.norm() : 0.0;
}

RgbdImage Renderer::Render(const Eigen::Isometry3d& T_world_camera, const CameraTwist& twist,
                           int frame_index) const {
  const Impl& m = *impl_;
  const CameraIntrinsics& K = m.sensor.intrinsics;
  const int W = K.width, H = K.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const double focal = std::sqrt(K.fx * K.fy);
  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  std::vector<float> linear(3 * N);
  std::vector<float> z_true(N);
  RgbdImage out;
  out.width = W;
  out.height = H;
  out.depth.assign(N, 0.0f);
  std::size_t water = 0;

  // Shade each pixel; its depth z (noise-free, noise below) unless it sees water or is out of
  // range.
  Impl::PrimaryRow row(W);
  for (int v = 0; v < H; ++v) {
    m.TracePrimaryRow(origin, R, v, &row);
    for (int u = 0; u < W; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * W + u;
      const Eigen::Vector3d& d = row.dirs[static_cast<std::size_t>(u)];
      const Impl::Hit h = m.Resolve(origin, d, row.rays[static_cast<std::size_t>(u)]);
      const Impl::Rgb c = m.Shade(h, d, focal);
      for (int k = 0; k < 3; ++k) linear[3 * p + k] = c[static_cast<std::size_t>(k)];
      z_true[p] = h.hit ? static_cast<float>(h.t / row.dnorm[static_cast<std::size_t>(u)]) : 0.0f;
      if (h.hit && h.material == Impl::Material::kWater) {
        ++water;
        continue;  // no depth on water
      }
      const double z = z_true[p];
      if (!h.hit || z < K.min_range || z > K.max_range) continue;
      out.depth[p] = static_cast<float>(z);
    }
  }
  out.water_share = static_cast<double>(water) / static_cast<double>(N);
  m.AddDepthNoise(frame_index, &out.depth);

  // Motion blur along each pixel's image velocity (see the header).
  const std::vector<float> blurred = m.MotionBlur(linear, z_true, twist);
  const std::vector<float>& final_linear = blurred.empty() ? linear : blurred;
  out.rgb.resize(3 * N);
  for (std::size_t q = 0; q < 3 * N; ++q) out.rgb[q] = m.Encode(final_linear[q]);
  return out;
}

}  // namespace vantage::sim
