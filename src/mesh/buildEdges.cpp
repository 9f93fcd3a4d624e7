#include "mesh/Addressing.hpp"

#include "core/RawVector.hpp"
#include "core/Threads.hpp"

#include <algorithm>
#include <cstdint>

namespace pd
{

void buildEdges(const labelCompactList& faces, label nPoints, std::vector<Edge>& edges,
                labelCompactList& faceEdges)
{
    // Bucket every face side (slot) by its lower point, then sort each small bucket by the
    // upper point: edges come out in lexicographic order without a global sort.
    const label nSlots = static_cast<label>(faces.values.size());
    std::vector<label> bucketStart;
    RawVector<std::uint64_t> sides;
    // A side is (upper point, slot) packed in one 64-bit key: sorting plain integers is much
    // faster than sorting pairs with a comparator, and the order is the same.
    bucketFaceSides<std::uint64_t>(
        faces, nPoints,
        [&](label f, std::size_t i, label a, label b)
        {
            return static_cast<std::uint64_t>(std::max(a, b)) << 32 |
                   static_cast<std::uint32_t>(faces.offsets[f] + static_cast<label>(i));
        },
        bucketStart, sides);

    // Buckets are independent: sort each and count its distinct upper points in parallel,
    // then number the edges by a prefix sum and fill in parallel; the result does not depend
    // on the thread count.
    std::vector<label> edgeStart(nPoints + 1, 0);
#pragma omp parallel for schedule(dynamic, 1024) if (pd::worthThreads(nPoints))
    for (label p = 0; p < nPoints; ++p)
    {
        auto first = sides.begin() + bucketStart[p];
        auto last = sides.begin() + bucketStart[p + 1];
        std::sort(first, last);
        label n = 0;
        std::uint32_t previous = 0;
        for (auto it = first; it != last; ++it)
        {
            const auto upper = static_cast<std::uint32_t>(*it >> 32);
            if (it == first || upper != previous) ++n;
            previous = upper;
        }
        edgeStart[p + 1] = n;
    }
    for (label p = 0; p < nPoints; ++p) edgeStart[p + 1] += edgeStart[p];

    faceEdges.offsets = faces.offsets;
    faceEdges.values.resize(nSlots);
    edges.resize(edgeStart.back());
    edges.shrink_to_fit();
#pragma omp parallel for schedule(dynamic, 1024) if (pd::worthThreads(nPoints))
    for (label p = 0; p < nPoints; ++p)
    {
        label e = edgeStart[p] - 1;
        std::uint32_t previous = 0;
        for (label s = bucketStart[p]; s < bucketStart[p + 1]; ++s)
        {
            const auto upper = static_cast<std::uint32_t>(sides[s] >> 32);
            if (s == bucketStart[p] || upper != previous)
                edges[++e] = {p, static_cast<label>(upper)};
            previous = upper;
            faceEdges.values[static_cast<std::uint32_t>(sides[s])] = e;
        }
    }
}

} // namespace pd
