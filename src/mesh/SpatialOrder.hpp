#pragma once
// Space-filling-curve order of points, for memory locality (geogram's mesh_reorder). Mesh
// generators list nodes and elements in an order unrelated to space (a Gmsh tet's four nodes
// are typically a third of the node range apart), so every pass over cells or faces reads
// points, buckets and neighbours all over memory.
//   mortonOrder(points)  (nPoints) order[k] = index of the k-th point along the Z-order
//                        curve of the points' bounding box (21 bits per axis); ties (equal
//                        coordinates) in index order, so the order is the same whatever the
//                        thread count.
#include "core/Label.hpp"
#include "core/Vec3.hpp"

#include <span>
#include <vector>

namespace pd
{

std::vector<label> mortonOrder(std::span<const Vec3> points);

} // namespace pd
