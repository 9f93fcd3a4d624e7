#include "mesh/Addressing.hpp"

#include "core/Profile.hpp"
#include "core/RawVector.hpp"

#include <algorithm>
#include <atomic>

namespace pd
{

label countEdges(const labelCompactList& faces, label nPoints)
{
    PD_PROFILE("count edges");
    // As buildEdges, but only the count: each face side's upper point in its lower point's
    // bucket (in parallel, in any order), buckets sorted and their distinct values counted.
    const label nFaces = faces.size();
    auto bump = [](label& x) { return std::atomic_ref<label>(x).fetch_add(1, std::memory_order_relaxed); };
    std::vector<label> start(nPoints + 1, 0);
#pragma omp parallel for schedule(static)
    for (label f = 0; f < nFaces; ++f)
    {
        const auto face = faces[f];
        const std::size_t k = face.size();
        for (std::size_t i = 0; i < k; ++i) bump(start[std::min(face[i], face[i + 1 < k ? i + 1 : 0]) + 1]);
    }
    for (label p = 0; p < nPoints; ++p) start[p + 1] += start[p];
    RawVector<label> upper(start.back());
    {
        std::vector<label> cursor(start.begin(), start.end() - 1);
#pragma omp parallel for schedule(static)
        for (label f = 0; f < nFaces; ++f)
        {
            const auto face = faces[f];
            const std::size_t k = face.size();
            for (std::size_t i = 0; i < k; ++i)
            {
                const label a = face[i], b = face[i + 1 < k ? i + 1 : 0];
                upper[bump(cursor[std::min(a, b)])] = std::max(a, b);
            }
        }
    }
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
