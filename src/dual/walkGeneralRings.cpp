// walkGeneralRings: the internal dual faces around each primal edge, walked through the faces
// and split at cuts.   sets: (nChunks) faces of each chunk of edges, in edge order
#include "dual/DualAssembly.hpp"
#include "dual/EdgeRing.hpp"

#include <span>
#include <utility>

namespace pd::assembly
{

namespace
{

// +1 when face `loop` runs a -> b, -1 when b -> a, 0 when the edge is not a side of it.
int edgeDirection(std::span<const label> loop, label a, label b)
{
    const std::size_t k = loop.size();
    for (std::size_t i = 0; i < k; ++i)
        if (loop[i] == a)
        {
            if (loop[(i + 1) % k] == b) return 1;
            if (loop[(i + k - 1) % k] == b) return -1;
            return 0;
        }
    return 0;
}

// One edge's faces as a Ring (EdgeRing.hpp): face i crossed in the right-hand sense about the
// edge a -> b, so the dual face's normal runs a -> b.
struct FaceRing
{
    const PolyMesh& primal;
    const label nInternal;
    std::span<const label> ef{};          // the edge's faces
    std::vector<signed char> direction{}; // +1 where face i runs a -> b, -1 where b -> a

    int size() const { return static_cast<int>(ef.size()); }
    label otherSide(label f) const
    {
        return f < nInternal ? primal.neighbour[f] : outsideCode(f - nInternal);
    }
    label after(int i) const { return direction[i] > 0 ? otherSide(ef[i]) : primal.owner[ef[i]]; }
    label before(int i) const { return direction[i] > 0 ? primal.owner[ef[i]] : otherSide(ef[i]); }
};

// One chunk's walk: ringFaces[i] is crossed before ringCells[i]; a boundary chain ends with
// one more face.
struct GeneralRingWalk
{
    const PolyMesh& primal;
    const std::vector<Edge>& edges;
    const labelCompactList& edgeFaces;
    const Classification& cls;
    const DualCellOf& dualCell;
    const DualPoints& points;
    FaceSet& out;
    Mask& needsMidpoint;
    const label nInternal;
    const bool anySplit;
    label nonManifoldEdges = 0; // boundary edges with several fans
    std::vector<label> loop{};  // the face being emitted
    FaceRing ring{primal, nInternal};
    std::vector<int> starts{};
    std::vector<label> ringFaces{}, ringCells{};
    // The edge being walked.
    label e = 0, a = 0, b = 0;

    void emit(label back, label front) { appendFace(out, loop, back, front, NO_INDEX); }

    // The dual cells of a and b that ring cell i belongs to: a dual face's two sides.
    std::pair<label, label> keyOf(int i) const
    {
        return std::pair{dualCell(a, ringCells[i]), dualCell(b, ringCells[i])};
    }
    // The dual point of primal face f in a ring: a boundary face's centre, an inserted centre,
    // or NO_INDEX.
    label facePoint(label f) const
    {
        return f >= nInternal
                   ? points.boundaryFaceBase + f - nInternal
                   : (points.faceCentrePoint.empty() ? NO_INDEX : points.faceCentrePoint[f]);
    }
    label cutPoint(int i) const
    {
        const label x = facePoint(ringFaces[i]);
        PD_ASSERT(x != NO_INDEX); // the driver inserts the centres of all cut faces
        return x;
    }
    // The edge's midpoint, or a placeholder for one numbered after the walk.
    label midpointOrPlaceholder()
    {
        if (points.edgeMidpoint[e] != NO_INDEX) return points.edgeMidpoint[e];
        needsMidpoint[e] = 1;
        return PendingMidpoint{e}.code();
    }

