#pragma once
// Export of the information map's layers (paper Fig. 6) for inspection.
//
//  * WriteLayerOcTree: one layer, for a given camera position, as an OctoMap ColorOcTree (.ot,
//    open it in octovis). Every occupied voxel becomes an occupied leaf at the map's resolution
//    (same OcTreeKey as the VoxelKey; inner nodes are not pruned) coloured by the heat ramp
//    HeatColor((v − v_min)/(v_max − v_min)) over the layer's values v of the occupied voxels
//    (all voxels get HeatColor(0) if the layer is constant).
//  * WriteLayersCsv: one row per occupied voxel, `x,y,z,count,fisher,distribution,weighted`
//    (voxel centre [m], N^D, I^F, I^D, I; Eq. 5, 8, 9), in ForEachVoxel order, numbers printed
//    with enough digits to round-trip doubles.
// OctoMap stays an implementation detail: no OctoMap type appears here.
//
// Usage:
//   VANTAGE_RETURN_IF_ERROR(vantage::WriteLayerOcTree(map, vantage::InformationLayer::kWeighted,
//                                                     camera, "weighted.ot"));
//   VANTAGE_RETURN_IF_ERROR(vantage::WriteLayersCsv(map, camera, "layers.csv"));

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "vantage/common/status.h"
#include "vantage/map/information_map.h"

namespace vantage {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Heat ramp blue → cyan → green → yellow → red for t ∈ [0, 1] (clamped; NaN → 0), piecewise
// linear in four equal segments. HeatValue is its inverse (exact up to the 8-bit quantisation,
// |HeatValue(HeatColor(t)) − t| ≤ 1/(4·255)); colours off the ramp map to the nearest segment.
Rgb HeatColor(double t);
double HeatValue(const Rgb& color);

// Range of a layer over the occupied voxels, reported by the .ot export (colour legend).
struct LayerExportSummary {
  std::size_t num_voxels = 0;
  double min_value = 0.0;
  double max_value = 0.0;
};

// Writes `layer` seen from `camera` as a ColorOcTree .ot file. IoError naming the file if it
// cannot be written; InvalidArgument for a non-finite camera. `summary` may be null.
Status WriteLayerOcTree(const InformationMap& map, InformationLayer layer,
                        const Eigen::Vector3d& camera, const std::string& path,
                        LayerExportSummary* summary = nullptr);

// Writes all layers seen from `camera` as CSV. IoError naming the file on failure;
// InvalidArgument for a non-finite camera.
Status WriteLayersCsv(const InformationMap& map, const Eigen::Vector3d& camera,
                      const std::string& path);

}  // namespace vantage
