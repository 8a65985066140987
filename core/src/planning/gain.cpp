#include "vantage/planning/gain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "vantage/map/information_map.h"

namespace vantage {
namespace {

// floor/ceil of a cell coordinate clamped into [-1, n] before the conversion to int (far-away
// queries must not overflow the cast).
// The slack keeps cells whose centre lies exactly on the query boundary up to rounding (the
// exact distance test decides).
constexpr double kCellSlack = 1e-9;
int FloorCell(double v, int n) {
  return static_cast<int>(std::floor(std::clamp(v + kCellSlack, -1.0, static_cast<double>(n))));
}
int CeilCell(double v, int n) {
  return static_cast<int>(std::ceil(std::clamp(v - kCellSlack, -1.0, static_cast<double>(n))));
}

}  // namespace

const char* GainNormalizationName(GainNormalization n) {
  switch (n) {
    case GainNormalization::kNone:
      return "none";
    case GainNormalization::kMaxInformation:
      return "max";
  }
  return "unknown";
}

bool GainOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(neighborhood_radius >= 0.0) || !std::isfinite(neighborhood_radius)) {
    return fail("gain.neighborhood_radius must be finite and >= 0");
  }
  if (!(motion_penalty >= 0.0) || !std::isfinite(motion_penalty)) {
    return fail("gain.motion_penalty must be finite and >= 0");
  }
  if (!(surface_search_radius >= 0.0) || !std::isfinite(surface_search_radius)) {
    return fail("gain.surface_search_radius must be finite and >= 0");
  }
  return true;
}

LocalInformation LocalInformation::Gather(const InformationMap& map, const Eigen::Vector3d& center,
                                          double radius) {
  LocalInformation local;
  local.fisher_ = map.options().fisher;
  local.resolution_ = map.resolution();
  std::vector<VoxelKey> keys;
  map.ForEachVoxelWithin(center, radius, [&](const VoxelView& v) {
    keys.push_back(v.key);
    local.centers_.push_back(v.center);
    local.distribution_.push_back(v.distribution);
  });
  if (keys.empty()) return local;
  int lo[3] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
               std::numeric_limits<int>::max()};
  int hi[3] = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
               std::numeric_limits<int>::min()};
  auto key_of = [](const VoxelKey& k, int axis) {
    return axis == 0 ? int{k.x} : axis == 1 ? int{k.y} : int{k.z};
  };
  for (const VoxelKey& k : keys) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], key_of(k, a));
      hi[a] = std::max(hi[a], key_of(k, a));
    }
  }
  for (int a = 0; a < 3; ++a) local.dims_[a] = hi[a] - lo[a] + 1;
  const VoxelKey lo_key{static_cast<std::uint16_t>(lo[0]), static_cast<std::uint16_t>(lo[1]),
                        static_cast<std::uint16_t>(lo[2])};
  local.origin_ = map.CenterOf(lo_key);
  local.cells_.assign(static_cast<size_t>(local.dims_[0]) * local.dims_[1] * local.dims_[2], -1);
  local.column_top_.assign(static_cast<size_t>(local.dims_[0]) * local.dims_[1], -1);
  for (size_t i = 0; i < keys.size(); ++i) {
    const int x = keys[i].x - lo[0], y = keys[i].y - lo[1], z = keys[i].z - lo[2];
    local.cells_[static_cast<size_t>(local.CellIndex(x, y, z))] = static_cast<int>(i);
    int& top = local.column_top_[static_cast<size_t>(y * local.dims_[0] + x)];
    top = std::max(top, z);
  }
  local.weighted_.assign(keys.size(), 0.0);
  return local;
}

void LocalInformation::SetCamera(const Eigen::Vector3d& camera) const {
  if (camera == camera_) return;
  camera_ = camera;
  for (size_t i = 0; i < centers_.size(); ++i) {
    weighted_[i] = distribution_[i] * FisherInformation(fisher_, camera, centers_[i]);
  }
}

double LocalInformation::NeighborhoodInformation(const Eigen::Vector3d& camera,
                                                 const Eigen::Vector3d& p, double radius) const {
  if (empty()) return 0.0;
  SetCamera(camera);
  const double r2 = radius * radius;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    // Local cell c has centre origin + c·resolution.
    lo[a] = std::max(0, CeilCell((p[a] - radius - origin_[a]) / resolution_, dims_[a]));
    hi[a] = std::min(dims_[a] - 1, FloorCell((p[a] + radius - origin_[a]) / resolution_, dims_[a]));
    if (lo[a] > hi[a]) return 0.0;
  }
  double sum = 0.0;
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const int i = cells_[static_cast<size_t>(CellIndex(x, y, z))];
        if (i < 0) continue;
        if ((centers_[static_cast<size_t>(i)] - p).squaredNorm() <= r2) {
          sum += weighted_[static_cast<size_t>(i)];
        }
      }
    }
  }
  return sum;
}

