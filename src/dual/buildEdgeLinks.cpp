#include "dual/EdgeLinks.hpp"

#include "core/BucketScatter.hpp"
#include "core/KeyGroups.hpp"
#include "core/Profile.hpp"
#include "core/RawVector.hpp"
#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"

#include <algorithm>

namespace pd
{

namespace
{

// The crossing of face f's side v_i -> v_i+1 about its edge (lower point -> higher): the face
// runs with the edge when v_i is the lower, and then the walk crosses from back to front.
EdgeLink crossing(bool along, label back, label front)
{
    return along ? EdgeLink{back, front} : EdgeLink{front, back};
}

// From the cached faceEdges: each face's sides scattered into their edges' rows.
EdgeLinks linksFromFaceEdges(const PolyMesh& mesh)
{
    const auto& faces = mesh.faces;
    const auto& faceEdges = mesh.faceEdges();
    const label nEdges = static_cast<label>(mesh.edges().size());
    const label nFaces = mesh.nFaces();
    const label nInternal = mesh.nInternalFaces();
    EdgeLinks result;
    bucketScatter<EdgeLink>(
        nEdges, nFaces,
        [&](label f, auto&& emit)
        {
            const auto loop = faces[f];
            const auto fe = faceEdges[f];
            const label back = mesh.owner[f];
            const label front = f < nInternal ? mesh.neighbour[f] : outsideCode(f - nInternal);
            const std::size_t k = loop.size();
            for (std::size_t i = 0; i < k; ++i)
                emit(fe[i], crossing(loop[i] < loop[i + 1 < k ? i + 1 : 0], back, front));
        },
        result.offsets, result.links);
    return result;
}

// Edges and links in one pass, as buildEdges does it: every face side goes to its lower
// point's bucket carrying its upper point and its crossing; each bucket sorted by upper point
// gives the point's edges in order and, side by side, each edge's row of links. The uppers
// and the crossings are scattered into two arrays, so the crossings' array is the links' (no
// copy, no second array of the same size).
EdgeLinks edgesAndLinks(const PolyMesh& mesh, std::vector<Edge>& edges)
{
    struct Side
    {
        label upper;
        EdgeLink link;
    };
    const auto& faces = mesh.faces;
    const label nPoints = mesh.nPoints();
    const label nInternal = mesh.nInternalFaces();
    std::vector<label> bucketStart;
    EdgeLinks result;
    RawVector<label> upper;
    RawVector<EdgeLink>& links = result.links;
    bucketFaceSidesTo<Side>(
        faces, nPoints,
        [&](label f, std::size_t, label a, label b)
        {
            const label front = f < nInternal ? mesh.neighbour[f] : outsideCode(f - nInternal);
            return Side{std::max(a, b), crossing(a < b, mesh.owner[f], front)};
        },
        bucketStart,
        [&](std::size_t total)
        {
            upper.resize(total);
            links.resize(total);
        },
        [&](std::size_t at, const Side& side)
        {
            upper[at] = side.upper;
            links[at] = side.link;
        });
    // Each bucket grouped by upper point, the groups in ascending order and each in the
    // bucket's (face) order: the edges are numbered in (start, end) order. A bucket holds a few
    // dozen sides on a handful of uppers (KeyGroups: std::sort of the whole bucket took 16 ms
    // at 300k tets).
    std::vector<label> edgeStart(nPoints + 1, 0);
#pragma omp parallel if (pd::worthThreads(nPoints))
    {
        KeyGroups byUpper(nPoints);
        std::vector<Side> bucket;
#pragma omp for schedule(dynamic, 1024)
        for (label p = 0; p < nPoints; ++p)
        {
            const label first = bucketStart[p], n = bucketStart[p + 1] - first;
            byUpper.count(n, [&](label i) { return upper[first + i]; });
            bucket.resize(static_cast<std::size_t>(n));
            for (label i = 0; i < n; ++i)
                bucket[byUpper.take(upper[first + i])] = {upper[first + i], links[first + i]};
            for (label i = 0; i < n; ++i)
            {
                upper[first + i] = bucket[i].upper;
                links[first + i] = bucket[i].link;
            }
            edgeStart[p + 1] = byUpper.size();
        }
    }
    for (label p = 0; p < nPoints; ++p) edgeStart[p + 1] += edgeStart[p];
    edges.resize(edgeStart.back());
    result.offsets.resize(edgeStart.back() + 1);
    result.offsets.back() = bucketStart.back();
#pragma omp parallel for schedule(dynamic, 1024) if (pd::worthThreads(nPoints))
    for (label p = 0; p < nPoints; ++p)
    {
        label e = edgeStart[p] - 1;
        for (label s = bucketStart[p]; s < bucketStart[p + 1]; ++s)
            if (s == bucketStart[p] || upper[s] != upper[s - 1])
            {
                edges[++e] = {p, upper[s]};
                result.offsets[e] = s;
            }
    }
    return result;
}

} // namespace

EdgeLinks buildEdgeLinks(const PolyMesh& mesh)
{
    PD_PROFILE("edge links");
    if (mesh.hasEdges()) return linksFromFaceEdges(mesh);
    std::vector<Edge> edges;
    EdgeLinks links = edgesAndLinks(mesh, edges);
    mesh.primeEdges(std::move(edges));
    return links;
}

} // namespace pd
