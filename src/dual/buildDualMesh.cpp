#include "core/Profile.hpp"
#include "dual/DualMesh.hpp"

#include "dual/Sectors.hpp"

#include "dual/EdgeLinks.hpp"

#include "core/Error.hpp"
#include "core/UnionFind.hpp"
#include "dual/DualQuality.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/orderFaces.hpp"

#include <algorithm>
#include <exception>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

namespace pd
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

[[noreturn]] void nonManifold(const std::string& what, label e, label a, label b)
{
    throw InputError("primal mesh", 0,
                     what + " around edge " + std::to_string(e) + " (points " + std::to_string(a) +
                         ", " + std::to_string(b) +
                         "): the mesh is not a valid manifold volume mesh");
}

// The primal data every assembly round shares.
struct DualInputs
{
    Classification cls;
    bool recordOrigins = false;
    const std::vector<std::uint8_t>* cutFaces =
        nullptr;                       // internal surfaces (DualOptions::cutFaces)
    std::vector<Vec3> cellCentres;     // (nCells) central points
    std::vector<Vec3> boundaryCentres; // (nBoundaryFaces) central points
    std::optional<EdgeLinks>
        links; // made with the edges, for the first assembly's rings (which drops them)
};

// Which dual cell each (primal point, primal cell around it) pair belongs to: one per point,
// or several for points whose dual cell is split (multi-cell points).
struct CellSplit
{
    std::vector<label> cellStart; // (nPoints+1) first dual cell of each point
    labelCompactList sector;      // (nPoints) row aligned with pointCells[p]; empty = one cell
};

CellSplit unsplit(label nPoints)
{
    CellSplit split;
    split.cellStart.resize(nPoints + 1);
    std::iota(split.cellStart.begin(), split.cellStart.end(), 0);
    split.sector.offsets.assign(nPoints + 1, 0);
    return split;
}

constexpr int nChunks = 64;

