#pragma once
// Whether a mesh is one layer of cells between two parallel planes (an extruded 2-D mesh, as
// OpenFOAM's 2-D cases are), from its points alone.
//   points  (nPoints)
#include "core/Vec3.hpp"

#include <optional>
#include <vector>

namespace pd
{

// The axis (0, 1, 2: x, y, z) across which every point lies on one of the two planes bounding
// the points, where the points' extent along it is at most a quarter of their next smallest
// extent (a slab, not a block of one cell); nullopt if there is none. Planes normal to an axis
// only: those are what extruded 2-D cases use.
std::optional<int> singleLayerAxis(const std::vector<Vec3>& points);

} // namespace pd
