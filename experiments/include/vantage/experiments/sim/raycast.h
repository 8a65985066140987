#pragma once
// Ray casting into a simulated World: the first surface a ray p(t) = o + t d (|d| = 1) meets
// within t in [0, max_range], the terrain height field or an object.
//
// Objects (exact). Tree trunks are vertical cylinders, crowns spheres, steles yawed boxes, placed
// as the landmark generator places them (sim/ray_shapes.h): each object stands on the terrain
// height under its position, the crown centre 0.7 crown_radius above the trunk top. Each shape
// gives its entry parameter in closed form (quadratic for cylinder and sphere, slab test for
// the box); the nearest entry t_in in [0, max_range] wins (an origin inside a shape hits it at
// t = 0).
//
// Terrain (robust march + bisection). Let f(t) = o_z + t d_z - h(o_xy + t d_xy), the ray's
// clearance above the ground. |grad h| <= L (HeightField::MaxSlope) makes f Lipschitz with
// rate k = L |d_xy| + |d_z|, so f has no root in (t, t + f(t) / k): we step by
// max(f(t) / k, min_step) (sphere tracing on the height field). On flat ground k = |d_z| and
// the first step lands exactly on the plane. When f changes sign between two samples the root
// is bracketed and refined by bisection until the bracket is shorter than `tolerance` (1e-4 m);
// a clearance below `tolerance` also counts as a hit. Only the part of the ray below the
// terrain's maximum height is marched, so rays that point above it cost O(1). What can be
// missed: a bump that the ray enters and leaves within one min_step (5 mm), far below anything
// the worlds contain (wavelengths of metres).
//
// The hit reports the point, the distance t, the outward unit normal (terrain: the height
// field's normal; trunk: radial or +z on the top cap; crown: radial; stele: the entry face's),
// the ground surface class (World::SurfaceAt) or kObject, which part was hit and the object's
// index in WorldOptions::objects.
//
//   RayCaster caster(world);                 // precomputes object placement; reuse it
//   std::optional<RayHit> hit = caster.Cast(camera_centre, direction, 10.0);
//   if (hit && hit->surface == SurfaceClass::kWater) ...
//   std::optional<RayHit> h2 = CastRay(world, o, d, 10.0);   // one-off convenience

#include <array>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/experiments/sim/world.h"

namespace vantage::sim {

enum class HitPart { kTerrain, kTrunk, kCrown, kStele };
constexpr std::array<EnumName<HitPart>, 4> EnumNames(HitPart) {
  return {{{HitPart::kTerrain, "terrain"},
           {HitPart::kTrunk, "trunk"},
           {HitPart::kCrown, "crown"},
           {HitPart::kStele, "stele"}}};
}

struct RayHit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double distance = 0.0;                              // ray parameter t [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward unit normal
  SurfaceClass surface = SurfaceClass::kGrass;        // ground class, or kObject
  HitPart part = HitPart::kTerrain;
  int object_index = -1;  // index into WorldOptions::objects; -1 for the terrain
};

struct RayCastOptions {
  double min_step = 0.005;   // [m] smallest terrain march step
  double tolerance = 1e-4;   // [m] bisection bracket / clearance that counts as a hit
  int max_iterations = 100000;  // guard: march steps per ray
};

class RayCaster {
 public:
  // `world` must outlive the caster.
  explicit RayCaster(const World& world, const RayCastOptions& options = {});

  // First hit within [0, max_range] of the ray from `origin` along unit `direction`, or nullopt.
  std::optional<RayHit> Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_range) const;

  const World& world() const { return *world_; }

 private:
  struct PlacedObject {
    const ObjectSpec* spec;
    double base_z;
    Eigen::Vector3d crown_centre;  // trees
    Eigen::Isometry3d T_world_stele;  // steles
    Eigen::Matrix3d R_stele_world;
    // Bounding sphere for a quick reject.
    Eigen::Vector3d bound_centre;
    double bound_radius;
  };
  // Nearest terrain crossing in [t0, t1], or a negative value.
  double MarchTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0,
                      double t1) const;

  const World* world_;
  RayCastOptions options_;
  std::vector<PlacedObject> objects_;
};

// One-off: builds a RayCaster and casts one ray.
std::optional<RayHit> CastRay(const World& world, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, double max_range);

}  // namespace vantage::sim
