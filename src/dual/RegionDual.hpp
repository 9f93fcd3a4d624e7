#pragma once
// The dual of a mesh with several regions (cellZones: Gmsh physical volumes, NETGEN materials,
// OpenFOAM cellZones). Each region is dualled on its own, its interfaces to the others treated
// as boundary (face centres, feature-edge midpoints and corners on them are dual points), so
// every dual cell lies in one region and a primal point on an interface has one dual cell per
// region around it. The region duals are then joined through their interfaces: points on an
// interface are shared (identified by their primal origin, not by coordinates) and the two
// sides' interface faces become one internal face.
//   merged        one mesh: cellZones = regions (in region order), faceZones
//                 "<a>_to_<b>" = the interface faces, flipMap false where the normal runs a -> b
//   regions       (nRegions) each region's own dual, interfaces as patch pairs
//                 "<a>_to_<b>" / "<b>_to_<a>" (kept only when asked for)
//   mergedPoints  (nRegions) with regions: (the region's nPoints) the merged mesh's point each
//                 region point is, so that a region can follow the merged mesh's moves
#include "dual/DualMesh.hpp"

#include "core/Mask.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace pd
{

struct RegionDual
{
    PolyMesh merged;
    std::vector<PolyMesh> regions;
    std::vector<std::vector<label>> mergedPoints;
    std::vector<std::string> names;
};

// The regions of `primal`: region of each cell from its cellZones (a cell in no zone is in a
// region "unzoned"); fewer than two regions means nothing to do (empty result).
std::vector<label> cellRegions(const PolyMesh& primal, std::vector<std::string>& names);

// keptRegions: (nRegions or empty) 1 for a region of cells kept as they are, not dualled
// (see KeptCells.hpp); the dualled regions' faces to them are split into kites on both sides.
RegionDual buildRegionDual(const PolyMesh& primal, const std::vector<label>& cellRegion,
                           const std::vector<std::string>& names, const DualOptions& options,
                           DualReport& report, bool keepRegionMeshes, const Mask& keptRegions = {});

} // namespace pd
