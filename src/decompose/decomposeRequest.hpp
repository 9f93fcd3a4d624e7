#pragma once
// What polyDual -decompose is asked for, from the command line and the case's
// system/decomposeParDict (if present):
//   nProcs  -decompose N, or (N = 0) the dictionary's numberOfSubdomains
//   method  -method metis | morton, else the dictionary's method (scotch, metis, ptscotch and
//           kahip are graph partitioners: metis), else metis
//   writeDict  false when the case has a dictionary of its own that agrees (it is kept)
// Throws UsageError when they disagree (a dictionary of the user's with another
// numberOfSubdomains) or a method cannot be honoured.
#include "decompose/partitionCells.hpp"

#include <string>

namespace pd
{

struct DecomposeRequest
{
    label nProcs = 0;
    PartitionMethod method = PartitionMethod::graph;
    bool writeDict = true;
};

DecomposeRequest decomposeRequest(const std::string& caseDir, label nProcs,
                                  const std::string& method);

} // namespace pd
