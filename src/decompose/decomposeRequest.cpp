#include "decompose/decomposeRequest.hpp"

#include "core/Error.hpp"
#include "io/decomposeParDict.hpp"

#include <fmt/format.h>

namespace pd
{

DecomposeRequest decomposeRequest(const std::string& caseDir, label nProcs,
                                  const std::string& method)
{
    const std::optional<DecomposeParSettings> dict = readDecomposeParDict(caseDir);
    const bool usersDict = dict && !dict->writtenByPolyDual;
    DecomposeRequest request;
    request.nProcs = nProcs;
    if (nProcs == 0)
    {
        if (!dict)
            throw UsageError("-decompose without N needs system/decomposeParDict (its "
                             "numberOfSubdomains)");
        request.nProcs = dict->numberOfSubdomains;
    }
    if (request.nProcs < 1) throw UsageError("-decompose N needs N >= 1");
    if (usersDict && dict->numberOfSubdomains != request.nProcs)
        throw UsageError(fmt::format("-decompose {} disagrees with system/decomposeParDict "
                                     "(numberOfSubdomains {}); change one of them",
                                     request.nProcs, dict->numberOfSubdomains));
    request.writeDict = !usersDict;
    std::string name = method;
    if (name.empty() && usersDict) name = dict->method;
    if (name.empty() || name == "metis" || name == "scotch" || name == "ptscotch" ||
        name == "kahip")
        request.method = PartitionMethod::graph;
    else if (name == "morton")
        request.method = PartitionMethod::morton;
    else
        throw UsageError(fmt::format("{}method {}: polyDual partitions with metis or morton "
                                     "(give -method, or run decomposePar for {})",
                                     method.empty() ? "system/decomposeParDict: " : "-", name,
                                     name));
    return request;
}

} // namespace pd