// First item of chunk k of n items.
label chunkBegin(label n, int k)
{
    return static_cast<label>(static_cast<long>(n) * k / nChunks);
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

void appendFace(FaceSet& out, const std::vector<label>& loop, label back, label front, label patch)
{
    out.faces.appendRow(loop.begin(), loop.end());
    out.backCell.push_back(back);
    out.frontCell.push_back(front);
    out.patch.push_back(patch);
}

// Runs body(chunk) for chunks 0..n-1 in parallel. Exceptions are rethrown after the loop, the
// first chunk's first, so errors do not depend on the thread count either.
template <class Body> void forEachChunk(int n, Body&& body)
{
    std::vector<std::exception_ptr> errors(n);
#pragma omp parallel for schedule(dynamic, 1)
    for (int chunk = 0; chunk < n; ++chunk)
    {
        try
        {
            body(chunk);
        }
        catch (...)
        {
            errors[chunk] = std::current_exception();
        }
    }
    for (auto& error : errors)
        if (error) std::rethrow_exception(error);
}

// Runs body(chunk, loop, emit) for every chunk in parallel; emit(back, front, patch) appends
// `loop` as a face to the chunk's own set.
template <class Body> void assembleInChunks(std::vector<FaceSet>& sets, Body&& body)
{
    forEachChunk(static_cast<int>(sets.size()),
                 [&](int chunk)
                 {
                     std::vector<label> loop;
                     loop.reserve(64);
                     auto emit = [&](label back, label front, label patch)
                     { appendFace(sets[chunk], loop, back, front, patch); };
                     body(chunk, loop, emit);
                 });
}

// Assembles the dual mesh. Internal primal faces flagged in `insertFaceCentre` contribute their
// centre as a dual point between the two cell centres in every dual face that crosses them
// (the barycentric refinement); multi-cell points give one dual cell per sector, separated by
// the kites [p, mid(e1), centre(f), mid(e2)] of the primal faces between sectors.
// The cell centres move into the dual's points (they are its first nCells points), so
// in.cellCentres is empty afterwards.
PolyMesh assembleDual(const PolyMesh& primal, DualInputs& in,
                      const std::vector<bool>& insertFaceCentre, const CellSplit& split,
                      DualReport& report)
{
    PD_PROFILE("assemble dual");
    std::optional<ProfileScope> setupScope(std::in_place, "dual points");
    const label nCells = primal.nCells();
    const label nPoints = primal.nPoints();
    const label nInternal = primal.nInternalFaces();
    const label nBoundary = primal.nBoundaryFaces();
    const auto& faces = primal.faces;
    const auto& owner = primal.owner;
    const auto& neighbour = primal.neighbour;
    const auto& edges = primal.edges();
    const label nEdges = static_cast<label>(edges.size());
    // Point-cell addressing only when some dual cell is split (it is costly to build).
    const bool anySplit = split.cellStart.back() != nPoints;
    // No dual cell split and no face centre inserted (the first round on most meshes): every
    // edge's ring is one face between the dual cells of its two points, walked from the edge
    // links alone. Otherwise the general walk, which needs the faces themselves.
    const bool simpleRings = !anySplit && insertFaceCentre.empty();
    const labelCompactList* pointCells = anySplit ? &primal.pointCells() : nullptr;
    const std::vector<label> facePatch = primal.boundaryFacePatch();
    for (label b = 0; b < nBoundary; ++b)
        if (facePatch[b] == NO_INDEX)
            throw InputError("primal mesh", 0,
                             "boundary face " + std::to_string(nInternal + b) + " is in no patch");

    const Classification& cls = in.cls;
    auto dualCell = [&](label p, label c)
    {
        const auto row = split.sector[p];
        if (row.empty()) return split.cellStart[p];
        const auto cells = (*pointCells)[p];
        const auto it = std::lower_bound(cells.begin(), cells.end(), c);
        PD_DEBUG_ASSERT(it != cells.end() && *it == c);
        return split.cellStart[p] + row[it - cells.begin()];
    };

    // Dual points: cell centres, boundary face centres, split-edge midpoints, kept points,
    // inserted face centres, then midpoints of internal edges whose dual face is cut.
    const label boundaryFaceBase = nCells;
    const label midpointBase = boundaryFaceBase + nBoundary;
    std::vector<label> edgeMidpoint(nEdges, NO_INDEX);
    label nDualPoints = midpointBase;
    for (label e = 0; e < nEdges; ++e)
        if (cls.edgeFlags[e] & splitEdge) edgeMidpoint[e] = nDualPoints++;
    std::vector<label> keptPoint(nPoints, NO_INDEX);
    for (label p = 0; p < nPoints; ++p)
        if (cls.keepPoint[p]) keptPoint[p] = nDualPoints++;
    report.keptPoints = nDualPoints - midpointBase - cls.nSplitEdges;
    std::vector<label> faceCentrePoint(insertFaceCentre.empty() ? 0 : nInternal, NO_INDEX);
    for (label f = 0; f < static_cast<label>(faceCentrePoint.size()); ++f)
        if (insertFaceCentre[f]) faceCentrePoint[f] = nDualPoints++;

    PD_ASSERT(static_cast<label>(in.cellCentres.size()) == nCells);
    std::vector<Vec3> dualPoints = std::move(in.cellCentres);
    in.cellCentres.clear();
    dualPoints.resize(nDualPoints);
    std::copy(in.boundaryCentres.begin(), in.boundaryCentres.end(),
              dualPoints.begin() + boundaryFaceBase);
    for (label e = 0; e < nEdges; ++e)
        if (edgeMidpoint[e] != NO_INDEX)
            dualPoints[edgeMidpoint[e]] =
                0.5 * (primal.points[edges[e].start] + primal.points[edges[e].end]);
    for (label p = 0; p < nPoints; ++p)
        if (keptPoint[p] != NO_INDEX) dualPoints[keptPoint[p]] = primal.points[p];
    for (label f = 0; f < static_cast<label>(faceCentrePoint.size()); ++f)
        if (faceCentrePoint[f] != NO_INDEX)
        {
            Vec3 area;
            faceCentreAndArea(faces[f], primal.points, dualPoints[faceCentrePoint[f]], area);
        }
    // Midpoints of the internal edges whose dual face is cut are allocated after the parallel
    // assembly (in edge order): meanwhile faces hold the placeholder -2 - e.
    auto midpointOf = [&](label e)
    {
        if (edgeMidpoint[e] == NO_INDEX)
        {
            edgeMidpoint[e] = static_cast<label>(dualPoints.size());
            dualPoints.push_back(0.5 *
                                 (primal.points[edges[e].start] + primal.points[edges[e].end]));
        }
        return edgeMidpoint[e];
    };
    std::vector<char> needsMidpoint(nEdges, 0);

    // Edges (and, below, points) are assembled in a fixed number of chunks, in parallel, each
    // into its own face set (the simple rings: into its own range of one set); the sets are
    // joined in chunk order, so the result does not depend on the number of threads. Errors
    // are rethrown after the loop, the first chunk's first.
    setupScope.reset();
    std::vector<FaceSet> chunkSets(nChunks);
    std::optional<ProfileScope> ringsScope(std::in_place, "edge rings");
    std::vector<label> chunkNonManifold(nChunks, 0);

    // Internal dual faces: the ring of cells around each primal edge a -> b, walked through
    // face/cell adjacency in the right-hand sense about the edge, so the normal runs a -> b.
    // ringFaces[i] is crossed before ringCells[i]; a boundary chain ends with one more face.
    // The simple rings go straight to their place in one set (faces counted from the links
    // first), with room reserved for the boundary faces appended at the join: no chunk sets to
    // copy. Unused capacity is address space only: the pages are touched when written.
    FaceSet ringSet;
    if (simpleRings)
    {
        if (!in.links) in.links = buildEdgeLinks(primal);
        const EdgeLinks& links = *in.links;
        // A ring of m links has m cells; a boundary edge's c chains have m - c cells and, each,
        // two boundary face centres and the edge's midpoint when it has one.
        std::vector<std::size_t> chunkFace(nChunks + 1, 0), chunkValue(nChunks + 1, 0);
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
            chunkFace[chunk + 1] = nf;
            chunkValue[chunk + 1] = nv;
        }
        for (int chunk = 0; chunk < nChunks; ++chunk)
        {
            chunkFace[chunk + 1] += chunkFace[chunk];
            chunkValue[chunk + 1] += chunkValue[chunk];
        }
        // Boundary faces: at most one per boundary face corner, each corner adding at most its
        // face centre, two midpoints and the point.
        const std::size_t corners = cls.pointBoundaryFaces.values.size();
        ringSet.faces.offsets.reserve(chunkFace.back() + corners + 1);
        ringSet.faces.offsets.resize(chunkFace.back() + 1);
        ringSet.faces.offsets[0] = 0;
        ringSet.faces.values.reserve(chunkValue.back() + 4 * corners);
        ringSet.faces.values.resize(chunkValue.back());
        for (auto* cells : {&ringSet.backCell, &ringSet.frontCell, &ringSet.patch})
        {
            cells->reserve(chunkFace.back() + corners);
            cells->resize(chunkFace.back(), NO_INDEX);
        }
        forEachChunk(
            nChunks,
            [&](int chunk)
            {
                label& nonManifoldHere = chunkNonManifold[chunk];
                const label first = chunkBegin(nEdges, chunk), last = chunkBegin(nEdges, chunk + 1);
                std::size_t face = chunkFace[chunk], value = chunkValue[chunk];
                std::vector<label> loop;
                loop.reserve(64);
                std::vector<std::size_t> starts;
                for (label e = first; e < last; ++e)
                {
                    const label a = edges[e].start, b = edges[e].end;
                    // The counts came from the links; a walk that disagrees is caught at the edge's
                    // end at the latest, but must not write past the chunk meanwhile.
                    auto emit = [&](label back, label front)
                    {
                        if (face == chunkFace[chunk + 1] ||
                            value + loop.size() > chunkValue[chunk + 1])
                            nonManifold("several cell fans", e, a, b);
                        std::copy(loop.begin(), loop.end(),
                                  ringSet.faces.values.begin() +
                                      static_cast<std::ptrdiff_t>(value));
                        value += loop.size();
                        ringSet.faces.offsets[face + 1] = static_cast<label>(value);
                        ringSet.backCell[face] = back;
                        ringSet.frontCell[face] = front;
                        ++face;
                    };
                    const EdgeLink* row = links.links.data() + links.offsets[e];
                    const int m = static_cast<int>(links.offsets[e + 1] - links.offsets[e]);
                    // The link that leaves `cell`, or -1.
                    auto leaving = [&](label cell)
                    {
                        for (int j = 0; j < m; ++j)
                            if (row[j].before == cell) return j;
                        return -1;
                    };
                    if (!(cls.edgeFlags[e] & boundaryEdge))
                    {
                        // Cyclic ring, started at its lowest cell so the face does not depend on
                        // the order the links were filled in.
                        int start = 0;
                        for (int j = 1; j < m; ++j)
                            if (row[j].after < row[start].after) start = j;
                        if (m < 3 || isOutside(row[start].after))
                            nonManifold("fewer than 3 cells", e, a, b);
                        loop.clear();
                        int j = start;
                        for (int step = 0; step < m; ++step)
                        {
                            const label cell = row[j].after;
                            loop.push_back(cell);
                            j = leaving(cell);
                            if (j < 0) nonManifold("open cell fan", e, a, b);
                            if (j == start) break;
                        }
                        if (j != start || static_cast<int>(loop.size()) != m)
                            nonManifold("several cell fans", e, a, b);
                        emit(a, b);
                        continue;
                    }
                    // Boundary edge: one chain per boundary face the walk enters the mesh through,
                    // in the order of those faces.
                    starts.clear();
                    for (int j = 0; j < m; ++j)
                        if (isOutside(row[j].before)) starts.push_back(static_cast<std::size_t>(j));
                    std::sort(starts.begin(), starts.end(),
                              [&](std::size_t x, std::size_t y)
                              { return row[x].before > row[y].before; });
                    int visited = 0;
                    for (std::size_t s : starts)
                    {
                        loop.assign({boundaryFaceBase + outsideFace(row[s].before)});
                        int j = static_cast<int>(s);
                        ++visited;
                        for (int step = 0;; ++step)
                        {
                            const label cell = row[j].after;
                            if (isOutside(cell) || step == m) nonManifold("open cell fan", e, a, b);
                            loop.push_back(cell);
                            j = leaving(cell);
                            if (j < 0) nonManifold("open cell fan", e, a, b);
                            ++visited;
                            if (isOutside(row[j].after))
                            {
                                loop.push_back(boundaryFaceBase + outsideFace(row[j].after));
                                break;
                            }
                        }
                        if (edgeMidpoint[e] != NO_INDEX) loop.push_back(edgeMidpoint[e]);
                        emit(a, b);
                    }
                    if (starts.empty()) nonManifold("no boundary face starts a fan", e, a, b);
                    if (visited != m) nonManifold("several cell fans", e, a, b);
                    if (starts.size() > 1) ++nonManifoldHere;
                }
                PD_ASSERT(face == chunkFace[chunk + 1] && value == chunkValue[chunk + 1]);
            });
        in.links.reset(); // their only use: gone before the boundary faces and the join
    }
    else
    {
        const auto& edgeFaces = primal.edgeFaces();
        assembleInChunks(
            chunkSets,
            [&](int chunk, std::vector<label>& loop, auto& emit)
            {
                auto midpointOrPlaceholder = [&](label e)
                {
                    if (edgeMidpoint[e] != NO_INDEX) return edgeMidpoint[e];
                    needsMidpoint[e] = 1;
                    return -2 - e;
                };
                label& nonManifoldHere = chunkNonManifold[chunk];
                std::vector<signed char> direction;
                std::vector<char> used;
                std::vector<label> ringFaces, ringCells;
                const label first = chunkBegin(nEdges, chunk), last = chunkBegin(nEdges, chunk + 1);
                reserveForEdgeRings(chunkSets[chunk], last - first);
                for (label e = first; e < last; ++e)
                {
                    const label a = edges[e].start, b = edges[e].end;
                    const auto ef = edgeFaces[e];
                    const int m = static_cast<int>(ef.size());
                    direction.resize(m);
                    used.assign(m, 0);
                    for (int i = 0; i < m; ++i)
                    {
                        direction[i] = static_cast<signed char>(edgeDirection(faces[ef[i]], a, b));
                        if (direction[i] == 0)
                            nonManifold("inconsistent face/edge addressing", e, a, b);
                    }
                    // Cell entered when crossing face i in the walking direction, and the cell
                    // left.
                    auto cellAfter = [&](int i) {
                        return direction[i] > 0 ? (ef[i] < nInternal ? neighbour[ef[i]] : NO_INDEX)
                                                : owner[ef[i]];
                    };
                    auto cellBefore = [&](int i) {
                        return direction[i] > 0 ? owner[ef[i]]
                                                : (ef[i] < nInternal ? neighbour[ef[i]] : NO_INDEX);
                    };
                    auto nextFace = [&](int i, label cell)
                    {
                        for (int j = 0; j < m; ++j)
                            if (j != i && !used[j] && cellBefore(j) == cell) return j;
                        return -1;
                    };
                    // Emits the faces of one ring: split into pieces between dual-cell changes
                    // (cuts).
                    auto emitRing = [&](bool cyclic)
                    {
                        const int k = static_cast<int>(ringCells.size());
                        auto keyOf = [&](int i) {
                            return std::pair{dualCell(a, ringCells[i]), dualCell(b, ringCells[i])};
                        };
                        auto facePoint = [&](label f)
                        {
                            return f >= nInternal
                                       ? boundaryFaceBase + f - nInternal
                                       : (faceCentrePoint.empty() ? NO_INDEX : faceCentrePoint[f]);
                        };
                        // cut[i]: the face between ringCells[i-1] and ringCells[i] separates dual
                        // cells.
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
                        if (nCuts == 0)
                        {
                            loop.clear();
                            if (!cyclic) loop.push_back(facePoint(ringFaces[0]));
                            for (int i = 0; i < k; ++i)
                            {
                                if (cyclic || i > 0)
                                    if (const label x = facePoint(ringFaces[i]); x != NO_INDEX)
                                        loop.push_back(x);
                                loop.push_back(ringCells[i]);
                            }
                            if (!cyclic)
                            {
                                loop.push_back(facePoint(ringFaces[k]));
                                if (edgeMidpoint[e] != NO_INDEX) loop.push_back(edgeMidpoint[e]);
                            }
                            if (loop.size() < 3) nonManifold("degenerate dual face", e, a, b);
                            const auto key = keyOf(0);
                            emit(key.first, key.second, NO_INDEX);
                            return;
                        }
                        const label mid = midpointOrPlaceholder(e);
                        auto cutPoint = [&](int i)
                        {
                            const label x = facePoint(ringFaces[i]);
                            PD_ASSERT(x !=
                                      NO_INDEX); // the driver inserts the centres of all cut faces
                            return x;
                        };
                        if (!cyclic)
                        {
                            PD_ASSERT(cls.edgeFlags[e] & splitEdge);
                            // First piece from the entry boundary face to the first cut.
                            loop.assign({facePoint(ringFaces[0])});
                            int i = 0;
                            for (;;)
                            {
                                loop.push_back(ringCells[i]);
                                const auto key = keyOf(i);
                                ++i;
                                if (i == k)
                                {
                                    // The last piece started at a cut, so it already begins with
                                    // mid.
                                    loop.push_back(facePoint(ringFaces[k]));
                                    emit(key.first, key.second, NO_INDEX);
                                    break;
                                }
                                if (keyOf(i) != key)
                                {
                                    // A piece between two cuts (a cell split into more than two
                                    // pieces along the ring) already begins with mid.
                                    loop.push_back(cutPoint(i));
                                    if (loop.front() != mid) loop.push_back(mid);
                                    emit(key.first, key.second, NO_INDEX);
                                    loop.assign({mid, cutPoint(i)});
                                }
                                else if (const label x = facePoint(ringFaces[i]); x != NO_INDEX)
                                    loop.push_back(x);
                            }
                            return;
                        }
                        // Cyclic: pieces from cut to cut, starting at the first.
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
                                emit(key.first, key.second, NO_INDEX);
                                loop.assign({mid, cutPoint(next)});
                            }
                            else if (const label x = facePoint(ringFaces[next]); x != NO_INDEX)
                                loop.push_back(x);
                        }
                    };
                    const bool onBoundary = cls.edgeFlags[e] & boundaryEdge;
                    if (!onBoundary)
                    {
                        ringFaces.clear();
                        ringCells.clear();
                        int i = 0;
                        used[0] = true;
                        for (;;)
                        {
                            const label cell = cellAfter(i);
                            ringFaces.push_back(ef[i]);
                            ringCells.push_back(cell);
                            const int j = nextFace(i, cell);
                            if (j < 0)
                            {
                                // Closed when the next face is the first one.
                                if (cellBefore(0) == cell) break;
                                nonManifold("open cell fan", e, a, b);
                            }
                            used[j] = true;
                            i = j;
                        }
                        if (ringCells.size() < 3) nonManifold("fewer than 3 cells", e, a, b);
                        emitRing(true);
                        continue;
                    }
                    // Boundary edge: one chain per boundary face the walk enters the mesh through.
                    int chains = 0;
                    for (int s = 0; s < m; ++s)
                    {
                        if (ef[s] < nInternal || direction[s] > 0 || used[s]) continue;
                        ringFaces.assign({ef[s]});
                        ringCells.clear();
                        used[s] = true;
                        int i = s;
                        for (;;)
                        {
                            const label cell = cellAfter(i);
                            ringCells.push_back(cell);
                            const int j = nextFace(i, cell);
                            if (j < 0) nonManifold("open cell fan", e, a, b);
                            used[j] = true;
                            i = j;
                            ringFaces.push_back(ef[j]);
                            if (ef[j] >= nInternal) break;
                        }
                        emitRing(false);
                        ++chains;
                    }
                    if (chains == 0) nonManifold("no boundary face starts a fan", e, a, b);
                    if (chains > 1) ++nonManifoldHere;
                }
            });
    }
    ringsScope.reset();
    for (label nm : chunkNonManifold) report.nonManifoldEdges += nm;
    for (label e = 0; e < nEdges; ++e)
        if (needsMidpoint[e]) midpointOf(e);

    // Kites and boundary faces go to their own sets; all are joined at the end, once the
    // primal's addressing is dropped.
    std::optional<ProfileScope> boundaryScope(std::in_place, "kites and boundary faces");
    std::vector<FaceSet> kiteSets(1), boundarySets(nChunks);
    std::vector<label> kiteLoop;
    kiteLoop.reserve(64);
    auto emitKite = [&](label back, label front, label patch)
    { appendFace(kiteSets[0], kiteLoop, back, front, patch); };

    // Faces between the dual cells of one multi-cell point: the kites [p, mid(e1), centre(f),
    // mid(e2)] of the primal faces whose two cells are in different sectors, chained through
    // their shared midpoints into one face per sector pair (a single kite can lean far from
    // the line between the two cell centres; their union follows the cut surface).
    struct Kite
    {
        label back, front, start, centre, end; // loop p -> start -> centre -> end
        bool surface;                          // on an internal surface (not chained with others)
    };
    std::vector<Kite> kites;
    for (label p = 0; p < nPoints && !split.sector.values.empty(); ++p)
    {
        if (split.sector[p].empty()) continue;
        const auto& pointFaces = primal.pointFaces();
        kites.clear();
        for (label f : pointFaces[p])
        {
            if (f >= nInternal) continue;
            label back = dualCell(p, owner[f]), front = dualCell(p, neighbour[f]);
            if (back == front) continue;
            const auto face = faces[f];
            const label k = static_cast<label>(face.size());
            const label i =
                static_cast<label>(std::find(face.begin(), face.end(), p) - face.begin());
            const auto fe = primal.faceEdges()[f];
            PD_ASSERT(!faceCentrePoint.empty() && faceCentrePoint[f] != NO_INDEX);
            label start = midpointOf(fe[i]), end = midpointOf(fe[(i + k - 1) % k]);
            if (back > front) std::swap(back, front), std::swap(start, end);
            const bool surface = in.cutFaces && !in.cutFaces->empty() && (*in.cutFaces)[f];
            kites.push_back({back, front, start, faceCentrePoint[f], end, surface});
        }
        // Kites on an internal surface make faces of their own (the surface's faceZone or
        // baffles), apart from the kites of the faces that continue it beyond a free edge.
        std::sort(kites.begin(), kites.end(),
                  [](const Kite& x, const Kite& y)
                  {
                      return std::tie(x.back, x.front, x.surface, x.start) <
                             std::tie(y.back, y.front, y.surface, y.start);
                  });
        for (std::size_t g = 0; g < kites.size();)
        {
            std::size_t h = g;
            while (h < kites.size() && kites[h].back == kites[g].back &&
                   kites[h].front == kites[g].front && kites[h].surface == kites[g].surface)
                ++h;
            // Chain the group's kites: each starts where another ends, except a chain's first.
            std::vector<bool> done(h - g, false);
            auto isEnd = [&](label point)
            {
                for (std::size_t x = g; x < h; ++x)
                    if (kites[x].end == point) return true;
                return false;
            };
            auto emitChain = [&](std::size_t first)
            {
                kiteLoop.assign({keptPoint[p], kites[first].start});
                std::size_t x = first;
                for (;;)
                {
                    done[x - g] = true;
                    kiteLoop.push_back(kites[x].centre);
                    kiteLoop.push_back(kites[x].end);
                    std::size_t next = h;
                    for (std::size_t y = g; y < h; ++y)
                        if (!done[y - g] && kites[y].start == kites[x].end) next = y;
                    if (next == h) break;
                    x = next;
                }
                if (kiteLoop.back() == kiteLoop[1])
                {
                    // A closed ring around p (an internal point on a surface): p is inside it.
                    kiteLoop.pop_back();
                    kiteLoop.erase(kiteLoop.begin());
                }
                PD_ASSERT(kiteLoop.front() !=
                          NO_INDEX); // an open fan of kites starts at p, a dual point
                emitKite(kites[first].back, kites[first].front, NO_INDEX);
            };
            for (std::size_t x = g; x < h; ++x)
                if (!isEnd(kites[x].start)) emitChain(x);
            for (std::size_t x = g; x < h; ++x)
                if (!done[x - g]) emitChain(x);
            g = h;
        }
    }

    // Boundary dual faces: per boundary point, the boundary faces around it in the right-hand
    // sense about the outward normal, split into wedges at split edges.
    struct Corner
    {
        label face;     // boundary face id
        label nextEdge; // edge from p to the face's next vertex (the wedge side it starts at)
        label prevEdge; // edge from the previous vertex to p (the side it ends at)
    };
    // Only the boundary faces around each point and their edges (the classification made them).
    const labelCompactList& pointBoundaryFaces = cls.pointBoundaryFaces;
    assembleInChunks(
        boundarySets,
        [&](int chunk, std::vector<label>& loop, auto& emit)
        {
            std::vector<Corner> corners;
            std::vector<bool> visited;
            const label first = chunkBegin(nPoints, chunk), last = chunkBegin(nPoints, chunk + 1);
            for (label p = first; p < last; ++p)
            {
                corners.clear();
                for (label f : pointBoundaryFaces[p])
                {
                    const SidesAtPoint sides = boundarySidesAt(cls, primal, f, p);
                    corners.push_back({f, sides.leaving, sides.arriving});
                }
                if (corners.empty()) continue;
                visited.assign(corners.size(), false);
                // A point with a single split edge has one dual face around it; the edge's midpoint
                // is a vertex of it (a fan cannot be cut open along one slit).
                int nSplitHere = 0;
                for (const Corner& c : corners)
                    nSplitHere += (cls.edgeFlags[c.nextEdge] & splitEdge) ? 1 : 0;
                const bool cutsFan = nSplitHere > 1;
                auto following = [&](std::size_t c) -> std::size_t
                {
                    // The corner across c's end side, if that side is not a split edge.
                    const label e = corners[c].prevEdge;
                    if (cutsFan && (cls.edgeFlags[e] & splitEdge)) return corners.size();
                    for (std::size_t d = 0; d < corners.size(); ++d)
                        if (d != c && corners[d].nextEdge == e) return d;
                    return corners.size();
                };
                auto walk = [&](std::size_t start, bool wedge)
                {
                    loop.clear();
                    if (wedge)
                    {
                        if (keptPoint[p] != NO_INDEX) loop.push_back(keptPoint[p]);
                        loop.push_back(edgeMidpoint[corners[start].nextEdge]);
                    }
                    std::size_t c = start;
                    for (;;)
                    {
                        visited[c] = true;
                        loop.push_back(boundaryFaceBase + corners[c].face - nInternal);
                        const std::size_t d = following(c);
                        if (d == corners.size())
                        {
                            if (!wedge)
                                nonManifold("open boundary fan at a point", corners[c].prevEdge, p,
                                            p);
                            loop.push_back(edgeMidpoint[corners[c].prevEdge]);
                            break;
                        }
                        if (!cutsFan && (cls.edgeFlags[corners[c].prevEdge] & splitEdge))
                            loop.push_back(edgeMidpoint[corners[c].prevEdge]);
                        if (d == start || visited[d]) break;
                        c = d;
                    }
                    if (loop.size() < 3)
                        throw InputError("primal mesh", 0,
                                         "degenerate dual boundary face at point " +
                                             std::to_string(p));
                    emit(dualCell(p, owner[corners[start].face]), NO_INDEX,
                         facePatch[corners[start].face - nInternal]);
                };
                for (std::size_t c = 0; c < corners.size(); ++c)
                    if (!visited[c] && cutsFan && (cls.edgeFlags[corners[c].nextEdge] & splitEdge))
                        walk(c, true);
                for (std::size_t c = 0; c < corners.size(); ++c)
                    if (!visited[c]) walk(c, false);
            }
        });

    boundaryScope.reset();
    std::optional<ProfileScope> joinScope(std::in_place, "join face sets");
    std::vector<Patch> patches = emptyPatches(primal.patches);
    // Joining and ordering copy the faces: the primal's addressing goes first so they do not
    // add up (nothing above is used past this point; a repair round rebuilds what it needs).
    std::vector<Edge> edgeList; // the edges, for the origins (the primal's go now)
    if (in.recordOrigins) edgeList = edges;
    primal.releaseDerived();
    // Every set's place in the joined one is known up front: copied in parallel, in order,
    // after the simple rings (already in place).
    std::vector<FaceSet*> parts;
    for (auto* sets : {&chunkSets, &kiteSets, &boundarySets})
        for (FaceSet& c : *sets) parts.push_back(&c);
    FaceSet set = std::move(ringSet);
    std::vector<std::size_t> faceStart(parts.size() + 1, set.backCell.size()),
        valueStart(parts.size() + 1, set.faces.values.size());
    for (std::size_t i = 0; i < parts.size(); ++i)
    {
        faceStart[i + 1] = faceStart[i] + parts[i]->backCell.size();
        valueStart[i + 1] = valueStart[i] + parts[i]->faces.values.size();
    }
    set.faces.offsets.resize(faceStart.back() + 1);
    set.faces.values.resize(valueStart.back());
    set.backCell.resize(faceStart.back());
    set.frontCell.resize(faceStart.back());
    set.patch.resize(faceStart.back());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t i = 0; i < parts.size(); ++i)
    {
        FaceSet& c = *parts[i];
        const std::size_t f0 = faceStart[i], v0 = valueStart[i];
        for (std::size_t k = 1; k < c.faces.offsets.size(); ++k)
            set.faces.offsets[f0 + k] = static_cast<label>(v0) + c.faces.offsets[k];
        // Placeholders -2 - e of the edge rings become the midpoints allocated since.
        for (std::size_t k = 0; k < c.faces.values.size(); ++k)
        {
            const label v = c.faces.values[k];
            set.faces.values[v0 + k] = v < NO_INDEX ? edgeMidpoint[-2 - v] : v;
        }
        std::copy(c.backCell.begin(), c.backCell.end(), set.backCell.begin() + f0);
        std::copy(c.frontCell.begin(), c.frontCell.end(), set.frontCell.begin() + f0);
        std::copy(c.patch.begin(), c.patch.end(), set.patch.begin() + f0);
        c = FaceSet{};
    }
    if (in.recordOrigins)
    {
        std::vector<DualPointOrigin>& origins = report.pointOrigins;
        origins.assign(dualPoints.size(),
                       DualPointOrigin{DualPointKind::cellCentre, NO_INDEX, NO_INDEX});
        for (label c = 0; c < nCells; ++c) origins[c] = {DualPointKind::cellCentre, c, NO_INDEX};
        for (label b = 0; b < nBoundary; ++b)
            origins[boundaryFaceBase + b] = {DualPointKind::faceCentre, nInternal + b, NO_INDEX};
        for (label e = 0; e < nEdges; ++e)
            if (edgeMidpoint[e] != NO_INDEX)
                origins[edgeMidpoint[e]] = {DualPointKind::edgeMidpoint, edgeList[e].start,
                                            edgeList[e].end};
        for (label p = 0; p < nPoints; ++p)
            if (keptPoint[p] != NO_INDEX)
                origins[keptPoint[p]] = {DualPointKind::primalPoint, p, NO_INDEX};
        for (label f = 0; f < static_cast<label>(faceCentrePoint.size()); ++f)
            if (faceCentrePoint[f] != NO_INDEX)
                origins[faceCentrePoint[f]] = {DualPointKind::faceCentre, f, NO_INDEX};
    }
    joinScope.reset();
    PD_PROFILE("order faces");
    return orderFaces(std::move(dualPoints), std::move(set), std::move(patches));
}

