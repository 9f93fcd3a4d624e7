#pragma once
// One processor's share of a decomposed mesh, with decomposePar's addressing back to the whole:
//   mesh                    the processor's polyMesh: internal faces in whole-mesh order, then
//                           every whole-mesh patch (empty ones too, same order), then one
//                           processor patch procBoundary<p>to<q> per neighbour q, ascending
//   pointProcAddressing     (nPoints) whole-mesh point of each point, ascending
//   faceProcAddressing      (nFaces) 1 + whole-mesh face, negated where the face is reversed
//   cellProcAddressing      (nCells) whole-mesh cell of each cell, ascending
//   boundaryProcAddressing  (nPatches) whole-mesh patch of each patch, -1 for processor patches
#include "mesh/PolyMesh.hpp"

#include <vector>

namespace pd
{

struct ProcessorMesh
{
    PolyMesh mesh;
    std::vector<label> pointProcAddressing;
    std::vector<label> faceProcAddressing;
    std::vector<label> cellProcAddressing;
    std::vector<label> boundaryProcAddressing;
};

} // namespace pd
