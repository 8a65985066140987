#include "experiment_settings.h"

#include <array>
#include <cmath>
#include <numbers>

#include "vantage/common/enum_names.h"
#include "vantage/experiments/experiment.h"

namespace vantage {
namespace internal {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The keys whose members are derived (a rate from a period, focal lengths from fields of view,
// one limit for both gimbal axes): read into these, then converted in ReadSettings.
struct ExperimentKeys {
  double offset = 0.0;
  double max_time = 0.0;
  double planning_rate = 5.0;
  AlignmentType alignment = AlignmentType::kSe3;
};
struct CameraGeometry {
  int width = 640;
  int height = 480;
  double fov_h = 69.0 * kDegToRad;
  double fov_v = 42.0 * kDegToRad;
};
struct GimbalLimits {
  double max_rate = 2.0;
  double max_accel = 8.0;
};

const OptionSchema<ExperimentKeys>& ExperimentSchema() {
  using O = ExperimentKeys;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "experiment.offset", .unit = "m",
                .doc = "trajectory offset Δ from the world's baseline (Sim1: ±0.6, ±0.3, 0)",
                .lo = -5.0, .hi = 5.0},
               &O::offset)
          .Add({.key = "experiment.max_time", .unit = "s",
                .doc = "stop a run after this simulated time; 0 = the whole trajectory", .lo = 0.0,
                .hi = 1e6},
               &O::max_time)
          .Add({.key = "experiment.planning_rate", .unit = "Hz", .doc = "planner cycles per second",
                .lo = 0.1, .hi = 100.0},
               &O::planning_rate)
          .Add({.key = "experiment.ape_alignment", .doc = "APE alignment of estimate to ground truth"},
               &O::alignment)
          // evo's -a/-s; scale-only alignment is not offered (an RGB-D estimate has metric scale).
          .Require({"experiment.ape_alignment"}, "must be none, se3 or sim3",
                   [](const O& o) { return o.alignment != AlignmentType::kScaleOnly; });
  return s;
}

const OptionSchema<CameraGeometry>& CameraGeometrySchema() {
  using O = CameraGeometry;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "camera.width", .unit = "px", .doc = "image width (Table I)", .lo = 16,
                .hi = 10000},
               &O::width)
          .Add({.key = "camera.height", .unit = "px", .doc = "image height (Table I)", .lo = 16,
                .hi = 10000},
               &O::height)
          .Add({.key = "camera.fov_h_deg", .unit = "deg", .doc = "horizontal field of view (Table I)",
                .lo = 1.0, .hi = 179.0, .scale = kDegToRad},
               &O::fov_h)
          .Add({.key = "camera.fov_v_deg", .unit = "deg", .doc = "vertical field of view (Table I)",
                .lo = 1.0, .hi = 179.0, .scale = kDegToRad},
               &O::fov_v);
  return s;
}

const OptionSchema<sim::ObserverOptions>& ObserverSchema() {
  using O = sim::ObserverOptions;
  static const OptionSchema<CameraIntrinsics> intrinsics = OptionSchema<CameraIntrinsics>().Add(
      {.key = "camera.max_range", .unit = "m", .doc = "maximum sensor range (Table I)", .lo = 0.5,
       .hi = 100.0},
      &CameraIntrinsics::max_range);
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::intrinsics, intrinsics)
          .Add({.key = "camera.max_features", .doc = "features per frame (ORB-SLAM2's nFeatures)",
                .lo = 10, .hi = 100000},
               &O::max_features)
          .Add({.key = "camera.pixel_noise_persistent", .unit = "px",
                .doc = "keypoint noise fixed per landmark and level (× 1.2^level)", .lo = 0.0,
                .hi = 100.0},
               &O::pixel_noise_persistent)
          .Add({.key = "camera.pixel_noise_frame", .unit = "px",
                .doc = "keypoint noise fresh per frame (× 1.2^level)", .lo = 0.0, .hi = 100.0},
               &O::pixel_noise_frame)
          .Add({.key = "camera.disparity_noise_persistent", .unit = "px",
                .doc = "Kinect-type disparity noise fixed per landmark", .lo = 0.0, .hi = 10.0},
               &O::disparity_noise_persistent)
          .Add({.key = "camera.disparity_noise_frame", .unit = "px",
                .doc = "disparity noise fresh per frame", .lo = 0.0, .hi = 10.0},
               &O::disparity_noise_frame)
          .Add({.key = "camera.disparity_step", .unit = "px",
                .doc = "disparity quantisation (Kinect: 1/8 px); 0 = none", .lo = 0.0, .hi = 10.0},
               &O::disparity_step)
          .Add({.key = "camera.depth_scale_error",
                .doc = "reported/true depth − 1, unknown to the estimator", .lo = -0.49, .hi = 0.49},
               &O::depth_scale_error)
          .Add({.key = "camera.water_reflections",
                .doc = "object landmarks mirrored in water (Fresnel contrast, no depth)"},
               &O::water_reflections)
          .Add({.key = "camera.ripple_slope_sigma", .unit = "rad",
                .doc = "per-axis water surface slope of the reflection jitter", .lo = 0.0, .hi = 1.0},
               &O::ripple_slope_sigma)
          .Add({.key = "camera.descriptor_flip",
                .doc = "per-bit flip probability of an observed ORB descriptor", .lo = 0.0, .hi = 0.5},
               &O::descriptor_flip)
          .Add({.key = "camera.descriptor_flip_blur",
                .doc = "added flip probability per 3 px of motion blur", .lo = 0.0, .hi = 10.0},
               &O::descriptor_flip_blur)
          .Add({.key = "camera.exposure_time", .unit = "s", .doc = "sets motion blur", .lo = 0.0,
                .hi = 0.2},
               &O::exposure_time)
          .Add({.key = "camera.detection_repeatability",
                .doc = "correlation of a landmark's detection across frames", .lo = 0.0, .hi = 1.0},
               &O::detection_repeatability);
  return s;
}