std::optional<double> LocalInformation::SurfaceHeight(double x, double y, double radius) const {
  if (empty()) return std::nullopt;
  const double r2 = radius * radius;
  const int x0 = std::max(0, CeilCell((x - radius - origin_.x()) / resolution_, dims_[0]));
  const int x1 =
      std::min(dims_[0] - 1, FloorCell((x + radius - origin_.x()) / resolution_, dims_[0]));
  const int y0 = std::max(0, CeilCell((y - radius - origin_.y()) / resolution_, dims_[1]));
  const int y1 =
      std::min(dims_[1] - 1, FloorCell((y + radius - origin_.y()) / resolution_, dims_[1]));
  int best = -1;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      const int top = column_top_[static_cast<size_t>(cy * dims_[0] + cx)];
      if (top <= best) continue;
      const double dx = origin_.x() + cx * resolution_ - x;
      const double dy = origin_.y() + cy * resolution_ - y;
      if (dx * dx + dy * dy <= r2) best = top;
    }
  }
  if (best < 0) return std::nullopt;
  return origin_.z() + best * resolution_;
}

void LocalInformation::ForEachWeighted(
    const Eigen::Vector3d& camera,
    const std::function<void(const Eigen::Vector3d&, double)>& f) const {
  if (empty()) return;
  SetCamera(camera);
  for (size_t i = 0; i < centers_.size(); ++i) f(centers_[i], weighted_[i]);
}

double LandingHeight(const LocalInformation& local, double x, double y, double ground_height,
                     const GainOptions& options) {
  return local.SurfaceHeight(x, y, options.surface_search_radius).value_or(ground_height);
}

int SampleGrid::BestIndex() const {
  return static_cast<int>(std::max_element(gains.begin(), gains.end()) - gains.begin());
}

double SampleGrid::MaxInformation() const {
  return information.empty() ? 0.0 : *std::max_element(information.begin(), information.end());
}

SampleGrid EvaluateSampleGrid(const LocalInformation& local, const Eigen::Vector3d& camera,
                              double motion_yaw, double ground_height,
                              const SamplingOptions& sampling, const GainOptions& options) {
  SampleGrid g;
  g.camera = camera;
  g.motion_yaw = motion_yaw;
  g.num_circles = sampling.num_circles();
  g.points_per_circle = sampling.points_per_circle();
  for (int i = 0; i < g.num_circles; ++i) g.radii.push_back(sampling.Radius(i));
  for (int j = 0; j < g.points_per_circle; ++j) g.angles.push_back(sampling.Angle(j));
  const size_t n = static_cast<size_t>(g.num_circles) * static_cast<size_t>(g.points_per_circle);
  g.points.reserve(n);
  g.information.reserve(n);
  g.gains.reserve(n);
  for (int i = 0; i < g.num_circles; ++i) {
    for (int j = 0; j < g.points_per_circle; ++j) {
      const Eigen::Vector2d xy =
          camera.head<2>() + SampleOffset(g.radii[static_cast<size_t>(i)],
                                          g.angles[static_cast<size_t>(j)], motion_yaw);
      const Eigen::Vector3d p(xy.x(), xy.y(),
                              LandingHeight(local, xy.x(), xy.y(), ground_height, options));
      const double s = local.NeighborhoodInformation(camera, p, options.neighborhood_radius);
      const double theta = std::abs(g.angles[static_cast<size_t>(j)]);
      g.points.push_back(p);
      g.information.push_back(s);
      g.gains.push_back(s * (1.0 - options.motion_penalty * theta / std::numbers::pi));
    }
  }
  return g;
}

double NormalizeGains(const GainOptions& options, std::span<SampleGrid* const> grids) {
  if (options.normalization == GainNormalization::kNone) return 1.0;
  double max_info = 0.0;
  for (const SampleGrid* g : grids) max_info = std::max(max_info, g->MaxInformation());
  if (!(max_info > 0.0)) return 0.0;
  const double scale = 1.0 / max_info;
  for (SampleGrid* g : grids) {
    for (double& v : g->information) v *= scale;
    for (double& v : g->gains) v *= scale;
  }
  return scale;
}

}  // namespace vantage
