#pragma once
// A mesh split into processor meshes as OpenFOAM's decomposePar splits it, from a partition of
// its cells (see ProcessorMesh for the layout and the addressing):
//   MeshDecomposition(mesh, cellProc (nCells) processor of each cell, nProcs)
//   processor(p)          the processor mesh of p; each is built from the shared addressing
//                         alone, so any order or thread count gives the same meshes
//   processorFaces()      internal faces whose cells are on different processors
//   processorCells()      (nProcs) cells of each processor
// A face between processors p < q is owned on p's side when its owner cell is on p, else it is
// reversed there (same first point, faceProcAddressing negative); both sides list the faces of
// their patch in whole-mesh face order, so the two patches match face by face.
#include "mesh/ProcessorMesh.hpp"

#include <vector>

namespace pd
{

class MeshDecomposition
{
  public:
    MeshDecomposition(const PolyMesh& mesh, std::vector<label> cellProc, label nProcs);

    label nProcs() const { return nProcs_; }
    const std::vector<label>& cellProc() const { return cellProc_; }
    label processorFaces() const { return processorFaces_; }
    std::vector<label> processorCells() const;
    ProcessorMesh processor(label p) const;

  private:
    const PolyMesh& mesh_;
    label nProcs_;
    std::vector<label> cellProc_;  // (nCells) processor of each cell
    std::vector<label> localCell_; // (nCells) index of each cell in its processor
    labelCompactList procFaces_;   // (nProcs) faces each processor holds, ascending
    label processorFaces_ = 0;
};

} // namespace pd