const OptionSchema<sim::SimulatorOptions>& SimulatorSchema() {
  using O = sim::SimulatorOptions;
  static const OptionSchema<sim::RobotOptions> robot =
      OptionSchema<sim::RobotOptions>()
          .Add({.key = "robot.speed", .unit = "m/s", .doc = "base speed along the path", .lo = 0.05,
                .hi = 20.0},
               &sim::RobotOptions::speed)
          .Add({.key = "robot.vibration_amplitude", .unit = "rad",
                .doc = "base angular vibration amplitude (not in the paper)", .lo = 0.0, .hi = 0.5},
               &sim::RobotOptions::vibration_amplitude);
  static const OptionSchema<sim::GimbalOptions> gimbal = OptionSchema<sim::GimbalOptions>().Add(
      {.key = "gimbal.stabilize_pitch", .doc = "pitch held against base swing (Sec. IV-D)"},
      &sim::GimbalOptions::stabilize_pitch);
  static const OptionSchema<sim::RenderOptions> render =
      OptionSchema<sim::RenderOptions>()
          .Add({.key = "camera.image_motion_blur",
                .doc = "images: per-pixel blur along the image velocity during the exposure"},
               &sim::RenderOptions::motion_blur)
          .Add({.key = "camera.image_mesh_step", .unit = "m", .doc = "images: terrain triangle grid",
                .lo = 0.01, .hi = 1.0},
               &sim::RenderOptions::terrain_mesh_step);
  static const OptionSchema<sim::ImageObserverOptions> images =
      OptionSchema<sim::ImageObserverOptions>().Include(&sim::ImageObserverOptions::render, render);
  static const OptionSchema<O> s =
      OptionSchema<O>()
          // At most the gimbal's control rate (sim::GimbalOptions, 100 Hz): one frame per step.
          .Add({.key = "camera.rate", .unit = "Hz", .doc = "frame rate (a typical RGB-D rate)",
                .lo = 1.0, .hi = sim::GimbalOptions{}.control_rate},
               &O::camera_rate)
          .Include(&O::robot, robot)
          .Include(&O::observer, ObserverSchema())
          .Include(&O::gimbal, gimbal)
          .Add({.key = "gimbal.initial_pitch_deg", .unit = "deg",
                .doc = "initial depression of the optical axis", .lo = -30.0, .hi = 80.0,
                .scale = kDegToRad},
               &O::initial_pitch)
          // The camera backend (issue 14, docs/simulation.md "Image-level sensing"): declared
          // without a YAML default, so configurations that do not set them keep their text
          // and run ids.
          .Add({.key = "camera.model",
                .doc = "camera backend: features (the feature-level model) | images (rendered "
                       "RGB-D frames through OpenCV ORB, ~10x slower)"},
               &O::camera_model)
          .Include(&O::images, images)
          .Add({.key = "gimbal.encoder_bits",
                .doc = "joint encoder resolution 2π/2^bits (AS5048A: 14 bit); 0 = exact", .lo = 0,
                .hi = 32},
               &O::encoder_bits);
  return s;
}

