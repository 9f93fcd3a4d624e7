#include "dual/Classification.hpp"

#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/meshGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd
{

Classification classifyBoundary(const PolyMesh& mesh, const ClassificationOptions& options)
{
    Classification cls;
    const auto& edges = mesh.edges();
    const label nEdges = static_cast<label>(edges.size());
    const label nPoints = mesh.nPoints();
    const label nInternal = mesh.nInternalFaces();
    std::vector<Vec3> boundaryCentres, boundaryAreas;
    computeBoundaryFaceGeometry(mesh.faces, nInternal, mesh.points, boundaryCentres, boundaryAreas);
    auto area = [&](label f) -> const Vec3& { return boundaryAreas[f - nInternal]; };
    auto centre = [&](label f) -> const Vec3& { return boundaryCentres[f - nInternal]; };
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    const double cosFeature = std::cos(options.featureAngle * std::numbers::pi / 180.0);
    // Normals closer than this (sine of the angle) are coplanar: round-off level for meshes
    // whose flat patches are exactly flat, far below any real curvature.
    constexpr double coplanarSine = 1e-10;

    cls.edgeFlags.assign(nEdges, 0);
    cls.concaveEdge.assign(nEdges, 0);
    // The boundary faces of each edge and point: all this needs of edgeFaces and pointFaces,
    // at a fraction of their cost.
    cls.boundaryFaceEdges = buildBoundaryFaceEdges(mesh.faces, nInternal, edges, nPoints);
    cls.pointBoundaryFaces = invertCompactList(mesh.faces, nPoints, nInternal, mesh.nFaces());
    const labelCompactList& pointBoundaryFaces = cls.pointBoundaryFaces;
    // The boundary edges with their boundary faces: the boundary faces' sides sorted by edge
    // (then face), so only the boundary is visited, not every edge of the mesh.
    struct EdgeFace
    {
        label edge, face;
    };
    std::vector<EdgeFace> edgeFaces;
    edgeFaces.reserve(cls.boundaryFaceEdges.values.size());
    for (label b = 0; b < cls.boundaryFaceEdges.size(); ++b)
        for (label e : cls.boundaryFaceEdges[b])
            if (e != NO_INDEX) edgeFaces.push_back({e, nInternal + b});
    std::sort(edgeFaces.begin(), edgeFaces.end(),
              [](const EdgeFace& x, const EdgeFace& y)
              { return x.edge != y.edge ? x.edge < y.edge : x.face < y.face; });
    std::vector<std::size_t> runStart;
    for (std::size_t i = 0; i < edgeFaces.size(); ++i)
        if (i == 0 || edgeFaces[i].edge != edgeFaces[i - 1].edge) runStart.push_back(i);
    runStart.push_back(edgeFaces.size());
    const label nRuns = static_cast<label>(runStart.size()) - 1;
    label nFeatureEdges = 0, nSplitEdges = 0;
#pragma omp parallel for schedule(static) reduction(+ : nFeatureEdges, nSplitEdges) if (pd::worthThreads(nRuns))
    for (label r = 0; r < nRuns; ++r)
    {
        const EdgeFace* bf = edgeFaces.data() + runStart[r];
        const int n = static_cast<int>(runStart[r + 1] - runStart[r]);
        const label e = bf[0].edge;
        std::uint8_t flags = boundaryEdge;
        if (n != 2)
            flags |= featureEdge; // non-manifold (or an open surface)
        else
        {
            const Vec3 n0 = normalised(area(bf[0].face)), n1 = normalised(area(bf[1].face));
            const double c = dot(n0, n1);
            if (facePatch[bf[0].face - nInternal] != facePatch[bf[1].face - nInternal] ||
                c < cosFeature)
                flags |= featureEdge;
            else if (options.preserveBoundary && (c < 0 || mag(cross(n0, n1)) > coplanarSine))
                flags |= splitEdge;
        }
        if (flags & featureEdge) flags |= splitEdge;
        // Re-entrant: each face's centre lies outside the other face's plane.
        if ((flags & featureEdge) && n == 2)
        {
            const Vec3 n0 = normalised(area(bf[0].face));
            const double length = mag(mesh.points[edges[e].end] - mesh.points[edges[e].start]);
            cls.concaveEdge[e] = dot(n0, centre(bf[1].face) - centre(bf[0].face)) > 1e-6 * length;
        }
        if (options.multiCellPoints && ((*options.multiCellPoints)[edges[e].start] ||
                                        (*options.multiCellPoints)[edges[e].end]))
            flags |= splitEdge;
        cls.edgeFlags[e] = flags;
        nFeatureEdges += (flags & featureEdge) ? 1 : 0;
        nSplitEdges += (flags & splitEdge) ? 1 : 0;
    }
    cls.nFeatureEdges = nFeatureEdges;
    cls.nSplitEdges = nSplitEdges;

    // Points: count feature and split edges, and distinct patches.
    cls.featurePoint.assign(nPoints, 0);
    cls.keepPoint.assign(nPoints, 0);
    const auto& points = mesh.points;
    const bool anyKeepPoints = options.keepPoints && !options.keepPoints->empty();
    label nFeaturePoints = 0;
#pragma omp parallel reduction(+ : nFeaturePoints) if (pd::worthThreads(nPoints))
    {
        std::vector<label> seen; // p's boundary edges so far (each is on two or more faces)
#pragma omp for schedule(static)
        for (label p = 0; p < nPoints; ++p)
        {
            // Only boundary edges carry flags: p's are the sides of its boundary faces at p.
            label featureEnds[2] = {NO_INDEX, NO_INDEX}, splitEnds[2] = {NO_INDEX, NO_INDEX};
            int nFeature = 0, nSplit = 0;
            seen.clear();
            for (label f : pointBoundaryFaces[p])
            {
                const SidesAtPoint sides = boundarySidesAt(cls, mesh, f, p);
                for (const label e : {sides.leaving, sides.arriving})
                {
                    if (e == NO_INDEX || std::find(seen.begin(), seen.end(), e) != seen.end())
                        continue;
                    seen.push_back(e);
                    const std::uint8_t flags = cls.edgeFlags[e];
                    const label other = edges[e].start == p ? edges[e].end : edges[e].start;
                    if (flags & featureEdge)
                    {
                        if (nFeature < 2) featureEnds[nFeature] = other;
                        ++nFeature;
                    }
                    if (flags & splitEdge)
                    {
                        if (nSplit < 2) splitEnds[nSplit] = other;
                        ++nSplit;
                    }
                }
            }
            const bool multiCell = options.multiCellPoints && (*options.multiCellPoints)[p];
            if (nSplit == 0)
            {
                // An internal point on an internal surface's free edge: its sides' faces meet at
                // it.
                if (anyKeepPoints && (*options.keepPoints)[p]) cls.keepPoint[p] = 1;
                continue;
            }
            label patches[3];
            int nPatches = 0;
            for (label f : pointBoundaryFaces[p])
            {
                const label patch = facePatch[f - nInternal];
                if (std::find(patches, patches + nPatches, patch) == patches + nPatches &&
                    nPatches < 3)
                    patches[nPatches++] = patch;
            }
            auto turnCosine = [&](const label ends[2])
            {
                // Cosine of the angle between the line's direction before and after p.
                return dot(normalised(points[p] - points[ends[0]]),
                           normalised(points[ends[1]] - points[p]));
            };
            bool corner = nFeature == 1 || nFeature >= 3 || nPatches >= 3;
            if (nFeature == 2 && turnCosine(featureEnds) < cosFeature) corner = true;
            cls.featurePoint[p] = corner;
            nFeaturePoints += corner ? 1 : 0;
            bool keep = corner || multiCell || (anyKeepPoints && (*options.keepPoints)[p]);
            if (!keep && options.preserveBoundary)
            {
                // p itself is needed unless its split edges form one straight line through it.
                const bool straight = nSplit == 2 && 1.0 - turnCosine(splitEnds) < 1e-12;
                keep = !straight;
            }
            // A lone split edge does not cut the fan around p: its midpoint is just a vertex of the
            // one dual face (see buildDualMesh), so p is not needed.
            cls.keepPoint[p] = keep && nSplit != 1;
        }
    }
    cls.nFeaturePoints = nFeaturePoints;
    return cls;
}

} // namespace pd