// The sectors of a multi-cell point p: its boundary faces grouped between feature edges; the
// sectors touching a re-entrant edge each take the cells around p that lie furthest behind
// their plane (a cut along the bisector of each re-entrant edge), split into face-connected
// groups. Returns the sector of each cell of pointCells[p], or nothing when p cannot be split.
std::vector<label> sectorsOfPoint(const PolyMesh& primal, const Classification& cls, label p)
{
    const label nInternal = primal.nInternalFaces();
    const auto& faces = primal.faces;
    const auto& faceEdges = primal.faceEdges();
    std::vector<label> boundary;
    for (label f : primal.pointFaces()[p])
        if (f >= nInternal) boundary.push_back(f);
    // Union-find of the boundary faces across non-feature edges at p.
    UnionFind sets(boundary.size());
    auto find = [&](int x) { return static_cast<int>(sets.find(x)); };
    auto edgesAtP = [&](label f, label out[2])
    {
        const auto face = faces[f];
        const label k = static_cast<label>(face.size());
        const label i = static_cast<label>(std::find(face.begin(), face.end(), p) - face.begin());
        out[0] = faceEdges[f][i];
        out[1] = faceEdges[f][(i + k - 1) % k];
    };
    for (std::size_t x = 0; x < boundary.size(); ++x)
        for (std::size_t y = x + 1; y < boundary.size(); ++y)
        {
            label ex[2], ey[2];
            edgesAtP(boundary[x], ex);
            edgesAtP(boundary[y], ey);
            for (label e : ex)
                if ((e == ey[0] || e == ey[1]) && !(cls.edgeFlags[e] & featureEdge))
                    sets.unite(int(x), int(y));
        }
    std::vector<Vec3> normal(boundary.size());
    std::vector<bool> concave(boundary.size(), false);
    for (std::size_t x = 0; x < boundary.size(); ++x)
    {
        Vec3 centre, area;
        faceCentreAndArea(faces[boundary[x]], primal.points, centre, area);
        normal[find(int(x))] += area;
        label ex[2];
        edgesAtP(boundary[x], ex);
        if (cls.concaveEdge[ex[0]] || cls.concaveEdge[ex[1]]) concave[find(int(x))] = true;
    }
    std::vector<int> candidates;
    for (std::size_t x = 0; x < boundary.size(); ++x)
        if (find(int(x)) == int(x) && concave[x]) candidates.push_back(int(x));
    if (candidates.size() < 2) return {};

    const auto cells = primal.pointCells()[p];
    const auto& centres = primal.cellCentres();
    const Vec3& x0 = primal.points[p];
    std::vector<int> group(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
        double best = -1e300;
        for (int s : candidates)
        {
            const double behind = -dot(normalised(normal[s]), centres[cells[c]] - x0);
            if (behind > best) best = behind, group[c] = s;
        }
    }
    // Face-connected components of each group.
    std::vector<int> component(cells.size());
    std::iota(component.begin(), component.end(), 0);
    auto root = [&](int x)
    {
        while (component[x] != x) x = component[x] = component[component[x]];
        return x;
    };
    auto indexOf = [&](label c)
    { return int(std::lower_bound(cells.begin(), cells.end(), c) - cells.begin()); };
    for (label f : primal.pointFaces()[p])
    {
        if (f >= nInternal) continue;
        const int x = indexOf(primal.owner[f]), y = indexOf(primal.neighbour[f]);
        if (group[x] == group[y]) component[root(x)] = root(y);
    }
    std::vector<label> sector(cells.size());
    std::vector<label> number(cells.size(), NO_INDEX);
    label nSectors = 0;
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
        const int r = root(int(c));
        if (number[r] == NO_INDEX) number[r] = nSectors++;
        sector[c] = number[r];
    }
    if (nSectors < 2) return {};
    return sector;
}

