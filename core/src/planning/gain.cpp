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

const OptionSchema<GainOptions>& GainOptions::Schema() {
  using O = GainOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "gain.d_n", .unit = "m",
                .doc = "neighbourhood radius d_n of Eq. 12 (not in the paper: 2 voxels)", .lo = 0.0},
               &O::neighborhood_radius)
          .Add({.key = "gain.motion_penalty",
                .doc = "κ in λ_d = κ·(Σ I)/π (Eq. 11; κ = 1 is the paper's λ_d)", .lo = 0.0},
               &O::motion_penalty)
          .Add({.key = "gain.penalty",
                .doc = "which I λ_d reads: the sample's S, the circle mean or the cycle's mean"},
               &O::penalty_reading)
          .Add({.key = "gain.normalization",
                .doc = "gain normalisation: none or divide by the largest Σ I"},
               &O::normalization)
          .Add({.key = "gain.surface_search_radius", .unit = "m",
                .doc = "radius searched for the surface below a sample point", .lo = 0.0},
               &O::surface_search_radius)
          .Add({.key = "gain.layer",
                .doc = "map layer summed by the gain: I^F, I^D or I = I^D·I^F (Eq. 9; Fig. 7)"},
               &O::layer);
  return s;
}

void LocalInformation::MakeBox(const InformationMap& map, const Eigen::Vector3d& center,
                               double radius, bool known) {
  map_ = nullptr;
  fisher_ = map.options().fisher;
  resolution_ = map.resolution();
  cells_.clear();
  columns_.clear();
  centers_.clear();
  distribution_.clear();
  weighted_.clear();
  weight_stamp_.clear();
  stamp_ = 0;
  camera_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  dims_[0] = dims_[1] = dims_[2] = 0;
  if (!center.allFinite() || !std::isfinite(radius) || radius < 0.0) return;
  const auto lo = map.KeyOf(center - Eigen::Vector3d::Constant(radius));
  const auto hi = map.KeyOf(center + Eigen::Vector3d::Constant(radius));
  if (!lo || !hi) return;  // outside the key range: nothing to see
  key_origin_[0] = lo->x;
  key_origin_[1] = lo->y;
  key_origin_[2] = lo->z;
  dims_[0] = hi->x - lo->x + 1;
  dims_[1] = hi->y - lo->y + 1;
  dims_[2] = hi->z - lo->z + 1;
  origin_ = map.CenterOf(*lo);
  cells_.assign(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2], kEmpty);
  Column initial;
  initial.known = known;
  initial.top = std::numeric_limits<double>::quiet_NaN();
  columns_.assign(static_cast<size_t>(dims_[0]) * dims_[1], initial);
}

void LocalInformation::AddVoxel(int x, int y, int z, const Eigen::Vector3d& center,
                                double distribution) const {
  cells_[static_cast<size_t>(CellIndex(x, y, z))] = static_cast<int>(centers_.size());
  centers_.push_back(center);
  distribution_.push_back(distribution);
  weighted_.push_back(0.0);
  weight_stamp_.push_back(0);
  Column& column = columns_[static_cast<size_t>(ColumnIndex(x, y))];
  if (column.z_lo > column.z_hi) {
    column.z_lo = column.z_hi = z;
  } else {
    column.z_lo = std::min(column.z_lo, z);
    column.z_hi = std::max(column.z_hi, z);
  }
}

LocalInformation LocalInformation::Gather(const InformationMap& map, const Eigen::Vector3d& center,
                                          double radius) {
  LocalInformation local;
  local.MakeBox(map, center, radius, /*known=*/true);
  if (local.cells_.empty()) return local;
  map.ForEachVoxelWithin(center, radius, [&](const VoxelView& v) {
    const int x = v.key.x - local.key_origin_[0];
    const int y = v.key.y - local.key_origin_[1];
    const int z = v.key.z - local.key_origin_[2];
    if (x < 0 || y < 0 || z < 0 || x >= local.dims_[0] || y >= local.dims_[1] ||
        z >= local.dims_[2]) {
      return;  // cannot happen for a ball inside its own box; guards rounding at the edges
    }
    local.AddVoxel(x, y, z, v.center, v.distribution);
    double& top = local.columns_[static_cast<size_t>(local.ColumnIndex(x, y))].top;
    if (std::isnan(top) || v.center.z() > top) top = v.center.z();
  });
  return local;
}

LocalInformation LocalInformation::OnDemand(const InformationMap& map,
                                            const Eigen::Vector3d& center, double radius) {
  LocalInformation local;
  local.ResetOnDemand(map, center, radius);
  return local;
}

void LocalInformation::ResetOnDemand(const InformationMap& map, const Eigen::Vector3d& center,
                                     double radius) {
  MakeBox(map, center, radius, /*known=*/false);
  map_ = &map;
}

