#include "mesh/Addressing.hpp"

#include "core/Profile.hpp"
#include "core/RawVector.hpp"
#include "core/Threads.hpp"

#include <algorithm>

namespace pd
{

label countEdges(const labelCompactList& faces, label nPoints)
{
    PD_PROFILE("count edges");
    // As buildEdges, but only the count: each face side's upper point in its lower point's
    // bucket, buckets sorted and their distinct values counted.
    std::vector<label> start;
    RawVector<label> upper;
    bucketFaceSides<label>(
        faces, nPoints, [](label, std::size_t, label a, label b) { return std::max(a, b); }, start,
        upper);
    long nEdges = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : nEdges) if (pd::worthThreads(nPoints))
    for (label p = 0; p < nPoints; ++p)
    {
        auto first = upper.begin() + start[p], last = upper.begin() + start[p + 1];
        std::sort(first, last);
        nEdges += std::unique(first, last) - first;
    }
    return static_cast<label>(nEdges);
}

} // namespace pd
