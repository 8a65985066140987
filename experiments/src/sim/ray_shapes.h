#pragma once
// Ray–shape intersections and object placement shared by the simulator's occlusion test
// (world.cpp) and the ray caster (raycast.cpp). Internal: not an installed header.
//
// A ray is p(t) = o + t d with |d| = 1. Each test returns the parameter interval [t_in, t_out]
// of the ray inside the (solid) shape, or false when the ray misses it; t_in < 0 < t_out means
// the origin is inside.
//
// Placement (the definition the landmark generator uses): an object stands on the terrain
// height under its (x, y) position, base_z = h(position). A tree is a vertical trunk cylinder
// [base_z, base_z + trunk_height] plus a crown sphere whose centre is kCrownCentreAboveTrunk *
// crown_radius above the trunk top (the crown overlaps the trunk like a real tree's). A stele is
// a box of `size` centred half its height above base_z, rotated by `yaw` about +z.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "vantage/experiments/sim/world.h"

namespace vantage::sim::internal {

constexpr double kCrownCentreAboveTrunk = 0.7;

inline bool RaySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      const Eigen::Vector3d& c, double r, double* t_in, double* t_out) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - r * r);
  if (disc <= 0.0) return false;
  const double s = std::sqrt(disc);
  *t_in = -b - s;
  *t_out = -b + s;
  return true;
}

inline bool RayVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const Eigen::Vector2d& axis_xy, double r, double z_min,
                                double z_max, double* t_in, double* t_out) {
  // Lateral: |(o + t d)_xy - axis|^2 <= r^2.
  const Eigen::Vector2d oc = o.head<2>() - axis_xy;
  const Eigen::Vector2d dxy = d.head<2>();
  const double a = dxy.squaredNorm();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  if (a > 0.0) {
    const double b = oc.dot(dxy);
    const double disc = b * b - a * (oc.squaredNorm() - r * r);
    if (disc <= 0.0) return false;
    const double s = std::sqrt(disc);
    lo = (-b - s) / a;
    hi = (-b + s) / a;
  } else if (oc.squaredNorm() > r * r) {
    return false;
  }
  // Caps: z_min <= o_z + t d_z <= z_max.
  if (d.z() != 0.0) {
    double t0 = (z_min - o.z()) / d.z(), t1 = (z_max - o.z()) / d.z();
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  } else if (o.z() < z_min || o.z() > z_max) {
    return false;
  }
  if (lo >= hi) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}

// Axis-aligned box [-half, half] in its local frame (o, d in that frame): slab test. `axis`, if
// given, receives the index of the slab that bounds t_in (its face is the entry face).
inline bool RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& half,
                   double* t_in, double* t_out, int* axis = nullptr) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  int lo_axis = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] != 0.0) {
      double t0 = (-half[i] - o[i]) / d[i], t1 = (half[i] - o[i]) / d[i];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > lo) {
        lo = t0;
        lo_axis = i;
      }
      hi = std::min(hi, t1);
    } else if (std::abs(o[i]) > half[i]) {
      return false;
    }
  }
  if (lo >= hi) return false;
  *t_in = lo;
  *t_out = hi;
  if (axis) *axis = lo_axis;
  return true;
}

inline Eigen::Vector3d CrownCentre(const ObjectSpec& o, double base_z) {
  return {o.position.x(), o.position.y(),
          base_z + o.trunk_height + kCrownCentreAboveTrunk * o.crown_radius};
}

// Stele frame: world <- stele, origin at the box centre.
inline Eigen::Isometry3d StelePose(const ObjectSpec& o, double base_z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(o.position.x(), o.position.y(), base_z + 0.5 * o.size.z());
  return T;
}

}  // namespace vantage::sim::internal