const LocalInformation::Column& LocalInformation::FetchColumn(int x, int y) const {
  Column& column = columns_[static_cast<size_t>(ColumnIndex(x, y))];
  if (column.known) return column;
  column.known = true;
  const auto kx = static_cast<std::uint16_t>(x + key_origin_[0]);
  const auto ky = static_cast<std::uint16_t>(y + key_origin_[1]);
  const std::span<const std::uint16_t> z_keys = map_->ColumnKeys(kx, ky);
  if (z_keys.empty()) return column;
  const std::uint16_t top = *std::max_element(z_keys.begin(), z_keys.end());
  column.top = map_->CenterOf(VoxelKey{kx, ky, top}).z();
  for (const std::uint16_t kz : z_keys) {
    const int z = kz - key_origin_[2];
    if (z < 0 || z >= dims_[2]) continue;
    // I^D > 0 for every occupied voxel (μ > 0).
    const double d = map_->Distribution(VoxelKey{kx, ky, kz});
    if (d > 0.0) AddVoxel(x, y, z, origin_ + resolution_ * Eigen::Vector3d(x, y, z), d);
  }
  return column;
}

void LocalInformation::SetLayer(InformationLayer layer) {
  if (layer == layer_) return;
  layer_ = layer;
  ++stamp_;  // invalidates every cached weight
}

void LocalInformation::SelectCamera(const Eigen::Vector3d& camera) const {
  if (!(camera == camera_)) {
    camera_ = camera;
    ++stamp_;  // invalidates every cached weight
  }
}

double LocalInformation::CachedWeight(int voxel) const {
  const size_t i = static_cast<size_t>(voxel);
  if (weight_stamp_[i] != stamp_) {
    weight_stamp_[i] = stamp_;
    switch (layer_) {
      case InformationLayer::kFisher:
        weighted_[i] = FisherInformation(fisher_, camera_, centers_[i]);
        break;
      case InformationLayer::kDistribution:
        weighted_[i] = distribution_[i];
        break;
      case InformationLayer::kWeighted:
        weighted_[i] = distribution_[i] * FisherInformation(fisher_, camera_, centers_[i]);
        break;
    }
  }
  return weighted_[i];
}

double LocalInformation::Weight(int voxel, const Eigen::Vector3d& camera) const {
  SelectCamera(camera);
  return CachedWeight(voxel);
}

double LocalInformation::NeighborhoodInformation(const Eigen::Vector3d& camera,
                                                 const Eigen::Vector3d& p, double radius) const {
  if (cells_.empty()) return 0.0;
  const double r2 = radius * radius;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    // Local cell c has centre origin + c·resolution.
    lo[a] = std::max(0, CeilCell((p[a] - radius - origin_[a]) / resolution_, dims_[a]));
    hi[a] = std::min(dims_[a] - 1, FloorCell((p[a] + radius - origin_[a]) / resolution_, dims_[a]));
    if (lo[a] > hi[a]) return 0.0;
  }
  SelectCamera(camera);
  // Visit the occupied cells of the ball's bounding box, column by column.
  double sum = 0.0;
  for (int y = lo[1]; y <= hi[1]; ++y) {
    const double dy = origin_.y() + y * resolution_ - p.y();
    for (int x = lo[0]; x <= hi[0]; ++x) {
      const double dx = origin_.x() + x * resolution_ - p.x();
      const double dxy2 = dx * dx + dy * dy;
      if (dxy2 > r2) continue;
      const Column& stored = columns_[static_cast<size_t>(ColumnIndex(x, y))];
      const Column& column = stored.known ? stored : FetchColumn(x, y);
      // The ball's z range of this column is at most its bounding box's (2·d_n/resolution + 1
      // cells); the exact test below decides, so no per-column square root is needed.
      const int z0 = std::max(lo[2], column.z_lo);
      const int z1 = std::min(hi[2], column.z_hi);
      const int* cells = cells_.data() + CellIndex(x, y, 0);
      for (int z = z0; z <= z1; ++z) {
        const int i = cells[z];
        if (i < 0) continue;
        const double dz_cell = origin_.z() + z * resolution_ - p.z();
        if (dxy2 + dz_cell * dz_cell > r2) continue;  // exact test (the slack above is 1e-9)
        sum += CachedWeight(i);
      }
    }
  }
  return sum;
}