    void walkEdge(label edge);
    void walkCyclic();
    void walkChains();
    void emitRing(bool cyclic);
    void emitUncut(bool cyclic);
    void emitOpenPieces(label mid);
    void emitCyclicPieces(label mid, int firstCut);
};

void GeneralRingWalk::walkEdge(label edge)
{
    e = edge;
    a = edges[e].start;
    b = edges[e].end;
    ring.ef = edgeFaces[e];
    const int m = ring.size();
    ring.direction.resize(m);
    for (int i = 0; i < m; ++i)
    {
        ring.direction[i] = static_cast<signed char>(edgeDirection(primal.faces[ring.ef[i]], a, b));
        if (ring.direction[i] == 0) nonManifold("inconsistent face/edge addressing", e, a, b);
    }
    if (!(cls.edgeFlags[e] & boundaryEdge))
        walkCyclic();
    else
        walkChains();
}

void GeneralRingWalk::walkCyclic()
{
    ringFaces.clear();
    ringCells.clear();
    const FanEnd end = walkFan(ring, 0,
                               [&](int i)
                               {
                                   ringFaces.push_back(ring.ef[i]);
                                   ringCells.push_back(ring.after(i));
                               });
    if (end != FanEnd::closed) nonManifold("open cell fan", e, a, b);
    if (ringCells.size() < 3) nonManifold("fewer than 3 cells", e, a, b);
    emitRing(true);
}

// Boundary edge: one chain per boundary face the walk enters the mesh through.
void GeneralRingWalk::walkChains()
{
    int chains = 0;
    chainStarts(ring, starts);
    for (int s : starts)
    {
        ringFaces.clear();
        ringCells.clear();
        const FanEnd end = walkFan(ring, s,
                                   [&](int i)
                                   {
                                       ringFaces.push_back(ring.ef[i]);
                                       if (!isOutside(ring.after(i)))
                                           ringCells.push_back(ring.after(i));
                                   });
        if (end != FanEnd::boundary || ringCells.empty()) nonManifold("open cell fan", e, a, b);
        emitRing(false);
        ++chains;
    }
    if (chains == 0) nonManifold("no boundary face starts a fan", e, a, b);
    if (chains > 1) ++nonManifoldEdges;
}

// Emits the faces of one ring: split into pieces between dual-cell changes (cuts).
void GeneralRingWalk::emitRing(bool cyclic)
{
    const int k = static_cast<int>(ringCells.size());
    // cut[i]: the face between ringCells[i-1] and ringCells[i] separates dual cells.
    int firstCut = -1, nCuts = 0;
    for (int i = cyclic ? 0 : 1; anySplit && i < k; ++i)
    {
        const int prev = i == 0 ? k - 1 : i - 1;
        if (keyOf(prev) != keyOf(i))
        {
            if (firstCut < 0) firstCut = i;
            ++nCuts;
        }
    }
    if (nCuts == 0) return emitUncut(cyclic);
    const label mid = midpointOrPlaceholder();
    if (!cyclic) return emitOpenPieces(mid);
    emitCyclicPieces(mid, firstCut);
}

// The whole ring as one face (a boundary chain closed by its faces' centres and the midpoint).
void GeneralRingWalk::emitUncut(bool cyclic)
{
    const int k = static_cast<int>(ringCells.size());
    loop.clear();
    if (!cyclic) loop.push_back(facePoint(ringFaces[0]));
    for (int i = 0; i < k; ++i)
    {
        if (cyclic || i > 0)
            if (const label x = facePoint(ringFaces[i]); x != NO_INDEX) loop.push_back(x);
        loop.push_back(ringCells[i]);
    }
    if (!cyclic)
    {
        loop.push_back(facePoint(ringFaces[k]));
        if (points.edgeMidpoint[e] != NO_INDEX) loop.push_back(points.edgeMidpoint[e]);
    }
    if (loop.size() < 3) nonManifold("degenerate dual face", e, a, b);
    const auto key = keyOf(0);
    emit(key.first, key.second);
}

// A cut boundary chain: the first piece from the entry boundary face to the first cut, the
// last from the last cut to the exit face.
void GeneralRingWalk::emitOpenPieces(label mid)
{
    const int k = static_cast<int>(ringCells.size());
    PD_ASSERT(cls.edgeFlags[e] & splitEdge);
    loop.assign({facePoint(ringFaces[0])});
    int i = 0;
    for (;;)
    {
        loop.push_back(ringCells[i]);
        const auto key = keyOf(i);
        ++i;
        if (i == k)
        {
            // The last piece started at a cut, so it already begins with mid.
            loop.push_back(facePoint(ringFaces[k]));
            emit(key.first, key.second);
            break;
        }
        if (keyOf(i) != key)
        {
            // A piece between two cuts (a cell split into more than two pieces along the
            // ring) already begins with mid.
            loop.push_back(cutPoint(i));
            if (loop.front() != mid) loop.push_back(mid);
            emit(key.first, key.second);
            loop.assign({mid, cutPoint(i)});
        }
        else if (const label x = facePoint(ringFaces[i]); x != NO_INDEX)
            loop.push_back(x);
    }
}

// A cut cyclic ring: pieces from cut to cut, starting at the first.
void GeneralRingWalk::emitCyclicPieces(label mid, int firstCut)
{
    const int k = static_cast<int>(ringCells.size());
    loop.assign({mid, cutPoint(firstCut)});
    for (int step = 0; step < k; ++step)
    {
        const int i = (firstCut + step) % k;
        loop.push_back(ringCells[i]);
        const auto key = keyOf(i);
        const int next = (i + 1) % k;
        if (keyOf(next) != key)
        {
            loop.push_back(cutPoint(next));
            emit(key.first, key.second);
            loop.assign({mid, cutPoint(next)});
        }
        else if (const label x = facePoint(ringFaces[next]); x != NO_INDEX)
            loop.push_back(x);
    }
}

// About one face of ~6 vertices per edge: the chunk's set grows once, not per face.
void reserveForEdgeRings(FaceSet& out, label nEdgesHere)
{
    const std::size_t n = static_cast<std::size_t>(nEdgesHere) + 16;
    out.faces.reserve(static_cast<label>(n), 7 * n);
    out.backCell.reserve(n);
    out.frontCell.reserve(n);
    out.patch.reserve(n);
}

} // namespace

void walkGeneralRings(const PolyMesh& primal, const Classification& cls, const DualCellOf& dualCell,
                      const DualPoints& points, std::vector<FaceSet>& sets, Mask& needsMidpoint,
                      std::vector<label>& nonManifoldEdges)
{
    const auto& edges = primal.edges();
    const auto& edgeFaces = primal.edgeFaces(); // built before the parallel walk reads it
    const label nEdges = static_cast<label>(edges.size());
    const bool anySplit = dualCell.pointCells != nullptr;
    forEachChunk(static_cast<int>(sets.size()),
                 [&](int chunk)
                 {
                     GeneralRingWalk walk{primal,      edges,         edgeFaces,
                                          cls,         dualCell,      points,
                                          sets[chunk], needsMidpoint, primal.nInternalFaces(),
                                          anySplit};
                     walk.loop.reserve(64);
                     const label first = chunkBegin(nEdges, chunk);
                     const label last = chunkBegin(nEdges, chunk + 1);
                     reserveForEdgeRings(sets[chunk], last - first);
                     for (label e = first; e < last; ++e) walk.walkEdge(e);
                     nonManifoldEdges[chunk] = walk.nonManifoldEdges;
                 });
}

} // namespace pd::assembly
