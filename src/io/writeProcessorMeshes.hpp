#pragma once
// The processor directories of a decomposed OpenFOAM case, as decomposePar writes them:
// <case>/processor<p>/constant[/<region>]/polyMesh with the processor's mesh and its
// pointProcAddressing, faceProcAddressing, cellProcAddressing and boundaryProcAddressing.
// Written into staging directories <case>/.processor<p>.writing.<pid> first; only when every
// processor is complete do they replace the case's processor* directories (nothing
// half-written is ever named processor<p>).
#include "io/foamMesh.hpp"
#include "mesh/ProcessorMesh.hpp"

#include <string>

namespace pd
{

// The staging directory of processor p (created by writeProcessorMesh).
std::string processorStagingDirectory(const std::string& caseDir, label p);

// Writes one processor mesh into directory `processorDir`/constant[/options.region]/polyMesh.
void writeProcessorMesh(const ProcessorMesh& processor, const std::string& processorDir,
                        const FoamWriteOptions& options);

// Replaces <case>/processor* (every one, so no stale processor of an earlier, larger
// decomposition stays) by the staged processor0 .. processor<nProcs - 1>.
void installProcessorDirectories(const std::string& caseDir, label nProcs);

// Removes the staging directories (after a failure).
void removeProcessorStaging(const std::string& caseDir, label nProcs);

} // namespace pd
