#include "mesh/Addressing.hpp"

#include "core/Profile.hpp"
#include "core/BucketScatter.hpp"
#include "core/RawVector.hpp"

#include <algorithm>

namespace pd
{

label countEdges(const labelCompactList& faces, label nPoints)
{
    PD_PROFILE("count edges");
    // As buildEdges, but only the count: each face side's upper point in its lower point's
    // bucket, buckets sorted and their distinct values counted.
    const label nFaces = faces.size();
    std::vector<label> start;
    RawVector<label> upper;
    bucketScatter<label>(nPoints, nFaces,
                         [&](label f, auto&& emit) {
                             const auto face = faces[f];
                             const std::size_t k = face.size();
                             for (std::size_t i = 0; i < k; ++i)
                             {
                                 const label a = face[i], b = face[i + 1 < k ? i + 1 : 0];
                                 emit(std::min(a, b), std::max(a, b));
                             }
                         },
                         start, upper);
    long nEdges = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : nEdges)
    for (label p = 0; p < nPoints; ++p)
    {
        auto first = upper.begin() + start[p], last = upper.begin() + start[p + 1];
        std::sort(first, last);
        nEdges += std::unique(first, last) - first;
    }
    return static_cast<label>(nEdges);
}

} // namespace pd
