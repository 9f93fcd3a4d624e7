#include "dual/Classification.hpp"

#include "core/RadixSort.hpp"
#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/meshGeometry.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace pd
{

namespace
{

// The boundary faces' sides sorted by edge (then face), in runs of one edge each: so only the
// boundary is visited, not every edge of the mesh.
struct BoundaryEdgeRuns
{
    struct EdgeFace
    {
        label edge, face;
    };
    std::vector<EdgeFace> edgeFaces; // (boundary face sides) sorted by edge, then face
    std::vector<std::size_t> start;  // (nRuns + 1) first side of each run
};

BoundaryEdgeRuns boundaryEdgeRuns(const Classification& cls, label nInternal, label nEdges)
{
    BoundaryEdgeRuns runs;
    auto& edgeFaces = runs.edgeFaces;
    edgeFaces.reserve(cls.boundaryFaceEdges.values.size());
    for (label b = 0; b < cls.boundaryFaceEdges.size(); ++b)
        for (label e : cls.boundaryFaceEdges[b])
            if (e != NO_INDEX) edgeFaces.push_back({e, nInternal + b});
    // Listed by face: stable by edge is by edge, then face.
    radixSortBy(edgeFaces, static_cast<int>(std::bit_width(static_cast<std::uint64_t>(nEdges))),
                [](const BoundaryEdgeRuns::EdgeFace& x) { return x.edge; });
    for (std::size_t i = 0; i < edgeFaces.size(); ++i)
        if (i == 0 || edgeFaces[i].edge != edgeFaces[i - 1].edge) runs.start.push_back(i);
    runs.start.push_back(edgeFaces.size());
    return runs;
}

// The boundary edges' flags (feature, split) and re-entrant (concave) feature edges, from the
// angle and patches of their boundary faces; counts into cls.
void classifyEdges(const PolyMesh& mesh, const ClassificationOptions& options,
                   const std::vector<label>& facePatch, double cosFeature, Classification& cls)
{
    const auto& edges = mesh.edges();
    const label nInternal = mesh.nInternalFaces();
    std::vector<Vec3> boundaryCentres, boundaryAreas;
    computeBoundaryFaceGeometry(mesh.faces, nInternal, mesh.points, boundaryCentres, boundaryAreas);
    auto area = [&](label f) -> const Vec3& { return boundaryAreas[f - nInternal]; };
    auto centre = [&](label f) -> const Vec3& { return boundaryCentres[f - nInternal]; };
    // Normals closer than this (sine of the angle) are coplanar: round-off level for meshes
    // whose flat patches are exactly flat, far below any real curvature.
    constexpr double coplanarSine = 1e-10;
    const BoundaryEdgeRuns runs =
        boundaryEdgeRuns(cls, nInternal, static_cast<label>(edges.size()));
    const label nRuns = static_cast<label>(runs.start.size()) - 1;
    label nFeatureEdges = 0, nSplitEdges = 0;
    const bool anyKiteFaces = options.kiteFaces && !options.kiteFaces->empty();
#pragma omp parallel for schedule(static) reduction(+ : nFeatureEdges, nSplitEdges) if (pd::worthThreads(nRuns))
    for (label r = 0; r < nRuns; ++r)
    {
        const BoundaryEdgeRuns::EdgeFace* bf = runs.edgeFaces.data() + runs.start[r];
        const int n = static_cast<int>(runs.start[r + 1] - runs.start[r]);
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
        if (anyKiteFaces)
            for (int i = 0; i < n; ++i)
                if ((*options.kiteFaces)[bf[i].face - nInternal]) flags |= splitEdge;
        if (options.multiCellPoints && ((*options.multiCellPoints)[edges[e].start] ||
                                        (*options.multiCellPoints)[edges[e].end]))
            flags |= splitEdge;
        cls.edgeFlags[e] = flags;
        nFeatureEdges += (flags & featureEdge) ? 1 : 0;
        nSplitEdges += (flags & splitEdge) ? 1 : 0;
    }
    cls.nFeatureEdges = nFeatureEdges;
    cls.nSplitEdges = nSplitEdges;
}

// The feature and split edges at a boundary point p: how many, and the far ends of the
// first two of each. `seen` is scratch.
struct EdgesAtPoint
{
    label featureEnds[2] = {NO_INDEX, NO_INDEX}, splitEnds[2] = {NO_INDEX, NO_INDEX};
    int nFeature = 0, nSplit = 0;
};

EdgesAtPoint flaggedEdgesAt(const PolyMesh& mesh, const Classification& cls, label p,
                            std::vector<label>& seen)
{
    const auto& edges = mesh.edges();
    EdgesAtPoint out;
    seen.clear();
    // Only boundary edges carry flags: p's are the sides of its boundary faces at p.
    for (label f : cls.pointBoundaryFaces[p])
    {
        const SidesAtPoint sides = boundarySidesAt(cls, mesh, f, p);
        for (const label e : {sides.leaving, sides.arriving})
        {
            if (e == NO_INDEX || std::find(seen.begin(), seen.end(), e) != seen.end()) continue;
            seen.push_back(e);
            const std::uint8_t flags = cls.edgeFlags[e];
            const label other = edges[e].start == p ? edges[e].end : edges[e].start;
            if (flags & featureEdge)
            {
                if (out.nFeature < 2) out.featureEnds[out.nFeature] = other;
                ++out.nFeature;
            }
            if (flags & splitEdge)
            {
                if (out.nSplit < 2) out.splitEnds[out.nSplit] = other;
                ++out.nSplit;
            }
        }
    }
    return out;
}

// Points: corners (feature lines end, branch, turn, or 3+ patches meet) and the points kept
// as dual points, from their feature and split edges; the count into cls.
void classifyPoints(const PolyMesh& mesh, const ClassificationOptions& options,
                    const std::vector<label>& facePatch, double cosFeature, Classification& cls)
{
    const label nPoints = mesh.nPoints();
    const label nInternal = mesh.nInternalFaces();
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
            const EdgesAtPoint at = flaggedEdgesAt(mesh, cls, p, seen);
            const bool multiCell = options.multiCellPoints && (*options.multiCellPoints)[p];
            if (at.nSplit == 0)
            {
                // An internal point on an internal surface's free edge: its sides' faces meet at
                // it.
                if (anyKeepPoints && (*options.keepPoints)[p]) cls.keepPoint[p] = 1;
                continue;
            }
            label patches[3];
            int nPatches = 0;
            for (label f : cls.pointBoundaryFaces[p])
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
            bool corner = at.nFeature == 1 || at.nFeature >= 3 || nPatches >= 3;
            if (at.nFeature == 2 && turnCosine(at.featureEnds) < cosFeature) corner = true;
            cls.featurePoint[p] = corner;
            nFeaturePoints += corner ? 1 : 0;
            bool keep = corner || multiCell || (anyKeepPoints && (*options.keepPoints)[p]);
            if (!keep && options.preserveBoundary)
            {
                // p itself is needed unless its split edges form one straight line through it.
                const bool straight = at.nSplit == 2 && 1.0 - turnCosine(at.splitEnds) < 1e-12;
                keep = !straight;
            }
            // A lone split edge does not cut the fan around p: its midpoint is just a vertex of the
            // one dual face (see buildDualMesh), so p is not needed.
            cls.keepPoint[p] = keep && at.nSplit != 1;
        }
    }
    cls.nFeaturePoints = nFeaturePoints;
}

} // namespace

Classification classifyBoundary(const PolyMesh& mesh, const ClassificationOptions& options)
{
    Classification cls;
    const auto& edges = mesh.edges();
    const label nEdges = static_cast<label>(edges.size());
    const label nPoints = mesh.nPoints();
    const label nInternal = mesh.nInternalFaces();
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    const double cosFeature = std::cos(options.featureAngle * std::numbers::pi / 180.0);
    cls.edgeFlags.assign(nEdges, 0);
    cls.concaveEdge.assign(nEdges, 0);
    // The boundary faces of each edge and point: all this needs of edgeFaces and pointFaces,
    // at a fraction of their cost.
    cls.boundaryFaceEdges = buildBoundaryFaceEdges(mesh.faces, nInternal, edges, nPoints);
    cls.pointBoundaryFaces = invertCompactList(mesh.faces, nPoints, nInternal, mesh.nFaces());
    classifyEdges(mesh, options, facePatch, cosFeature, cls);
    classifyPoints(mesh, options, facePatch, cosFeature, cls);
    return cls;
}

} // namespace pd
