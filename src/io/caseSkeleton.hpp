#pragma once
// Minimal system/ files (controlDict, fvSchemes, fvSolution) so that OpenFOAM tools such as
// checkMesh and paraFoam can open a case polyDual wrote; existing files are never touched.
#include <string>
#include <vector>

namespace pd
{

// Writes the files that are missing from <caseDir>/system (and fvSchemes, fvSolution in
// system/<region> for each of `regions`); returns how many were written.
int writeCaseSkeleton(const std::string& caseDir, const std::vector<std::string>& regions = {});

} // namespace pd
