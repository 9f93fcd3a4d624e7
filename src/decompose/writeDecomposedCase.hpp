#pragma once
// A decomposed OpenFOAM case straight from polyDual's meshes, as decomposePar would make it:
// each mesh (one, or one per region) partitioned into nProcs parts, every processor mesh built
// and written in turn (a few at a time, one per thread, so only that many live in memory) into
// staging directories that replace <case>/processor* once all are complete; plus
// constant[/<region>]/cellDecomposition, the partition as decomposePar -cellDist writes it.
//   meshes  (nRegions) the mesh and its region name ("" for constant/polyMesh)
//   returns (nRegions) each mesh's processor cell counts and processor faces
#include "decompose/partitionCells.hpp"
#include "io/foamMesh.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pd
{

struct DecomposeOptions
{
    label nProcs = 1;
    PartitionMethod method = PartitionMethod::graph;
    FoamWriteOptions write; // format and compression (its region is set per mesh)
};

struct DecomposedMeshReport
{
    std::string region;
    std::vector<label> processorCells; // (nProcs)
    label processorFaces = 0;          // internal faces between two processors
};

std::vector<DecomposedMeshReport>
writeDecomposedCase(const std::vector<std::pair<const PolyMesh*, std::string>>& meshes,
                    const std::string& caseDir, const DecomposeOptions& options);

// The method's name for messages and decomposeParDict's note: "metis" or "morton".
std::string partitionMethodName(PartitionMethod method);

} // namespace pd
