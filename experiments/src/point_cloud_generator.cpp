#include "vantage/experiments/point_cloud_generator.h"

#include <cmath>
#include <random>

namespace vantage {
namespace {

// The rejection sampler gives up after this many draws per requested ground point (far beyond
// any sensible density ratio; it only triggers for an essentially empty dense region).
constexpr std::size_t kMaxDrawsPerPoint = 10'000;
// Cluster centres are drawn outside the sparse regions; give up after this many draws each.
constexpr int kMaxClusterCentreDraws = 10'000;

bool InRange01(double v) {
  return std::isfinite(v) && v >= 0.0 && v <= 1.0;
}

bool InsideAny(const std::vector<GroundDisc>& discs, double x, double y) {
  for (const GroundDisc& d : discs) {
    if ((Eigen::Vector2d(x, y) - d.center).squaredNorm() <= d.radius * d.radius) return true;
  }
  return false;
}

}  // namespace

bool PointCloudGeneratorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = "PointCloudGeneratorOptions." + message;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(size_x) || !positive(size_y)) return fail("size_x/size_y must be finite and > 0");
  if (!std::isfinite(ground_height_std) || ground_height_std < 0.0) {
    return fail("ground_height_std must be finite and >= 0");
  }
  if (!InRange01(sparse_density_ratio)) return fail("sparse_density_ratio must be in [0, 1]");
  if (!InRange01(cluster_fraction)) return fail("cluster_fraction must be in [0, 1]");
  if (num_clusters < 0) return fail("num_clusters must be >= 0");
  if (cluster_fraction > 0.0 && num_clusters == 0) {
    return fail("num_clusters must be > 0 when cluster_fraction > 0");
  }
  if (!positive(cluster_std)) return fail("cluster_std must be finite and > 0");
  if (!std::isfinite(cluster_height)) return fail("cluster_height must be finite");
  for (std::size_t i = 0; i < sparse_regions.size(); ++i) {
    if (!sparse_regions[i].center.allFinite() || !positive(sparse_regions[i].radius)) {
      return fail("sparse_regions[" + std::to_string(i) +
                  "] needs a finite centre and a finite radius > 0");
    }
  }
  return true;
}

StatusOr<std::vector<GeneratedPoint>> GeneratePointCloud(const PointCloudGeneratorOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) return Status::InvalidArgument(error);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> ux(-0.5 * o.size_x, 0.5 * o.size_x);
  std::uniform_real_distribution<double> uy(-0.5 * o.size_y, 0.5 * o.size_y);
  std::uniform_real_distribution<double> accept(0.0, 1.0);
  std::normal_distribution<double> ground_noise(0.0, 1.0);
  std::normal_distribution<double> cluster_noise(0.0, o.cluster_std);

  const auto num_cluster_points = static_cast<std::size_t>(
      std::llround(o.cluster_fraction * static_cast<double>(o.num_points)));
  const std::size_t num_ground_points = o.num_points - num_cluster_points;

  std::vector<GeneratedPoint> points;
  points.reserve(o.num_points);
  std::size_t draws = 0;
  while (points.size() < num_ground_points) {
    if (++draws > kMaxDrawsPerPoint * num_ground_points) {
      return Status::FailedPrecondition(
          "GeneratePointCloud: cannot place the ground points (the sparse regions cover the plane "
          "and sparse_density_ratio is ~0)");
    }
    const double x = ux(rng), y = uy(rng);
    const bool sparse = InsideAny(o.sparse_regions, x, y);
    if (sparse && !(accept(rng) < o.sparse_density_ratio)) continue;
    const double z = o.ground_height_std * ground_noise(rng);
    points.push_back({{x, y, z}, sparse ? PointRegion::kSparse : PointRegion::kDense});
  }

  std::vector<Eigen::Vector3d> centres;
  for (int c = 0; c < o.num_clusters && num_cluster_points > 0; ++c) {
    int attempts = 0;
    double x = 0.0, y = 0.0;
    do {
      if (++attempts > kMaxClusterCentreDraws) {
        return Status::FailedPrecondition(
            "GeneratePointCloud: no room for a cluster centre outside the sparse regions");
      }
      x = ux(rng);
      y = uy(rng);
    } while (InsideAny(o.sparse_regions, x, y));
    centres.emplace_back(x, y, o.cluster_height);
  }
  for (std::size_t i = 0; i < num_cluster_points; ++i) {
    const Eigen::Vector3d& c = centres[i % centres.size()];
    const Eigen::Vector3d p(c.x() + cluster_noise(rng), c.y() + cluster_noise(rng),
                            c.z() + cluster_noise(rng));
    points.push_back({p, PointRegion::kCluster});
  }
  return points;
}

}  // namespace vantage
