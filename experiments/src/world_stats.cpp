#include "vantage/experiments/world_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "vantage/experiments/json_number.h"
#include "vantage/experiments/sim/simulator.h"

namespace vantage {
namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

ImageClass ClassOfHit(const std::optional<sim::RayHit>& hit) {
  if (!hit) return ImageClass::kOutOfRange;
  switch (hit->surface) {
    case sim::SurfaceClass::kWater:
      return ImageClass::kWater;
    case sim::SurfaceClass::kGrass:
      return ImageClass::kGrass;
    case sim::SurfaceClass::kTextureless:
      return ImageClass::kTextureless;
    case sim::SurfaceClass::kObject:
      return ImageClass::kObject;
  }
  return ImageClass::kOutOfRange;
}

}  // namespace

double ImageShares::Sum() const {
  double s = 0.0;
  for (double v : share) s += v;
  return s;
}

ImageShares ComputeImageShares(const sim::RayCaster& caster, const CameraIntrinsics& camera,
                               const Eigen::Isometry3d& T_world_camera, int stride) {
  stride = std::max(stride, 1);
  const int W = camera.width, H = camera.height;
  const Eigen::Matrix3d& R = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  std::array<double, kNumImageClasses> area{};
  for (int v0 = 0; v0 < H; v0 += stride) {
    const int v1 = std::min(v0 + stride, H);
    const double v = 0.5 * (v0 + v1);
    for (int u0 = 0; u0 < W; u0 += stride) {
      const int u1 = std::min(u0 + stride, W);
      const double u = 0.5 * (u0 + u1);
      const Eigen::Vector3d ray_c =
          Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0)
              .normalized();
      // Depth limit z_c <= max_range is a ray-length limit of max_range / ray_c.z.
      const std::optional<sim::RayHit> hit =
          caster.Cast(origin, R * ray_c, camera.max_range / ray_c.z());
      area[static_cast<int>(ClassOfHit(hit))] += static_cast<double>((u1 - u0) * (v1 - v0));
    }
  }
  ImageShares s;
  const double total = static_cast<double>(W) * H;
  for (int k = 0; k < kNumImageClasses; ++k) s.share[k] = area[k] / total;
  return s;
}

bool WorldStatsOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isfinite(offset) || std::abs(offset) > 5.0)
    return fail("offset must be finite and within [-5, 5] m (got " + Fixed(offset, 3) + ")");
  if (!std::isfinite(yaw) || std::abs(yaw) > std::numbers::pi)
    return fail("yaw must be within [-pi, pi] rad (got " + Fixed(yaw, 3) + ")");
  if (pitch) {
    // The simulator's range of gimbal.initial_pitch_deg, where --pitch goes.
    sim::SimulatorOptions so;
    so.initial_pitch = *pitch;
    std::string problem;
    if (!sim::SimulatorOptions::Schema().Check(so, &problem)) {
      return fail("pitch " + Fixed(*pitch, 3) + " rad: " + problem);
    }
  }
  if (stride < 1 || stride > 64) return fail("stride must be in [1, 64] px");
  if (!(water_threshold > 0.0 && water_threshold <= 1.0))
    return fail("water threshold must be in (0, 1]");
  return true;
}

WorldStatsSummary SummarizeWorldStats(const std::vector<WorldStatsFrame>& frames,
                                      double water_threshold) {
  WorldStatsSummary s;
  s.frames = static_cast<int>(frames.size());
  s.water_threshold = water_threshold;
  if (frames.empty()) return s;
  s.path_length = frames.back().arc_length;
  for (int k = 0; k < kNumImageClasses; ++k) {
    ClassSummary& c = s.classes[k];
    c.min = 1.0;
    c.max = 0.0;
    double sum = 0.0;
    for (const WorldStatsFrame& f : frames) {
      sum += f.shares.share[k];
      c.min = std::min(c.min, f.shares.share[k]);
      c.max = std::max(c.max, f.shares.share[k]);
    }
    c.mean = sum / static_cast<double>(frames.size());
  }
  int above = 0, no_grass = 0, run = 0, longest = 0;
  for (const WorldStatsFrame& f : frames) {
    if (f.shares[ImageClass::kGrass] < 0.01) ++no_grass;
    if (f.shares[ImageClass::kWater] >= water_threshold) {
      ++above;
      longest = std::max(longest, ++run);
    } else {
      run = 0;
    }
  }
  const double n = static_cast<double>(frames.size());
  s.frames_water_above = above / n;
  s.frames_without_grass = no_grass / n;
  s.longest_water_stretch = frames.size() > 1 ? longest * s.path_length / (n - 1) : 0.0;
  return s;
}

