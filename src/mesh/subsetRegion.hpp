#pragma once
// One region of a mesh as a mesh of its own: the cells with cellRegion[c] == region; a face to
// a cell of another region s becomes a boundary face (outward from the region) of the patch
// "<region>_to_<s>" (type wall), appended after the mesh's own patches, which are all kept
// (empty ones too, so the patch lists of all regions start alike).
//   pointMap  (sub nPoints)  primal point of each sub-mesh point
//   cellMap   (sub nCells)   primal cell of each sub-mesh cell, in primal order
//   interfaceRegion          (sub nPatches) the other region of each patch, NO_INDEX for the
//                            mesh's own patches
#include "mesh/PolyMesh.hpp"

#include <string>
#include <vector>

namespace pd
{

struct RegionSubset
{
    PolyMesh mesh;
    std::vector<label> pointMap;
    std::vector<label> cellMap;
    std::vector<label> interfaceRegion;
};

RegionSubset subsetRegion(const PolyMesh& mesh, const std::vector<label>& cellRegion, label region,
                          const std::vector<std::string>& regionNames);

} // namespace pd
