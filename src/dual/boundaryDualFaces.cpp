// boundaryDualFaces: per primal boundary point, the dual boundary faces around it, one per fan
// of boundary faces between split edges.   sets: (nChunks) faces of each chunk of points
#include "core/Mask.hpp"
#include "dual/DualAssembly.hpp"

namespace pd::assembly
{

namespace
{

struct Corner
{
    label face;     // boundary face id
    label nextEdge; // edge from p to the face's next vertex (the wedge side it starts at)
    label prevEdge; // edge from the previous vertex to p (the side it ends at)
};

// One chunk's walk: the boundary faces around each point in the right-hand sense about the
// outward normal, split into wedges at split edges.
struct BoundaryFanWalk
{
    const PolyMesh& primal;
    const Classification& cls;
    const DualCellOf& dualCell;
    const DualPoints& points;
    const std::vector<label>& facePatch;
    FaceSet& out;
    std::vector<label> loop{}; // the face being walked
    std::vector<Corner> corners{};
    Mask visited{};
    // The point being walked, and whether its split edges cut its fan open.
    label p = 0;
    bool cutsFan = false;

    bool isSplit(label e) const { return cls.edgeFlags[e] & splitEdge; }

    void walkPoint(label point);
    std::size_t following(std::size_t c) const;
    void walk(std::size_t start, bool wedge);
};

void BoundaryFanWalk::walkPoint(label point)
{
    p = point;
    corners.clear();
    // Only the boundary faces around each point and their edges (the classification made them).
    for (label f : cls.pointBoundaryFaces[p])
    {
        const SidesAtPoint sides = boundarySidesAt(cls, primal, f, p);
        corners.push_back({f, sides.leaving, sides.arriving});
    }
    if (corners.empty()) return;
    visited.assign(corners.size(), false);
    // A point with a single split edge has one dual face around it; the edge's midpoint is a
    // vertex of it (a fan cannot be cut open along one slit).
    int nSplitHere = 0;
    for (const Corner& c : corners) nSplitHere += isSplit(c.nextEdge) ? 1 : 0;
    cutsFan = nSplitHere > 1;
    for (std::size_t c = 0; c < corners.size(); ++c)
        if (!visited[c] && cutsFan && isSplit(corners[c].nextEdge)) walk(c, true);
    for (std::size_t c = 0; c < corners.size(); ++c)
        if (!visited[c]) walk(c, false);
}

// The corner across c's end side, if that side is not a split edge (corners.size() if none).
std::size_t BoundaryFanWalk::following(std::size_t c) const
{
    const label e = corners[c].prevEdge;
    if (cutsFan && isSplit(e)) return corners.size();
    for (std::size_t d = 0; d < corners.size(); ++d)
        if (d != c && corners[d].nextEdge == e) return d;
    return corners.size();
}

// The face from corner `start` on: a wedge from p and the midpoint of its start side to the
// next split edge, or (wedge false) a closed fan.
void BoundaryFanWalk::walk(std::size_t start, bool wedge)
{
    const label nInternal = primal.nInternalFaces();
    loop.clear();
    if (wedge)
    {
        if (points.keptPoint[p] != NO_INDEX) loop.push_back(points.keptPoint[p]);
        loop.push_back(points.edgeMidpoint[corners[start].nextEdge]);
    }
    std::size_t c = start;
    for (;;)
    {
        visited[c] = true;
        loop.push_back(points.boundaryFaceBase + corners[c].face - nInternal);
        const std::size_t d = following(c);
        if (d == corners.size())
        {
            if (!wedge) nonManifold("open boundary fan at a point", corners[c].prevEdge, p, p);
            loop.push_back(points.edgeMidpoint[corners[c].prevEdge]);
            break;
        }
        if (!cutsFan && isSplit(corners[c].prevEdge))
            loop.push_back(points.edgeMidpoint[corners[c].prevEdge]);
        if (d == start || visited[d]) break;
        c = d;
    }
    if (loop.size() < 3)
        throw TopologyError("degenerate dual boundary face at point " + std::to_string(p));
    appendFace(out, loop, dualCell(p, primal.owner[corners[start].face]), NO_INDEX,
               facePatch[corners[start].face - nInternal]);
}

} // namespace

void boundaryDualFaces(const PolyMesh& primal, const Classification& cls,
                       const DualCellOf& dualCell, const DualPoints& points,
                       const std::vector<label>& facePatch, std::vector<FaceSet>& sets)
{
    const label nPoints = primal.nPoints();
    forEachChunk(static_cast<int>(sets.size()),
                 [&](int chunk)
                 {
                     BoundaryFanWalk walk{primal, cls, dualCell, points, facePatch, sets[chunk]};
                     walk.loop.reserve(64);
                     const label first = chunkBegin(nPoints, chunk);
                     const label last = chunkBegin(nPoints, chunk + 1);
                     for (label p = first; p < last; ++p) walk.walkPoint(p);
                 });
}

} // namespace pd::assembly
