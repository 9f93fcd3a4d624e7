#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"

#include <algorithm>

namespace pd
{

labelCompactList buildBoundaryFaceEdges(const labelCompactList& faces, label nInternalFaces,
                                        const std::vector<Edge>& edges, label nPoints)
{
    // Edges are sorted by (start, end): those starting at each point are one run, found by a
    // prefix count; a side's edge is a binary search in its lower point's run.
    std::vector<label> edgeStart(nPoints + 1, 0);
    for (const Edge& e : edges) ++edgeStart[e.start + 1];
    for (label p = 0; p < nPoints; ++p) edgeStart[p + 1] += edgeStart[p];
    const label nFaces = faces.size();
    labelCompactList result;
    result.offsets.resize(nFaces - nInternalFaces + 1);
    for (label f = nInternalFaces; f <= nFaces; ++f)
        result.offsets[f - nInternalFaces] = faces.offsets[f] - faces.offsets[nInternalFaces];
    result.values.resize(result.offsets.back());
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces - nInternalFaces))
    for (label f = nInternalFaces; f < nFaces; ++f)
    {
        const auto face = faces[f];
        const std::size_t k = face.size();
        label* out = result.values.data() + result.offsets[f - nInternalFaces];
        for (std::size_t i = 0; i < k; ++i)
        {
            const label a = std::min(face[i], face[i + 1 < k ? i + 1 : 0]);
            const label b = std::max(face[i], face[i + 1 < k ? i + 1 : 0]);
            const auto first = edges.begin() + edgeStart[a],
                       last = edges.begin() + edgeStart[a + 1];
            const auto it = std::lower_bound(first, last, Edge{a, b});
            out[i] =
                it != last && *it == Edge{a, b} ? static_cast<label>(it - edges.begin()) : NO_INDEX;
        }
    }
    return result;
}

} // namespace pd