double LocalInformation::ColumnInformation(const Eigen::Vector3d& camera, const Eigen::Vector3d& p,
                                           int above, int below) const {
  if (cells_.empty()) return 0.0;
  int c[3];
  for (int a = 0; a < 3; ++a) {
    // Local cell c has centre origin + c·resolution: the cell containing p is the nearest one.
    const double u = std::round((p[a] - origin_[a]) / resolution_);
    if (!(u >= 0.0 && u < dims_[a])) return 0.0;
    c[a] = static_cast<int>(u);
  }
  const Column& stored = columns_[static_cast<size_t>(ColumnIndex(c[0], c[1]))];
  const Column& column = stored.known ? stored : FetchColumn(c[0], c[1]);
  const int z0 = std::max({0, c[2] - below, column.z_lo});
  const int z1 = std::min({dims_[2] - 1, c[2] + above, column.z_hi});
  if (z0 > z1) return 0.0;
  SelectCamera(camera);
  const int* cells = cells_.data() + CellIndex(c[0], c[1], 0);
  double sum = 0.0;
  for (int z = z0; z <= z1; ++z) {
    if (cells[z] >= 0) sum += CachedWeight(cells[z]);
  }
  return sum;
}

std::optional<double> LocalInformation::SurfaceHeight(double x, double y, double radius) const {
  if (cells_.empty()) return std::nullopt;
  const double r2 = radius * radius;
  const int x0 = std::max(0, CeilCell((x - radius - origin_.x()) / resolution_, dims_[0]));
  const int x1 =
      std::min(dims_[0] - 1, FloorCell((x + radius - origin_.x()) / resolution_, dims_[0]));
  const int y0 = std::max(0, CeilCell((y - radius - origin_.y()) / resolution_, dims_[1]));
  const int y1 =
      std::min(dims_[1] - 1, FloorCell((y + radius - origin_.y()) / resolution_, dims_[1]));
  std::optional<double> best;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      const double dx = origin_.x() + cx * resolution_ - x;
      const double dy = origin_.y() + cy * resolution_ - y;
      if (dx * dx + dy * dy > r2) continue;
      const double top = FetchColumn(cx, cy).top;
      if (!std::isnan(top) && (!best || top > *best)) best = top;
    }
  }
  return best;
}

void LocalInformation::ForEachWeighted(
    const Eigen::Vector3d& camera,
    const std::function<void(const Eigen::Vector3d&, double)>& f) const {
  for (size_t i = 0; i < centers_.size(); ++i) f(centers_[i], Weight(static_cast<int>(i), camera));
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
  // Unit directions of the sample angles (SampleOffset = r · direction), once per angle.
  std::vector<Eigen::Vector2d> directions;
  directions.reserve(g.angles.size());
  for (double theta : g.angles) directions.push_back(SampleOffset(1.0, theta, motion_yaw));
  for (int i = 0; i < g.num_circles; ++i) {
    for (int j = 0; j < g.points_per_circle; ++j) {
      const Eigen::Vector2d xy =
          camera.head<2>() + g.radii[static_cast<size_t>(i)] * directions[static_cast<size_t>(j)];
      const Eigen::Vector3d p(xy.x(), xy.y(),
                              LandingHeight(local, xy.x(), xy.y(), ground_height, options));
      const double s = local.NeighborhoodInformation(camera, p, options.neighborhood_radius);
      const double theta = std::abs(g.angles[static_cast<size_t>(j)]);
      g.points.push_back(p);
      g.information.push_back(s);
      g.gains.push_back(s * (1.0 - options.motion_penalty * theta / std::numbers::pi));
    }
  }
  if (options.penalty_reading != PenaltyReading::kPerSample) {
    SampleGrid* self[] = {&g};
    ApplyMotionPenalty(options, self);
  }
  return g;
}

void ApplyMotionPenalty(const GainOptions& options, std::span<SampleGrid* const> grids) {
  double global_sum = 0.0;
  std::size_t global_count = 0;
  for (const SampleGrid* g : grids) {
    for (double v : g->information) global_sum += v;
    global_count += g->information.size();
  }
  const double global_mean = global_count > 0 ? global_sum / global_count : 0.0;
  for (SampleGrid* g : grids) {
    const int P = g->points_per_circle;
    for (int i = 0; i < g->num_circles; ++i) {
      double circle_mean = 0.0;
      for (int j = 0; j < P; ++j)
        circle_mean += g->information[static_cast<size_t>(g->Index(i, j))];
      circle_mean /= P;
      for (int j = 0; j < P; ++j) {
        const size_t k = static_cast<size_t>(g->Index(i, j));
        const double s = g->information[k];
        const double level = options.penalty_reading == PenaltyReading::kPerSample   ? s
                             : options.penalty_reading == PenaltyReading::kPerCircle ? circle_mean
                                                                                     : global_mean;
        const double theta = std::abs(g->angles[static_cast<size_t>(j)]);
        g->gains[k] = s - options.motion_penalty * level * theta / std::numbers::pi;
      }
    }
  }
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
