// walkSimpleRings: one internal dual face per primal edge (one per fan on the boundary),
// walked from the edge links.   out: (nEdges + boundary fans) faces, edge order
#include "dual/DualAssembly.hpp"
#include "dual/EdgeRing.hpp"

namespace pd::assembly
{

namespace
{

// Faces and face values of each chunk of edges, counted from the links, as running sums:
// chunk k's faces start at face[k] and its values at value[k] (nChunks + 1 each).
struct ChunkCounts
{
    std::vector<std::size_t> face, value;
};

// A ring of m links has m cells; a boundary edge's c chains have m - c cells and, each, two
// boundary face centres and the edge's midpoint when it has one.
ChunkCounts countSimpleRings(const Classification& cls, const EdgeLinks& links,
                             const std::vector<label>& edgeMidpoint, label nEdges)
{
    ChunkCounts counts{std::vector<std::size_t>(nChunks + 1, 0),
                       std::vector<std::size_t>(nChunks + 1, 0)};
#pragma omp parallel for schedule(static, 1)
    for (int chunk = 0; chunk < nChunks; ++chunk)
    {
        std::size_t nf = 0, nv = 0;
        for (label e = chunkBegin(nEdges, chunk); e < chunkBegin(nEdges, chunk + 1); ++e)
        {
            const label m = links.offsets[e + 1] - links.offsets[e];
            if (!(cls.edgeFlags[e] & boundaryEdge))
            {
                nf += 1;
                nv += static_cast<std::size_t>(m);
                continue;
            }
            std::size_t chains = 0;
            for (label j = links.offsets[e]; j < links.offsets[e + 1]; ++j)
                chains += isOutside(links.links[j].before) ? 1 : 0;
            nf += chains;
            nv += static_cast<std::size_t>(m) + chains * (edgeMidpoint[e] != NO_INDEX ? 2 : 1);
        }
        counts.face[chunk + 1] = nf;
        counts.value[chunk + 1] = nv;
    }
    for (int chunk = 0; chunk < nChunks; ++chunk)
    {
        counts.face[chunk + 1] += counts.face[chunk];
        counts.value[chunk + 1] += counts.value[chunk];
    }
    return counts;
}

// The set sized for the rings, with room for the boundary faces appended at the join: at most
// one per boundary face corner, each corner adding at most its face centre, two midpoints and
// the point. Unused capacity is address space only: the pages are touched when written.
FaceSet sizedRingSet(const ChunkCounts& counts, std::size_t corners)
{
    FaceSet set;
    const std::size_t nFaces = counts.face.back();
    set.faces.offsets.reserve(nFaces + corners + 1);
    set.faces.offsets.resize(nFaces + 1);
    set.faces.offsets[0] = 0;
    set.faces.values.reserve(counts.value.back() + 4 * corners);
    set.faces.values.resize(counts.value.back());
    for (auto* cells : {&set.backCell, &set.frontCell, &set.patch})
    {
        cells->reserve(nFaces + corners);
        cells->resize(nFaces, NO_INDEX);
    }
    return set;
}

// One edge's links as a Ring (EdgeRing.hpp).
struct LinkRing
{
    const EdgeLink* row;
    int m;
    int size() const { return m; }
    label before(int j) const { return row[j].before; }
    label after(int j) const { return row[j].after; }
};

// One chunk's walk: writes its faces into the ring set from its counted start on.
struct SimpleRingWalk
{
    const Classification& cls;
    const std::vector<Edge>& edges;
    const DualPoints& points;
    FaceSet& set;
    std::size_t face, value;       // where the next face and its values go
    std::size_t faceEnd, valueEnd; // the chunk's counted end
    label nonManifoldEdges = 0;    // boundary edges with several fans
    std::vector<label> loop{};     // the face being walked
    std::vector<int> starts{};     // a boundary edge's links from the outside
    // The edge being walked and its links.
    label e = 0, a = 0, b = 0;
    LinkRing ring{nullptr, 0};