const OptionSchema<GimbalLimits>& GimbalLimitsSchema() {
  using O = GimbalLimits;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "gimbal.max_rate", .unit = "rad/s", .doc = "joint rate limit, both axes",
                .lo = 0.01, .hi = 100.0},
               &O::max_rate)
          .Add({.key = "gimbal.max_accel", .unit = "rad/s²",
                .doc = "joint acceleration limit, both axes", .lo = 0.01, .hi = 1000.0},
               &O::max_accel);
  return s;
}

const OptionSchema<SlamOptions>& SlamSchema() {
  using O = SlamOptions;
  static const OptionSchema<O> s =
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
  return s;
}


}  // namespace

StatusOr<Settings> ReadSettings(const Config& c, std::uint64_t seed) {
  Settings s;
  ExperimentKeys e;
  VANTAGE_RETURN_IF_ERROR(ExperimentSchema().Read(c, &e));
  s.offset = e.offset;
  s.max_time = e.max_time;
  s.planning_period = 1.0 / e.planning_rate;
  s.alignment = e.alignment;

  s.sim.seed = seed;
  VANTAGE_RETURN_IF_ERROR(SimulatorSchema().Read(c, &s.sim));
  CameraGeometry g;
  VANTAGE_RETURN_IF_ERROR(CameraGeometrySchema().Read(c, &g));
  CameraIntrinsics& cam = s.sim.observer.intrinsics;
  cam.width = g.width;
  cam.height = g.height;
  cam.fx = 0.5 * cam.width / std::tan(0.5 * g.fov_h);
  cam.fy = 0.5 * cam.height / std::tan(0.5 * g.fov_v);
  cam.cx = 0.5 * cam.width;
  cam.cy = 0.5 * cam.height;
  GimbalLimits limits;
  VANTAGE_RETURN_IF_ERROR(GimbalLimitsSchema().Read(c, &limits));
  s.sim.gimbal.yaw.max_rate = s.sim.gimbal.pitch.max_rate = limits.max_rate;
  s.sim.gimbal.yaw.max_accel = s.sim.gimbal.pitch.max_accel = limits.max_accel;
  VANTAGE_RETURN_IF_ERROR(SlamSchema().Read(c, &s.slam));
  VANTAGE_RETURN_IF_ERROR(InformationMapOptions::Schema().Read(c, &s.map));

  StatusOr<std::string> planner = c.GetChoice("planner.name", PlannerNames());
  if (!planner.ok()) return planner.status();
  s.planner = *planner;
  // Every planner's options are read (types and ranges), so that e.g.
  // `--set horizon.length=10000` is an error naming the key even for a planner that does not
  // use it.
  VANTAGE_RETURN_IF_ERROR(CheckPlannerOptions(c));
  s.planner_options = c;
  // The planner knows the robot's own gimbal geometry (not a ground-truth leak) and the run's
  // seed (mst).
  s.planner_environment.gimbal_mount = s.sim.gimbal.mount_translation;
  s.planner_environment.seed = seed;

  StatusOr<std::pair<std::string, std::string>> world_text = ResolveWorldText(c);
  if (!world_text.ok()) return world_text.status();
  StatusOr<sim::WorldConfig> world =
      sim::LoadWorldConfigFromString(world_text->first, world_text->second);
  if (!world.ok()) return world.status();
  s.world = std::move(*world);

  std::string why;
  if (!s.sim.IsValid(&why)) return Status::InvalidArgument("simulator options: " + why);
  if (!s.slam.IsValid(&why)) return Status::InvalidArgument("slam options: " + why);
  if (!s.map.IsValid(&why)) return Status::InvalidArgument("map options: " + why);
  return s;
}

std::vector<OptionInfo> SettingsOptionInfo() {
  std::vector<OptionInfo> out;
  for (std::vector<OptionInfo> part :
       {ExperimentSchema().Describe(), SimulatorSchema().Describe(), CameraGeometrySchema().Describe(),
        GimbalLimitsSchema().Describe(), SlamSchema().Describe(), InformationMapOptions::Schema().Describe()}) {
    for (OptionInfo& i : part) out.push_back(std::move(i));
  }
  return out;
}

}  // namespace internal
}  // namespace vantage
