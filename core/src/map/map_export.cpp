#include "vantage/map/map_export.h"

#include <octomap/ColorOcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

namespace vantage {
namespace {

constexpr double kChannelMax = 255.0;
constexpr double kSegments = 4.0;  // blue→cyan, cyan→green, green→yellow, yellow→red

std::uint8_t Channel(double fraction) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(fraction, 0.0, 1.0) * kChannelMax));
}

Status CheckCamera(const Eigen::Vector3d& camera) {
  if (camera.allFinite()) return Status::Ok();
  return Status::InvalidArgument("camera position must be finite");
}

}  // namespace

Rgb HeatColor(double t) {
  if (!(t > 0.0)) t = 0.0;  // also NaN
  t = std::min(t, 1.0);
  const double s = t * kSegments;
  if (s <= 1.0) return {0, Channel(s), 255};
  if (s <= 2.0) return {0, 255, Channel(2.0 - s)};
  if (s <= 3.0) return {Channel(s - 2.0), 255, 0};
  return {255, Channel(4.0 - s), 0};
}

double HeatValue(const Rgb& c) {
  const double r = c.r / kChannelMax, g = c.g / kChannelMax, b = c.b / kChannelMax;
  double s = 0.0;
  if (c.b > 0 && c.r == 0) {
    s = c.g < 255 ? g : 2.0 - b;
  } else if (c.r < 255) {
    s = 2.0 + r;
  } else {
    s = 4.0 - g;
  }
  return s / kSegments;
}

Status WriteLayerOcTree(const InformationMap& map, InformationLayer layer,
                        const Eigen::Vector3d& camera, const std::string& path,
                        LayerExportSummary* summary) {
  VANTAGE_RETURN_IF_ERROR(CheckCamera(camera));
  std::vector<std::pair<VoxelKey, double>> values;
  values.reserve(map.num_voxels());
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  map.ForEachVoxel([&](const VoxelView& v) {
    const double value = map.Layer(layer, camera, v.key);
    values.emplace_back(v.key, value);
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  });
  if (values.empty()) lo = hi = 0.0;

  octomap::ColorOcTree tree(map.resolution());
  const double span = hi - lo;
  for (const auto& [key, value] : values) {
    const octomap::OcTreeKey ot_key(key.x, key.y, key.z);
    // lazy_eval: no inner-node update (and hence no pruning) until updateInnerOccupancy().
    tree.updateNode(ot_key, true, /*lazy_eval=*/true);
    const Rgb c = HeatColor(span > 0.0 ? (value - lo) / span : 0.0);
    tree.setNodeColor(ot_key, c.r, c.g, c.b);
  }
  tree.updateInnerOccupancy();
  if (!tree.write(path)) {
    return Status::IoError("cannot write OctoMap file '" + path + "'");
  }
  if (summary != nullptr) *summary = {values.size(), lo, hi};
  return Status::Ok();
}

Status WriteLayersCsv(const InformationMap& map, const Eigen::Vector3d& camera,
                      const std::string& path) {
  VANTAGE_RETURN_IF_ERROR(CheckCamera(camera));
  std::ofstream out(path);
  if (!out) return Status::IoError("cannot open '" + path + "' for writing");
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "x,y,z,count,fisher,distribution,weighted\n";
  map.ForEachVoxel([&](const VoxelView& v) {
    const double fisher = map.Fisher(camera, v.key);
    out << v.center.x() << ',' << v.center.y() << ',' << v.center.z() << ',' << v.count << ','
        << fisher << ',' << v.distribution << ',' << map.Weighted(camera, v.key) << '\n';
  });
  out.flush();
  if (!out) return Status::IoError("error while writing '" + path + "'");
  return Status::Ok();
}

}  // namespace vantage