// The dual cell a dual cell id belongs to.
label pointOfDualCell(const CellSplit& split, label d)
{
    return static_cast<label>(std::upper_bound(split.cellStart.begin(), split.cellStart.end(), d) -
                              split.cellStart.begin()) -
           1;
}

// Makes `split` give the points flagged in multiCell the cells sectorsOf(p) describes (row
// aligned with pointCells[p], sector ids from 0), and flags for insertion the centres of the
// primal faces between two sectors of a point (every such face is cut).
template <class SectorsOf>
void applySectors(const PolyMesh& primal, const std::vector<bool>& multiCell, SectorsOf&& sectorsOf,
                  CellSplit& split, std::vector<bool>& insert)
{
    const label nPoints = primal.nPoints();
    const label nInternal = primal.nInternalFaces();
    CompactListBuilder<label> builder(nPoints);
    split.cellStart.assign(nPoints + 1, 0);
    for (label p = 0; p < nPoints; ++p)
    {
        label n = 1;
        if (multiCell[p])
        {
            const std::vector<label>& row = sectorsOf(p);
            n = 1 + *std::max_element(row.begin(), row.end());
            builder.count(p, static_cast<label>(row.size()));
        }
        else
            builder.count(p, 0);
        split.cellStart[p + 1] = split.cellStart[p] + n;
    }
    builder.startFill();
    for (label p = 0; p < nPoints; ++p)
        if (multiCell[p])
            for (label s : sectorsOf(p)) builder.fill(p, s);
    split.sector = builder.finish();
    const auto& pointFaces = primal.pointFaces();
    for (label p = 0; p < nPoints; ++p)
    {
        if (!multiCell[p]) continue;
        const auto cells = primal.pointCells()[p];
        const auto row = split.sector[p];
        auto sectorOf = [&](label c)
        { return row[std::lower_bound(cells.begin(), cells.end(), c) - cells.begin()]; };
        for (label f : pointFaces[p])
            if (f < nInternal && sectorOf(primal.owner[f]) != sectorOf(primal.neighbour[f]))
                insert[f] = true;
    }
}

} // namespace