StatusOr<WorldStats> ComputeWorldStats(const sim::WorldConfig& config,
                                       const WorldStatsOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Status::InvalidArgument(why);
  // The camera poses do not depend on the landmarks, so the world is built without them (the
  // surfaces, terrain and objects are the same).
  sim::WorldOptions wo = config.world;
  wo.grass.keypoint_density = 0.0;
  wo.textureless.keypoint_density = 0.0;
  for (sim::ObjectSpec& o : wo.objects) o.model.keypoint_density = 0.0;
  StatusOr<sim::World> world = sim::World::Create(wo);
  if (!world.ok()) return Status::InvalidArgument(config.source + ": " + world.status().message());
  StatusOr<sim::Polyline> path = config.TrajectoryWithOffset(options.offset);
  if (!path.ok())
    return Status::InvalidArgument(config.source + ": offset " + Fixed(options.offset, 3) +
                                   " m: " + path.status().message());
  // Polyline::Offset does not detect folding (an offset beyond a corner's radius of curvature):
  // every vertex of a proper offset path is at least |offset| from the baseline.
  for (const Eigen::Vector2d& v : path->vertices()) {
    if (config.baseline.DistanceTo(v) < std::abs(options.offset) - 1e-6)
      return Status::InvalidArgument(
          config.source + ": offset " + Fixed(options.offset, 3) +
          " m folds the trajectory (a corner's radius is smaller than the offset)");
  }

  sim::SimulatorOptions so;
  so.seed = options.seed;
  so.initial_yaw = options.yaw;
  if (options.pitch) so.initial_pitch = *options.pitch;
  StatusOr<sim::Simulator> sim = sim::Simulator::Create(&*world, *path, so);
  if (!sim.ok()) return Status::InvalidArgument(config.source + ": " + sim.status().message());

  WorldStats stats;
  stats.world = config.world.name;
  stats.source = config.source;
  stats.options = options;
  stats.pitch = so.initial_pitch;
  const sim::RayCaster caster(*world);
  const CameraIntrinsics& camera = so.observer.intrinsics;
  while (!sim->Done()) {
    StatusOr<sim::SimulatedFrame> f = sim->NextFrame();
    if (!f.ok()) return f.status();
    WorldStatsFrame row;
    row.index = static_cast<int>(stats.frames.size());
    row.time = f->base.time;
    row.arc_length = f->base.arc_length;
    row.camera_position = f->T_world_camera.translation();
    const Eigen::Vector3d axis = f->T_world_camera.linear().col(2);
    row.camera_heading = std::atan2(axis.y(), axis.x());
    row.shares = ComputeImageShares(caster, camera, f->T_world_camera, options.stride);
    stats.frames.push_back(row);
  }
  stats.summary = SummarizeWorldStats(stats.frames, options.water_threshold);
  return stats;
}

std::string WorldStatsText(const WorldStats& s) {
  std::ostringstream o;
  const WorldStatsSummary& m = s.summary;
  o << "world\t" << s.world << " (" << s.source << ")\n";
  o << "offset\t" << Fixed(s.options.offset, 3) << " m\n";
  o << "camera\tfixed yaw " << Fixed(s.options.yaw, 3) << " rad, depression "
    << Fixed(s.pitch, 3) << " rad, stride " << s.options.stride << " px\n";
  o << "frames\t" << m.frames << " over " << Fixed(m.path_length, 1) << " m\n";
  o << "share\tmean\tmin\tmax\n";
  for (int k = 0; k < kNumImageClasses; ++k) {
    const ClassSummary& c = m.classes[k];
    o << vantage::Name(static_cast<ImageClass>(k)) << "\t" << Fixed(c.mean, 4) << "\t"
      << Fixed(c.min, 4) << "\t" << Fixed(c.max, 4) << "\n";
  }
  o << "frames with water >= " << Fixed(100.0 * m.water_threshold, 0) << " %\t"
    << Fixed(100.0 * m.frames_water_above, 1) << " %\n";
  o << "longest such stretch\t" << Fixed(m.longest_water_stretch, 1) << " m\n";
  o << "frames with grass < 1 %\t" << Fixed(100.0 * m.frames_without_grass, 1) << " %\n";
  return o.str();
}

std::string WorldStatsJson(const WorldStats& s) {
  // ordered_json: the keys in the order of the struct; numbers as run records write them.
  const WorldStatsSummary& m = s.summary;
  nlohmann::ordered_json shares = nlohmann::ordered_json::object();
  for (int k = 0; k < kNumImageClasses; ++k) {
    const ClassSummary& c = m.classes[k];
    shares[std::string(vantage::Name(static_cast<ImageClass>(k)))] = {{"mean", JsonNumber(c.mean)},
                                                          {"min", JsonNumber(c.min)},
                                                          {"max", JsonNumber(c.max)}};
  }
  nlohmann::ordered_json j;
  j["world"] = s.world;
  j["source"] = s.source;
  j["offset"] = JsonNumber(s.options.offset);
  j["yaw"] = JsonNumber(s.options.yaw);
  j["pitch"] = JsonNumber(s.pitch);
  j["stride"] = s.options.stride;
  j["seed"] = s.options.seed;
  j["frames"] = m.frames;
  j["path_length"] = JsonNumber(m.path_length);
  j["shares"] = std::move(shares);
  j["water_threshold"] = JsonNumber(m.water_threshold);
  j["frames_water_above"] = JsonNumber(m.frames_water_above);
  j["longest_water_stretch"] = JsonNumber(m.longest_water_stretch);
  j["frames_without_grass"] = JsonNumber(m.frames_without_grass);
  // UTF-8 as is; bytes that are no UTF-8 (a world file's name) become U+FFFD, not an exception.
  return j.dump(2, ' ', /*ensure_ascii=*/false, nlohmann::ordered_json::error_handler_t::replace) +
         "\n";
}

std::string WorldStatsCsv(const WorldStats& s) {
  std::ostringstream o;
  o << "frame,time,arc_length,x,y,z,heading";
  for (int k = 0; k < kNumImageClasses; ++k) o << "," << vantage::Name(static_cast<ImageClass>(k));
  o << "\n";
  for (const WorldStatsFrame& f : s.frames) {
    o << f.index << "," << Fixed(f.time, 4) << "," << Fixed(f.arc_length, 4) << ","
      << Fixed(f.camera_position.x(), 4) << "," << Fixed(f.camera_position.y(), 4) << ","
      << Fixed(f.camera_position.z(), 4) << "," << Fixed(f.camera_heading, 5);
    for (double v : f.shares.share) o << "," << Fixed(v, 6);
    o << "\n";
  }
  return o.str();
}

}  // namespace vantage