    // `loop` as the next face. The counts came from the links; a walk that disagrees is
    // caught at the edge's end at the latest, but must not write past the chunk meanwhile.
    void emit(label back, label front)
    {
        if (face == faceEnd || value + loop.size() > valueEnd)
            nonManifold("several cell fans", e, a, b);
        std::copy(loop.begin(), loop.end(),
                  set.faces.values.begin() + static_cast<std::ptrdiff_t>(value));
        value += loop.size();
        set.faces.offsets[face + 1] = static_cast<label>(value);
        set.backCell[face] = back;
        set.frontCell[face] = front;
        ++face;
    }

    void walkEdge(const EdgeLinks& links, label edge)
    {
        e = edge;
        a = edges[e].start;
        b = edges[e].end;
        ring = {links.links.data() + links.offsets[e],
                static_cast<int>(links.offsets[e + 1] - links.offsets[e])};
        if (!(cls.edgeFlags[e] & boundaryEdge))
            walkCyclic();
        else
            walkChains();
    }

    // Cyclic ring, started at its lowest cell so the face does not depend on the order the
    // links were filled in.
    void walkCyclic()
    {
        const int m = ring.m;
        int start = 0;
        for (int j = 1; j < m; ++j)
            if (ring.after(j) < ring.after(start)) start = j;
        if (m < 3 || isOutside(ring.after(start))) nonManifold("fewer than 3 cells", e, a, b);
        loop.clear();
        const FanEnd end = walkFan(ring, start, [&](int j) { loop.push_back(ring.after(j)); });
        if (end != FanEnd::closed) nonManifold("open cell fan", e, a, b);
        if (static_cast<int>(loop.size()) != m) nonManifold("several cell fans", e, a, b);
        emit(a, b);
    }

    // Boundary edge: one chain per boundary face the walk enters the mesh through, in the
    // order of those faces.
    void walkChains()
    {
        chainStarts(ring, starts);
        int visited = 0;
        for (int s : starts)
        {
            loop.assign({points.boundaryFaceBase + outsideFace(ring.before(s))});
            const FanEnd end =
                walkFan(ring, s,
                        [&](int j)
                        {
                            const label cell = ring.after(j);
                            if (!isOutside(cell))
                                loop.push_back(cell);
                            else if (j == s)
                                nonManifold("open cell fan", e, a, b);
                            else
                                loop.push_back(points.boundaryFaceBase + outsideFace(cell));
                            ++visited;
                        });
            if (end != FanEnd::boundary) nonManifold("open cell fan", e, a, b);
            if (points.edgeMidpoint[e] != NO_INDEX) loop.push_back(points.edgeMidpoint[e]);
            emit(a, b);
        }
        if (starts.empty()) nonManifold("no boundary face starts a fan", e, a, b);
        if (visited != ring.m) nonManifold("several cell fans", e, a, b);
        if (starts.size() > 1) ++nonManifoldEdges;
    }
};

} // namespace

// The faces are counted first so each chunk writes straight to its place in one set: no chunk
// sets to copy at the join.
FaceSet walkSimpleRings(const PolyMesh& primal, const Classification& cls, const EdgeLinks& links,
                        const DualPoints& points, std::vector<label>& nonManifoldEdges)
{
    const auto& edges = primal.edges();
    const label nEdges = static_cast<label>(edges.size());
    const ChunkCounts counts = countSimpleRings(cls, links, points.edgeMidpoint, nEdges);
    FaceSet set = sizedRingSet(counts, cls.pointBoundaryFaces.values.size());
    forEachChunk(nChunks,
                 [&](int chunk)
                 {
                     SimpleRingWalk walk{cls,
                                         edges,
                                         points,
                                         set,
                                         counts.face[chunk],
                                         counts.value[chunk],
                                         counts.face[chunk + 1],
                                         counts.value[chunk + 1]};
                     walk.loop.reserve(64);
                     const label first = chunkBegin(nEdges, chunk);
                     const label last = chunkBegin(nEdges, chunk + 1);
                     for (label e = first; e < last; ++e) walk.walkEdge(links, e);
                     nonManifoldEdges[chunk] = walk.nonManifoldEdges;
                     PD_ASSERT(walk.face == walk.faceEnd && walk.value == walk.valueEnd);
                 });
    return set;
}

} // namespace pd::assembly