namespace
{

// The central points of the primal's cells and boundary faces by the options' rule (the
// interfaces' faces on centroids), with room for the dual points the assembly appends.
void placeCentralPoints(const PolyMesh& primal, const DualOptions& options, DualInputs& in,
                        DualReport& report)
{
    PD_PROFILE("central points");
    // The cell centres become the dual's first points and the assembly appends the rest:
    // room for all of them up front spares it a reallocation of the whole array.
    const auto nKept = std::count_if(in.cls.keepPoint.begin(), in.cls.keepPoint.end(),
                                     [](std::uint8_t k) { return k != 0; });
    in.cellCentres.reserve(static_cast<std::size_t>(primal.nCells() + primal.nBoundaryFaces() +
                                                    in.cls.nSplitEdges + nKept));
    report.liftedCapTets =
        computeCentralPoints(primal, options.centre, in.cellCentres, in.boundaryCentres);
    const label nInternalFaces = primal.nInternalFaces();
    for (label b = 0; b < static_cast<label>(options.centroidBoundaryFaces.size()); ++b)
        if (options.centroidBoundaryFaces[b])
            in.boundaryCentres[b] =
                boundaryFaceCentre(primal, nInternalFaces + b, CentreRule::centroid);
}

// What the repair did, into the report: the cells repaired (sites), the re-entrant splits,
// the internal surfaces' sides and the corner pieces apart, the face centres inserted, and the
// final figures.
void reportRepairs(const PolyMesh& primal, const DualOptions& options, const CellSplit& split,
                   const std::vector<bool>& repaired, const std::vector<bool>& multiCell,
                   const std::vector<bool>& cornerSplit,
                   const std::vector<std::vector<label>>& surfaceSectors,
                   const std::vector<bool>& insert, const CellQuality& quality, DualReport& report)
{
    const label nPoints = primal.nPoints();
    if (options.recordPointOrigins) report.cellStart = split.cellStart;
    report.repairedCells = static_cast<label>(std::count(repaired.begin(), repaired.end(), true));
    for (label p = 0; p < nPoints; ++p)
        if (repaired[p]) report.repairSites.push_back({p, primal.points[p], multiCell[p]});
    // Re-entrant repairs and internal-surface sides are reported apart.
    report.splitCells = report.splitPieces = report.surfacePoints = 0;
    for (label p = 0; p < nPoints; ++p)
    {
        if (!multiCell[p]) continue;
        if (cornerSplit[p])
        {
            ++report.cornerSplitCells;
            report.cornerPieces += split.cellStart[p + 1] - split.cellStart[p];
            continue;
        }
        const bool surface = !surfaceSectors.empty() && !surfaceSectors[p].empty();
        (surface ? report.surfacePoints : report.splitCells) += 1;
        if (!surface) report.splitPieces += split.cellStart[p + 1] - split.cellStart[p];
    }
    report.insertedFaceCentres = static_cast<label>(std::count(insert.begin(), insert.end(), true));
    report.badCellsAfterRepair = quality.nBad;
    report.maxNonOrthogonality = quality.maxNonOrthogonality;
    report.maxSkewness = quality.maxSkewness;
}

} // namespace

