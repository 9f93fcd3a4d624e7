#include "decompose/writeDecomposedCase.hpp"

#include "core/Profile.hpp"
#include "decompose/decomposeMesh.hpp"
#include "io/decomposeParDict.hpp"
#include "io/writeProcessorMeshes.hpp"

#include <exception>
#include <omp.h>

namespace pd
{

std::string partitionMethodName(PartitionMethod method)
{
    return method == PartitionMethod::morton ? "morton" : graphPartitionerName();
}

namespace
{

// Builds and writes every processor mesh of one decomposition into the staging directories,
// one processor per thread at a time (each processor mesh is independent of the order).
void stageProcessors(const MeshDecomposition& decomposition, const std::string& caseDir,
                     const FoamWriteOptions& write)
{
    PD_PROFILE("write processor meshes");
    std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
    for (label p = 0; p < decomposition.nProcs(); ++p)
    {
        try
        {
            const ProcessorMesh processor = decomposition.processor(p);
            writeProcessorMesh(processor, processorStagingDirectory(caseDir, p), write);
        }
        catch (...)
        {
#pragma omp critical(pdStageFailure)
            if (!failure) failure = std::current_exception();
        }
    }
    if (failure) std::rethrow_exception(failure);
}

} // namespace

std::vector<DecomposedMeshReport>
writeDecomposedCase(const std::vector<std::pair<const PolyMesh*, std::string>>& meshes,
                    const std::string& caseDir, const DecomposeOptions& options)
{
    std::vector<DecomposedMeshReport> reports;
    removeProcessorStaging(caseDir, options.nProcs);
    try
    {
        for (const auto& [mesh, region] : meshes)
        {
            std::vector<label> cellProc = partitionCells(*mesh, options.nProcs, options.method);
            writeCellDecomposition(caseDir, region, cellProc, options.write);
            const MeshDecomposition decomposition(*mesh, std::move(cellProc), options.nProcs);
            FoamWriteOptions write = options.write;
            write.region = region;
            stageProcessors(decomposition, caseDir, write);
            reports.push_back(
                {region, decomposition.processorCells(), decomposition.processorFaces()});
        }
        installProcessorDirectories(caseDir, options.nProcs);
    }
    catch (...)
    {
        removeProcessorStaging(caseDir, options.nProcs);
        throw;
    }
    return reports;
}

} // namespace pd
