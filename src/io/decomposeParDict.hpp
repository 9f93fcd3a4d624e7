#pragma once
// system/decomposeParDict, the dictionary OpenFOAM's parallel tools read (mpirun -np N solver
// -parallel checks numberOfSubdomains against N):
//   readDecomposeParDict(case)   numberOfSubdomains and method of an existing dictionary
//                                (top level only), nullopt when the case has none; throws
//                                InputError when it has no numberOfSubdomains
//   writeDecomposeParDict(case, n, note)  numberOfSubdomains n, method manual with dataFile
//                                "cellDecomposition", so decomposePar reproduces polyDual's
//                                partition; `note` says how it was made
//   writeCellDecomposition(case, region, cellProc, options)  constant[/region]/cellDecomposition
//                                (nCells) the processor of each cell, as decomposePar -cellDist
#include "io/foamMesh.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pd
{

struct DecomposeParSettings
{
    label numberOfSubdomains = 0;
    std::string method;
    bool writtenByPolyDual = false; // ours, from an earlier run: free to replace
};

std::optional<DecomposeParSettings> readDecomposeParDict(const std::string& caseDir);

void writeDecomposeParDict(const std::string& caseDir, label nProcs, const std::string& note);

void writeCellDecomposition(const std::string& caseDir, const std::string& region,
                            const std::vector<label>& cellProc, const FoamWriteOptions& options);

} // namespace pd
