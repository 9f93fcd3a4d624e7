#pragma once
// Sides of the dual cells of points on internal surfaces (the dual's cut faces).
#include "core/Mask.hpp"
#include "mesh/PolyMesh.hpp"

#include <cstdint>
#include <vector>

namespace pd
{

// For each primal point on a cut face (cutFaces: (nFaces) mask of internal faces the dual
// must not cross), the side of each cell around it, row aligned with pointCells[p]: the cells
// in face-connected groups that do not cross cut faces. At a point on a surface's free edge
// the cells stay connected around the edge; the cut is closed there by a fan of internal faces
// continuing the surface beyond the edge (the path around p closest to the surface's plane),
// whose faces are flagged in `extension` (nFaces), and the point in `onFreeEdge` (nPoints: its
// dual cells' faces on and beyond the surface meet at it). Rows are empty for points off the cuts
// and for points no two-sided split was found for (counted in `unsplit`).
std::vector<std::vector<label>> sectorsAlongCuts(const PolyMesh& primal, const Mask& cutFaces,
                                                 Mask& extension, Mask& onFreeEdge, label& unsplit);

} // namespace pd