PolyMesh buildDualMesh(const PolyMesh& primal, const DualOptions& options, DualReport& report)
{
    const label nPoints = primal.nPoints();
    DualInputs in;
    // The first assembly's rings need the edge links; made first, they come with the edges
    // (one sort of the face sides for both).
    if (options.cutFaces.empty()) in.links = buildEdgeLinks(primal);
    report.primalEdges = static_cast<label>(primal.edges().size());
    {
        PD_PROFILE("classify boundary");
        in.cls = classifyBoundary(
            primal, {options.featureAngle, options.preserveBoundary, nullptr, &options.keepPoints});
    }
    in.recordOrigins = options.recordPointOrigins;
    report.featureEdges = in.cls.nFeatureEdges;
    report.featurePoints = in.cls.nFeaturePoints;
    report.splitEdges = in.cls.nSplitEdges;
    placeCentralPoints(primal, options, in, report);

    in.cutFaces = &options.cutFaces;
    CellSplit split = unsplit(nPoints);
    const label nInternal = primal.nInternalFaces();
    std::vector<bool> insert(nInternal, false);
    std::vector<bool> multiCell(nPoints, false);
    // Points on internal surfaces: their cells split into the surface's sides from the start.
    std::vector<std::vector<label>> surfaceSectors;
    std::vector<std::uint8_t> keepPoints = options.keepPoints;
    // The repair's last resort: the dual cell of p as one piece per primal cell around p, each
    // piece {x in cell c : x nearer p than the cell's other vertices, in barycentric terms}. With
    // centroids for c's centre and its faces' centres, each piece of a tet is the affine image of
    // a cube's corner: convex, planar faces, valid whatever the shape of the cell it replaces.
    std::vector<bool> cornerSplit(nPoints, false);
    std::vector<bool> trueCentroid(primal.nCells(), false);     // cells around corner-split points
    std::vector<Vec3> centroidCentres, centroidBoundaryCentres; // made when first needed
    auto useCentroidsAt = [&](label p, bool& changed)
    {
        if (options.centre != CentreRule::centroid && centroidCentres.empty())
            computeCentralPoints(primal, CentreRule::centroid, centroidCentres,
                                 centroidBoundaryCentres);
        if (centroidCentres.empty()) return; // already centroids
        for (label f : primal.pointFaces()[p])
            if (f >= nInternal)
            {
                Vec3& x = in.boundaryCentres[f - nInternal];
                const Vec3& safe = centroidBoundaryCentres[f - nInternal];
                if (!(x == safe)) x = safe, changed = true;
            }
        for (label c : primal.pointCells()[p])
            if (!trueCentroid[c] && !(in.cellCentres[c] == centroidCentres[c]))
                in.cellCentres[c] = centroidCentres[c], changed = true;
    };
    // Whether the barycentric refinement of p would change the dual: a face centre to insert,
    // or a central point not yet on its centroid.
    auto refinementChanges = [&](label p)
    {
        for (label f : primal.pointFaces()[p])
            if (f < nInternal && !insert[f]) return true;
        if (centroidCentres.empty()) return options.centre != CentreRule::centroid;
        for (label f : primal.pointFaces()[p])
            if (f >= nInternal &&
                !(in.boundaryCentres[f - nInternal] == centroidBoundaryCentres[f - nInternal]))
                return true;
        for (label c : primal.pointCells()[p])
            if (!trueCentroid[c] && !(in.cellCentres[c] == centroidCentres[c])) return true;
        return false;
    };
    auto splitIntoCorners = [&](label p, bool& changed)
    {
        if (primal.pointCells()[p].size() < 2) return false;
        cornerSplit[p] = multiCell[p] = true;
        keepPoints.resize(nPoints, 0);
        keepPoints[p] = 1; // the kites between the pieces meet at p
        useCentroidsAt(p, changed);
        // The cells' true centroids: a cap tet's lifted centre (computeCentralPoints) would
        // leave the pieces' affine frame.
        for (label c : primal.pointCells()[p])
        {
            const auto v = primal.cellPoints()[c];
            const Vec3 centroid =
                v.size() == 4
                    ? tetCentre(primal.points[v[0]], primal.points[v[1]], primal.points[v[2]],
                                primal.points[v[3]], CentreRule::centroid)
                    : primal.cellCentres()[c];
            trueCentroid[c] = true;
            if (!(in.cellCentres[c] == centroid)) in.cellCentres[c] = centroid, changed = true;
        }
        return true;
    };
    auto sectorsFor = [&](label p) -> std::vector<label>
    {
        if (cornerSplit[p])
        {
            std::vector<label> own(primal.pointCells()[p].size());
            std::iota(own.begin(), own.end(), 0);
            return own;
        }
        if (!surfaceSectors.empty() && !surfaceSectors[p].empty()) return surfaceSectors[p];
        return sectorsOfPoint(primal, in.cls, p);
    };
    const bool anyForced =
        std::find(options.forceSplitPoints.begin(), options.forceSplitPoints.end(), 1) !=
        options.forceSplitPoints.end();
    if (!options.cutFaces.empty() || anyForced)
    {
        if (!options.cutFaces.empty())
        {
            std::vector<std::uint8_t> extension, onFreeEdge;
            surfaceSectors = sectorsAlongCuts(primal, options.cutFaces, extension, onFreeEdge,
                                              report.unsplitCutPoints);
            for (label p = 0; p < nPoints; ++p) multiCell[p] = !surfaceSectors[p].empty();
            // Points on a free edge are vertices of their sides' faces; inside the surface they
            // are not.
            keepPoints.resize(nPoints, 0);
            for (label p = 0; p < nPoints; ++p) keepPoints[p] = keepPoints[p] || onFreeEdge[p];
        }
        // The forced points: their pieces from the start, on centroids.
        bool unused = false;
        for (label p = 0; anyForced && p < nPoints; ++p)
            if (options.forceSplitPoints[p]) splitIntoCorners(p, unused);
        applySectors(primal, multiCell, sectorsFor, split, insert);
        in.cls = classifyBoundary(
            primal, {options.featureAngle, options.preserveBoundary, &multiCell, &keepPoints});
    }
    // Made while the primal's edges are still built (the first assembly drops them).
    std::vector<bool> pointHasConcaveEdge(nPoints, false);
    {
        const auto& edges = primal.edges();
        for (label e = 0; e < static_cast<label>(edges.size()); ++e)
            if (in.cls.concaveEdge[e])
                pointHasConcaveEdge[edges[e].start] = pointHasConcaveEdge[edges[e].end] = true;
    }
    // No face centres to insert (the usual first round): an empty list spares assembleDual a
    // per-face table.
    const bool anyInsert = std::find(insert.begin(), insert.end(), true) != insert.end();
    PolyMesh dual =
        assembleDual(primal, in, anyInsert ? insert : std::vector<bool>{}, split, report);
    if (options.recordPointOrigins) report.cellStart = split.cellStart;
    report.surfacePoints = static_cast<label>(std::count(multiCell.begin(), multiCell.end(), true));
    if (!options.repair) return dual;

    // Repair, in rounds, of the dual cells that fail the quality limits:
    //  - at re-entrant feature points, the dual cell is split into sectors (its centre cannot
    //    lie in the kernel of an L-shaped cell when the tets are unevenly spread);
    //  - elsewhere, the barycentric refinement: the centres of the primal faces around the
    //    point become dual points, and hybrid/circumcentre points fall back to centroids.
    std::vector<bool> repaired(nPoints, false), triedSplit(nPoints, false);
    std::vector<bool> refined(nPoints, false);

    // The primal's addressing is not needed to assess the dual: dropped here, it does not add
    // to the peak; a repair rebuilds what it uses.
    primal.releaseDerived();
    CellQuality quality = [&]
    {
        PD_PROFILE("assess cells");
        return assessCells(dual, options.limits);
    }();
    report.badCellsBeforeRepair = quality.nBad;
    std::vector<bool> reportedUnsplit(nPoints, false);
    for (int round = 0; round < options.maxRepairRounds && quality.nBad > 0; ++round)
    {
        const auto& pointFaces = primal.pointFaces();
        // The central points as the last assembly used them (its first nCells points).
        in.cellCentres.assign(dual.points.begin(), dual.points.begin() + primal.nCells());
        bool changed = false, newSplits = false;
        std::vector<bool> badPoint(nPoints, false);
        for (label d = 0; d < static_cast<label>(quality.bad.size()); ++d)
            if (quality.bad[d]) badPoint[pointOfDualCell(split, d)] = true;
        // Judged on the state the last assembly used, before this round's repairs change it:
        // the points whose refinement would add nothing.
        std::vector<bool> refinementIsIdle(nPoints, false);
        for (label p = 0; p < nPoints; ++p)
            if (badPoint[p] && !cornerSplit[p] && !refined[p])
                refinementIsIdle[p] = !refinementChanges(p);
        for (label p = 0; p < nPoints; ++p)
        {
            if (!badPoint[p] || cornerSplit[p]) continue;
            repaired[p] = true;
            const bool maySplit = options.noSplitPoints.empty() || !options.noSplitPoints[p];
            if (pointHasConcaveEdge[p] && !triedSplit[p] && maySplit)
            {
                triedSplit[p] = true;
                multiCell[p] = newSplits = changed = true;
                continue;
            }
            // The barycentric refinement first. From the third round on, a failing cell goes
            // straight to the last resort: the cells that fail so late are the neighbours of
            // earlier repairs, and each split is final (its pieces stay valid whatever is split
            // next to them), so the rounds end. So does a refinement that would change nothing
            // (its faces' centres inserted and its centres on centroids by its neighbours'
            // repairs): the rounds would otherwise stop with p still failing.
            if (!refined[p] && round < 2 && !refinementIsIdle[p])
            {
                refined[p] = changed = true;
                for (label f : pointFaces[p])
                    if (f < nInternal) insert[f] = true;
                useCentroidsAt(p, changed);
                continue;
            }
            // Split into corner pieces, or, where this side alone may not, ask the caller to
            // split it on every side.
            if (maySplit && splitIntoCorners(p, changed))
                newSplits = changed = true;
            else if (!maySplit && !reportedUnsplit[p])
            {
                reportedUnsplit[p] = true;
                report.unsplitBadPoints.push_back(p);
            }
        }
        if (!changed) break;
        if (newSplits)
        {
            // Sectors first (points that cannot be split fall back to refinement next round),
            // then the classification that makes their boundary edges split.
            std::vector<std::vector<label>> sectors(nPoints);
            for (label p = 0; p < nPoints; ++p)
                if (multiCell[p])
                {
                    sectors[p] = sectorsFor(p);
                    if (sectors[p].empty()) multiCell[p] = false;
                }
            applySectors(
                primal, multiCell, [&](label p) { return sectors[p]; }, split, insert);
            in.cls = classifyBoundary(
                primal, {options.featureAngle, options.preserveBoundary, &multiCell, &keepPoints});
        }
        dual = assembleDual(primal, in, insert, split, report);
        quality = assessCells(dual, options.limits);
        ++report.repairRounds;
    }
    reportRepairs(primal, options, split, repaired, multiCell, cornerSplit, surfaceSectors, insert,
                  quality, report);
    return dual;
}

} // namespace pd
