#pragma once
// The cell graph of a mesh, as graph partitioners take it (CSR): cells are the vertices, each
// internal face an edge between its two cells.
//   offsets    (nCells + 1)          row c is neighbours[offsets[c] .. offsets[c + 1])
//   neighbours (2 nInternalFaces)    the cells across the internal faces of c, in face order
#include "mesh/PolyMesh.hpp"

#include <vector>

namespace pd
{

struct CellGraph
{
    std::vector<label> offsets;
    std::vector<label> neighbours;
};

CellGraph cellGraph(const PolyMesh& mesh);

} // namespace pd
