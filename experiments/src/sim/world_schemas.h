#pragma once
// The options schemas of the world file's blocks (world_config.cpp), shared with the generated
// reference of its keys (world_reference.cpp).
#include <string>

#include "vantage/common/options.h"
#include "vantage/experiments/sim/world_config.h"

namespace vantage::sim::internal {

// Regions and the background are ground; objects carry their own class.
inline bool IsGround(SurfaceClass c) { return c != SurfaceClass::kObject; }

// The ranges of list elements (the scalar keys declare theirs in the schemas).
inline const OptionSpec kAnyNumber{};
inline const OptionSpec kPositiveNumber{.lo = 0.0, .lo_open = true};
inline const OptionSpec kUnitNumber{.lo = 0.0, .hi = 1.0};

// Whether the baseline is a loop; not kept in WorldConfig (its Polyline knows).
struct TrajectoryShape {
  bool closed = false;
};

// The scalar keys of each block, relative to its mapping (the terrain's: TerrainOptions).
const OptionSchema<WorldOptions>& WorldSchema();
const OptionSchema<Hill>& HillSchema();
const OptionSchema<Region>& RegionSchema();
const OptionSchema<Disc>& DiscSchema();
const OptionSchema<ObjectSpec>& ObjectTypeSchema();
// The keys every object has (name, its surface model); Tree/SteleSchema add their own.
OptionSchema<ObjectSpec> ObjectCommonSchema();
const OptionSchema<ObjectSpec>& TreeSchema();
const OptionSchema<ObjectSpec>& SteleSchema();
const OptionSchema<TrajectoryShape>& TrajectoryShapeSchema();
const OptionSchema<WorldConfig>& TrajectorySideSchema();

}  // namespace vantage::sim::internal
