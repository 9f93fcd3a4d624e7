#pragma once
// A partition of a mesh's cells into nProcs parts of (nearly) equal cell counts, for running it
// in parallel:
//   partitionCells(mesh, nProcs, method)  (nCells) the part of each cell, 0 .. nProcs - 1
//   graph   METIS k-way on the cell graph: the fewest faces between parts (the communication)
//   morton  the cells in Z-order of their centres, cut into nProcs consecutive runs: cheaper,
//           more faces between parts
// Both are deterministic: the same mesh gives the same partition whatever the thread count.
#include "mesh/PolyMesh.hpp"

#include <string>
#include <vector>

namespace pd
{

enum class PartitionMethod
{
    graph,
    morton
};

std::vector<label> partitionCells(const PolyMesh& mesh, label nProcs, PartitionMethod method);

// The name of the graph partitioner behind PartitionMethod::graph ("metis").
std::string graphPartitionerName();

} // namespace pd
