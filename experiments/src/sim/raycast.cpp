#include "vantage/experiments/sim/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ray_shapes.h"

namespace vantage::sim {
namespace {

// Narrows the ray parameters [*t0, *t1] to the part of the ray between the terrain's height
// bounds; false if the ray never gets there (horizontal above the terrain).
bool TerrainBand(const HeightField& h, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double tolerance, double* t0, double* t1) {
  if (d.z() < 0.0) {
    *t0 = std::max(0.0, (h.MaxHeight() - o.z()) / d.z());
    // Below MinHeight the ray is surely under the ground: the crossing is before that (an
    // origin already below MinHeight gives t1 = 0, and the march reports a hit at t = 0).
    *t1 = std::min(*t1, std::max(0.0, (h.MinHeight() - o.z()) / d.z() + tolerance));
  } else if (d.z() > 0.0) {
    *t1 = std::min(*t1, (h.MaxHeight() - o.z()) / d.z());
  } else if (o.z() > h.MaxHeight()) {
    return false;
  }
  return true;
}

}  // namespace

RayCaster::RayCaster(const World& world, const RayCastOptions& options)
    : world_(&world), options_(options) {
  const std::vector<ObjectSpec>& specs = world.options().objects;
  objects_.reserve(specs.size());
  for (const ObjectSpec& o : specs) {
    PlacedObject p;
    p.spec = &o;
    p.base_z = world.terrain().Height(o.position.x(), o.position.y());
    p.crown_centre = internal::CrownCentre(o, p.base_z);
    p.T_world_stele = internal::StelePose(o, p.base_z);
    p.R_stele_world = p.T_world_stele.linear().transpose();
    if (o.kind == ObjectKind::kTree) {
      // Sphere around the segment [base, crown top] and the trunk radius.
      const double top = p.crown_centre.z() + o.crown_radius;
      p.bound_centre = Eigen::Vector3d(o.position.x(), o.position.y(), 0.5 * (p.base_z + top));
      p.bound_radius = std::hypot(0.5 * (top - p.base_z), std::max(o.trunk_radius, o.crown_radius));
    } else {
      p.bound_centre = p.T_world_stele.translation();
      p.bound_radius = 0.5 * o.size.norm();
    }
    objects_.push_back(p);
  }
}

double RayCaster::MarchTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0,
                               double t1) const {
  const HeightField& h = world_->terrain();
  const double tol = options_.tolerance;
  auto clearance = [&](double t) {
    const Eigen::Vector3d p = o + t * d;
    return p.z() - h.Height(p.x(), p.y());
  };
  const double rate = h.MaxSlope() * d.head<2>().norm() + std::abs(d.z());
  double t = t0;
  double f = clearance(t);
  if (f <= tol) return t;  // starts on or below the ground
  for (int i = 0; i < options_.max_iterations && t < t1; ++i) {
    const double step = rate > 0.0 ? std::max(f / rate, options_.min_step) : t1 - t;
    const double tn = std::min(t + step, t1);
    const double fn = clearance(tn);
    if (fn <= tol) {
      if (fn >= -tol) return tn;
      // Root bracketed in (t, tn): f(t) > tol > 0 > fn. Bisect to the tolerance.
      double a = t, b = tn, fa = f, fb = fn;
      while (b - a > tol) {
        const double m = 0.5 * (a + b);
        const double fm = clearance(m);
        if (fm > 0.0) {
          a = m;
          fa = fm;
        } else {
          b = m;
          fb = fm;
        }
      }
      return a + (b - a) * fa / (fa - fb);  // secant point inside the final bracket
    }
    t = tn;
    f = fn;
  }
  return -1.0;
}

std::optional<RayHit> RayCaster::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double max_range) const {
  if (!(max_range > 0.0) || !o.allFinite() || !d.allFinite()) return std::nullopt;
  std::optional<RayHit> best;
  double best_t = max_range;

  // Objects: exact entry parameters.
  for (std::size_t k = 0; k < objects_.size(); ++k) {
    const PlacedObject& p = objects_[k];
    const ObjectSpec& s = *p.spec;
    double t_in = 0.0, t_out = 0.0;
    if (!internal::RaySphere(o, d, p.bound_centre, p.bound_radius, &t_in, &t_out) ||
        t_out < 0.0 || t_in > best_t)
      continue;
    auto consider = [&](double tin, double tout, HitPart part) {
      if (tout < 0.0) return false;  // behind the origin
      const double t = std::max(tin, 0.0);
      if (t > best_t) return false;
      best_t = t;
      RayHit hit;
      hit.distance = t;
      hit.point = o + t * d;
      hit.surface = SurfaceClass::kObject;
      hit.part = part;
      hit.object_index = static_cast<int>(k);
      best = hit;
      return true;
    };
    if (s.kind == ObjectKind::kTree) {
      const double top = p.base_z + s.trunk_height;
      if (internal::RayVerticalCylinder(o, d, s.position, s.trunk_radius, p.base_z, top, &t_in,
                                        &t_out) &&
          consider(t_in, t_out, HitPart::kTrunk)) {
        const Eigen::Vector3d& q = best->point;
        const Eigen::Vector2d radial = q.head<2>() - s.position;
        if (std::abs(q.z() - top) < 1e-9 * std::max(1.0, std::abs(top)) || radial.norm() == 0.0)
          best->normal = Eigen::Vector3d(0.0, 0.0, q.z() - p.base_z > 0.5 * s.trunk_height ? 1.0 : -1.0);
        else
          best->normal = Eigen::Vector3d(radial.x(), radial.y(), 0.0).normalized();
      }
      if (internal::RaySphere(o, d, p.crown_centre, s.crown_radius, &t_in, &t_out) &&
          consider(t_in, t_out, HitPart::kCrown)) {
        const Eigen::Vector3d n = best->point - p.crown_centre;
        best->normal = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : -d;
      }
    } else {
      const Eigen::Vector3d o_s = p.R_stele_world * (o - p.T_world_stele.translation());
      const Eigen::Vector3d d_s = p.R_stele_world * d;
      int axis = 0;
      if (internal::RayBox(o_s, d_s, 0.5 * s.size, &t_in, &t_out, &axis) &&
          consider(t_in, t_out, HitPart::kStele)) {
        Eigen::Vector3d n_s = Eigen::Vector3d::Zero();
        n_s[axis] = d_s[axis] > 0.0 ? -1.0 : 1.0;  // the entry face faces the ray
        best->normal = p.T_world_stele.linear() * n_s;
      }
    }
  }

  // Terrain: march the part of [0, best_t] between the terrain's height bounds.
  const HeightField& h = world_->terrain();
  double t0 = 0.0, t1 = best_t;
  if (TerrainBand(h, o, d, options_.tolerance, &t0, &t1) && t0 <= t1) {
    const double t = MarchTerrain(o, d, t0, t1);
    if (t >= 0.0 && t <= best_t) {
      RayHit hit;
      hit.distance = t;
      hit.point = o + t * d;
      hit.normal = h.Normal(hit.point.x(), hit.point.y());
      hit.surface = world_->SurfaceAt(hit.point.head<2>());
      hit.part = HitPart::kTerrain;
      hit.object_index = -1;
      best = hit;
    }
  }
  return best;
}

std::optional<RayHit> CastRay(const World& world, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, double max_range) {
  return RayCaster(world).Cast(origin, direction, max_range);
}

}  // namespace vantage::sim
