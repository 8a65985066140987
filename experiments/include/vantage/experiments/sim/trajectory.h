#pragma once
// A planar robot path: a waypoint polyline in the world (x, y) plane, parameterised by arc
// length s in [0, Length()].
//
// Offsetting (Sim1's Delta). Offset(delta) moves every segment by `delta` along its LEFT
// normal n = (-t_y, t_x) (t the unit tangent); consecutive offset segments are joined at the
// intersection of their offset lines (a miter join: vertex + delta * (n1 + n2) / (1 + n1.n2)),
// so every offset segment lies exactly |delta| from its baseline segment. The sign convention
// of the paper ("positive towards the grass") is the world's `positive_offset_side`; use
// OffsetTowards(). Limitation: an offset larger than the local radius of curvature folds the
// path (not detected); a near-reversal (n1.n2 <= -0.9) is rejected.
//
//   StatusOr<Polyline> p = Polyline::Create({{0, 0}, {10, 0}, {10, 5}}, /*closed=*/false);
//   PathSample s = p->Sample(3.0);           // position (3, 0), tangent (1, 0)
//   StatusOr<Polyline> q = p->Offset(0.5);   // 0.5 m to the left

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage::sim {

enum class OffsetSide { kLeft, kRight };

struct PathSample {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();  // unit, of the segment containing s
  int segment = 0;
};

class Polyline {
 public:
  Polyline() = default;  // empty (length 0); build real paths with Create()
  // `closed`: the last waypoint connects back to the first (do not repeat it).
  static StatusOr<Polyline> Create(std::vector<Eigen::Vector2d> waypoints, bool closed);

  double Length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  bool closed() const { return closed_; }
  // Waypoints as given (closed paths: without the repeated first point).
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }
  // Vertices of the traversed path (closed paths end with the first point again).
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }

  // s is clamped to [0, Length()]. An empty polyline gives the default sample.
  PathSample Sample(double s) const;
  // Unsigned distance from p to the path.
  double DistanceTo(const Eigen::Vector2d& p) const;

  StatusOr<Polyline> Offset(double delta_left) const;
  StatusOr<Polyline> OffsetTowards(double delta, OffsetSide positive_side) const {
    return Offset(positive_side == OffsetSide::kLeft ? delta : -delta);
  }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<double> cumulative_;  // arc length at each vertex
  bool closed_ = false;
};

}  // namespace vantage::sim
