#include "core/Error.hpp"
#include "core/Profile.hpp"
#include "core/UnionFind.hpp"
#include "dual/DualAssembly.hpp"
#include "dual/DualMesh.hpp"
#include "dual/DualQuality.hpp"
#include "dual/EdgeLinks.hpp"
#include "dual/Sectors.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/orderFaces.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <numeric>
#include <string>

namespace pd
{

namespace
{

using assembly::CellSplit;
using assembly::DualInputs;
using assembly::unsplit;

// The patch of each primal boundary face (nBoundaryFaces); throws when one is in no patch.
std::vector<label> patchOfEachBoundaryFace(const PolyMesh& primal)
{
    std::vector<label> facePatch = primal.boundaryFacePatch();
    for (label b = 0; b < primal.nBoundaryFaces(); ++b)
        if (facePatch[b] == NO_INDEX)
            throw TopologyError("boundary face " + std::to_string(primal.nInternalFaces() + b) +
                                " is in no patch");
    return facePatch;
}

// Assembles the dual mesh, stage by stage (DualAssembly.hpp). Internal primal faces flagged in
// `insertFaceCentre` contribute their centre as a dual point between the two cell centres in
// every dual face that crosses them (the barycentric refinement); multi-cell points give one
// dual cell per sector, separated by the kites [p, mid(e1), centre(f), mid(e2)] of the primal
// faces between sectors. The cell centres move into the dual's points (they are its first
// nCells points), so in.cellCentres is empty afterwards.
PolyMesh assembleDual(const PolyMesh& primal, DualInputs& in, const Mask& insertFaceCentre,
                      const CellSplit& split, DualReport& report)
{
    using namespace assembly;
    PD_PROFILE("assemble dual");
    const label nPoints = primal.nPoints();
    // Point-cell addressing only when some dual cell is split (it is costly to build).
    const bool anySplit = split.cellStart.back() != nPoints;
    // No dual cell split and no face centre inserted (the first round on most meshes): every
    // edge's ring is one face between the dual cells of its two points, walked from the edge
    // links alone. Otherwise the general walk, which needs the faces themselves.
    const bool simpleRings = !anySplit && insertFaceCentre.empty();
    std::vector<label> facePatch;
    DualPoints points;
    {
        PD_PROFILE("dual points");
        if (anySplit) primal.pointCells();
        facePatch = patchOfEachBoundaryFace(primal);
        points = numberDualPoints(primal, in, insertFaceCentre, report); // builds the edges
    }
    const auto& edges = primal.edges();
    const label nEdges = static_cast<label>(edges.size());
    const DualCellOf dualCell{split, anySplit ? &primal.pointCells() : nullptr};

    // Internal dual faces, one ring per edge: the simple rings straight into their place in
    // one set (ringSet), the general ones into a set per chunk, with the cut midpoints they
    // need numbered after the walk, in edge order.
    FaceSet ringSet;
    std::vector<FaceSet> chunkSets(nChunks);
    std::vector<label> chunkNonManifold(nChunks, 0);
    Mask needsMidpoint(nEdges, 0);
    {
        PD_PROFILE("edge rings");
        if (simpleRings)
        {
            if (!in.links) in.links = buildEdgeLinks(primal);
            ringSet = walkSimpleRings(primal, in.cls, *in.links, points, chunkNonManifold);
            in.links.reset(); // their only use: gone before the boundary faces and the join
        }
        else
            walkGeneralRings(primal, in.cls, dualCell, points, chunkSets, needsMidpoint,
                             chunkNonManifold);
    }
    for (label nm : chunkNonManifold) report.nonManifoldEdges += nm;
    for (label e = 0; e < nEdges; ++e)
        if (needsMidpoint[e]) points.midpointOf(primal, e);

    // Kites and boundary faces go to their own sets; all are joined at the end, once the
    // primal's addressing is dropped.
    std::vector<FaceSet> kiteSets(1), boundarySets(nChunks);
    {
        PD_PROFILE("kites and boundary faces");
        kiteSets[0] = kiteFaces(primal, dualCell, points, in.cutFaces);
        boundaryDualFaces(primal, in.cls, dualCell, points, facePatch, boundarySets);
    }

    FaceSet set;
    std::vector<Patch> patches = emptyPatches(primal.patches);
    {
        PD_PROFILE("join face sets");
        // Joining and ordering copy the faces: the primal's addressing goes first so they do
        // not add up (nothing above is used past this point; a repair round rebuilds what it
        // needs).
        std::vector<Edge> edgeList; // the edges, for the origins (the primal's go now)
        if (in.recordOrigins) edgeList = edges;
        primal.releaseDerived();
        std::vector<FaceSet*> parts;
        for (auto* sets : {&chunkSets, &kiteSets, &boundarySets})
            for (FaceSet& c : *sets) parts.push_back(&c);
        set = joinFaceSets(std::move(ringSet), parts, points.edgeMidpoint);
        if (in.recordOrigins)
            recordPointOrigins(points, edgeList, primal.nCells(), primal.nInternalFaces(),
                               primal.nBoundaryFaces(), report);
    }
    PD_PROFILE("order faces");
    return orderFaces(std::move(points.points), std::move(set), std::move(patches));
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
    Mask concave(boundary.size(), false);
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
    UnionFind components(cells.size());
    auto indexOf = [&](label c)
    { return int(std::lower_bound(cells.begin(), cells.end(), c) - cells.begin()); };
    for (label f : primal.pointFaces()[p])
    {
        if (f >= nInternal) continue;
        const int x = indexOf(primal.owner[f]), y = indexOf(primal.neighbour[f]);
        if (group[x] == group[y]) components.unite(x, y);
    }
    std::vector<label> sector(cells.size());
    std::vector<label> number(cells.size(), NO_INDEX);
    label nSectors = 0;
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
        const label r = components.find(int(c));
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
void applySectors(const PolyMesh& primal, const Mask& multiCell, SectorsOf&& sectorsOf,
                  CellSplit& split, Mask& insert)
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

// The repair's state across its rounds: what the next assembly uses (inputs, split, face
// centres to insert, kept points) and what each point has been through.
struct RepairState
{
    const PolyMesh& primal;
    const DualOptions& options;
    DualInputs in;
    CellSplit split;
    Mask insert;                                    // (nInternalFaces) face centres to insert
    Mask multiCell;                                 // (nPoints) dual cell split into pieces
    std::vector<std::vector<label>> surfaceSectors; // (nPoints or empty) sides of a surface
    Mask keepPoints;                                // (nPoints or empty) kept as dual points
    // The repair's last resort: the dual cell of p as one piece per primal cell around p, each
    // piece {x in cell c : x nearer p than the cell's other vertices, in barycentric terms}.
    // With centroids for c's centre and its faces' centres, each piece of a tet is the affine
    // image of a cube's corner: convex, planar faces, valid whatever the shape of the cell it
    // replaces.
    Mask cornerSplit;  // (nPoints)
    Mask trueCentroid; // (nCells) cells around corner-split points
    std::vector<Vec3> centroidCentres, centroidBoundaryCentres; // made when first needed
    Mask pointHasConcaveEdge;                                   // (nPoints)
    // (nPoints) repaired at all, split tried, refined, reported as unsplit.
    Mask repaired, triedSplit, refined, reportedUnsplit;

    RepairState(const PolyMesh& mesh, const DualOptions& dualOptions)
        : primal(mesh), options(dualOptions), split(unsplit(mesh.nPoints())),
          insert(mesh.nInternalFaces(), false), multiCell(mesh.nPoints(), false),
          keepPoints(dualOptions.keepPoints), cornerSplit(mesh.nPoints(), false),
          trueCentroid(mesh.nCells(), false), repaired(mesh.nPoints(), false),
          triedSplit(mesh.nPoints(), false), refined(mesh.nPoints(), false),
          reportedUnsplit(mesh.nPoints(), false)
    {
    }

    void useCentroidsAt(label p, bool& changed);
    bool refinementChanges(label p) const;
    bool splitIntoCorners(label p, bool& changed);
    std::vector<label> sectorsFor(label p) const;
    void reclassify();
    void splitFromTheStart(DualReport& report);
    void markConcavePoints();
    void repairPoint(label p, int round, bool refinementIsIdle, bool& changed, bool& newSplits,
                     DualReport& report);
    bool repairRound(const PolyMesh& dual, const CellQuality& quality, int round,
                     DualReport& report);
};

// The central points around p on centroids (hybrid and circumcentre points fall back).
void RepairState::useCentroidsAt(label p, bool& changed)
{
    const label nInternal = primal.nInternalFaces();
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
}

// Whether the barycentric refinement of p would change the dual: a face centre to insert, or a
// central point not yet on its centroid.
bool RepairState::refinementChanges(label p) const
{
    const label nInternal = primal.nInternalFaces();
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
}

// p's dual cell as one piece per primal cell around it (false when it has a single cell).
bool RepairState::splitIntoCorners(label p, bool& changed)
{
    if (primal.pointCells()[p].size() < 2) return false;
    cornerSplit[p] = multiCell[p] = true;
    keepPoints.resize(primal.nPoints(), 0);
    keepPoints[p] = 1; // the kites between the pieces meet at p
    useCentroidsAt(p, changed);
    // The cells' true centroids: a cap tet's lifted centre (computeCentralPoints) would leave
    // the pieces' affine frame.
    for (label c : primal.pointCells()[p])
    {
        const auto v = primal.cellPoints()[c];
        const Vec3 centroid =
            v.size() == 4 ? tetCentre(primal.points[v[0]], primal.points[v[1]], primal.points[v[2]],
                                      primal.points[v[3]], CentreRule::centroid)
                          : primal.cellCentres()[c];
        trueCentroid[c] = true;
        if (!(in.cellCentres[c] == centroid)) in.cellCentres[c] = centroid, changed = true;
    }
    return true;
}

// The sector of each cell of pointCells[p]: its own for a corner split, the surface's sides,
// or the re-entrant sectors (empty when p cannot be split).
std::vector<label> RepairState::sectorsFor(label p) const
{
    if (cornerSplit[p])
    {
        std::vector<label> own(primal.pointCells()[p].size());
        std::iota(own.begin(), own.end(), 0);
        return own;
    }
    if (!surfaceSectors.empty() && !surfaceSectors[p].empty()) return surfaceSectors[p];
    return sectorsOfPoint(primal, in.cls, p);
}

// The classification again, with the multi-cell points' boundary edges split.
void RepairState::reclassify()
{
    in.cls = classifyBoundary(primal, {options.featureAngle, options.preserveBoundary, &multiCell,
                                       &keepPoints, &options.kiteBoundaryFaces});
}

// The splits before any assembly: the points on internal surfaces (their cells split into the
// surface's sides) and the forced points (their corner pieces, on centroids).
void RepairState::splitFromTheStart(DualReport& report)
{
    const label nPoints = primal.nPoints();
    const bool anyForced =
        std::find(options.forceSplitPoints.begin(), options.forceSplitPoints.end(), 1) !=
        options.forceSplitPoints.end();
    if (options.cutFaces.empty() && !anyForced) return;
    if (!options.cutFaces.empty())
    {
        Mask extension, onFreeEdge;
        surfaceSectors = sectorsAlongCuts(primal, options.cutFaces, extension, onFreeEdge,
                                          report.unsplitCutPoints);
        for (label p = 0; p < nPoints; ++p) multiCell[p] = !surfaceSectors[p].empty();
        // Points on a free edge are vertices of their sides' faces; inside the surface they are
        // not.
        keepPoints.resize(nPoints, 0);
        for (label p = 0; p < nPoints; ++p) keepPoints[p] = keepPoints[p] || onFreeEdge[p];
    }
    bool unused = false;
    for (label p = 0; anyForced && p < nPoints; ++p)
        if (options.forceSplitPoints[p])
        {
            // A forced split is this point's repair (decided by the region passes).
            repaired[p] = true;
            splitIntoCorners(p, unused);
        }
    applySectors(
        primal, multiCell, [&](label p) { return sectorsFor(p); }, split, insert);
    reclassify();
}

// Made while the primal's edges are still built (the first assembly drops them).
void RepairState::markConcavePoints()
{
    pointHasConcaveEdge.assign(primal.nPoints(), false);
    const auto& edges = primal.edges();
    for (label e = 0; e < static_cast<label>(edges.size()); ++e)
        if (in.cls.concaveEdge[e])
            pointHasConcaveEdge[edges[e].start] = pointHasConcaveEdge[edges[e].end] = true;
}

// One failing point's repair this round: a sector split at a re-entrant point, else the
// barycentric refinement, else (or from the third round on) the corner pieces.
void RepairState::repairPoint(label p, int round, bool refinementIsIdle, bool& changed,
                              bool& newSplits, DualReport& report)
{
    repaired[p] = true;
    const bool maySplit = options.noSplitPoints.empty() || !options.noSplitPoints[p];
    if (pointHasConcaveEdge[p] && !triedSplit[p] && maySplit)
    {
        triedSplit[p] = true;
        multiCell[p] = newSplits = changed = true;
        return;
    }
    // The barycentric refinement first. From the third round on, a failing cell goes straight
    // to the last resort: the cells that fail so late are the neighbours of earlier repairs, and
    // each split is final (its pieces stay valid whatever is split next to them), so the rounds
    // end. So does a refinement that would change nothing (its faces' centres inserted and its
    // centres on centroids by its neighbours' repairs): the rounds would otherwise stop with p
    // still failing.
    if (!refined[p] && round < 2 && !refinementIsIdle)
    {
        refined[p] = changed = true;
        for (label f : primal.pointFaces()[p])
            if (f < primal.nInternalFaces()) insert[f] = true;
        useCentroidsAt(p, changed);
        return;
    }
    // Split into corner pieces, or, where this side alone may not, ask the caller to split it
    // on every side.
    if (maySplit && splitIntoCorners(p, changed))
        newSplits = changed = true;
    else if (!maySplit && !reportedUnsplit[p])
    {
        reportedUnsplit[p] = true;
        report.unsplitBadPoints.push_back(p);
    }
}

// One repair round on the failing cells of `dual` (the last assembly): false when it would
// change nothing.
bool RepairState::repairRound(const PolyMesh& dual, const CellQuality& quality, int round,
                              DualReport& report)
{
    const label nPoints = primal.nPoints();
    // The central points as the last assembly used them (its first nCells points).
    in.cellCentres.assign(dual.points.begin(), dual.points.begin() + primal.nCells());
    bool changed = false, newSplits = false;
    Mask badPoint(nPoints, false);
    for (label d = 0; d < static_cast<label>(quality.bad.size()); ++d)
        if (quality.bad[d]) badPoint[pointOfDualCell(split, d)] = true;
    // Judged on the state the last assembly used, before this round's repairs change it: the
    // points whose refinement would add nothing.
    Mask refinementIsIdle(nPoints, false);
    for (label p = 0; p < nPoints; ++p)
        if (badPoint[p] && !cornerSplit[p] && !refined[p])
            refinementIsIdle[p] = !refinementChanges(p);
    for (label p = 0; p < nPoints; ++p)
        if (badPoint[p] && !cornerSplit[p])
            repairPoint(p, round, refinementIsIdle[p], changed, newSplits, report);
    if (!changed) return false;
    if (newSplits)
    {
        // Sectors first (points that cannot be split fall back to refinement next round), then
        // the classification that makes their boundary edges split.
        std::vector<std::vector<label>> sectors(nPoints);
        for (label p = 0; p < nPoints; ++p)
            if (multiCell[p])
            {
                sectors[p] = sectorsFor(p);
                if (sectors[p].empty()) multiCell[p] = false;
            }
        applySectors(
            primal, multiCell, [&](label p) { return sectors[p]; }, split, insert);
        reclassify();
    }
    return true;
}

// What the repair did, into the report: the cells repaired (sites), the re-entrant splits,
// the internal surfaces' sides and the corner pieces apart, the face centres inserted, and the
// final figures.
void reportRepairs(const RepairState& state, const CellQuality& quality, DualReport& report)
{
    const PolyMesh& primal = state.primal;
    const CellSplit& split = state.split;
    const label nPoints = primal.nPoints();
    if (state.options.recordPointOrigins) report.cellStart = split.cellStart;
    report.repairedCells =
        static_cast<label>(std::count(state.repaired.begin(), state.repaired.end(), true));
    for (label p = 0; p < nPoints; ++p)
        if (state.repaired[p])
            report.repairSites.push_back({p, primal.points[p], state.multiCell[p] != 0});
    // Re-entrant repairs and internal-surface sides are reported apart.
    report.splitCells = report.splitPieces = report.surfacePoints = 0;
    for (label p = 0; p < nPoints; ++p)
    {
        if (!state.multiCell[p]) continue;
        if (state.cornerSplit[p])
        {
            ++report.cornerSplitCells;
            report.cornerPieces += split.cellStart[p + 1] - split.cellStart[p];
            continue;
        }
        const bool surface = !state.surfaceSectors.empty() && !state.surfaceSectors[p].empty();
        (surface ? report.surfacePoints : report.splitCells) += 1;
        if (!surface) report.splitPieces += split.cellStart[p + 1] - split.cellStart[p];
    }
    report.insertedFaceCentres =
        static_cast<label>(std::count(state.insert.begin(), state.insert.end(), true));
    report.setFigures(quality);
}

// The first assembly's inputs: the edge links (made first, they come with the edges: one sort
// of the face sides for both), the classification and the central points.
void prepareInputs(const PolyMesh& primal, const DualOptions& options, DualInputs& in,
                   DualReport& report)
{
    if (options.cutFaces.empty()) in.links = buildEdgeLinks(primal);
    report.primalEdges = static_cast<label>(primal.edges().size());
    {
        PD_PROFILE("classify boundary");
        in.cls = classifyBoundary(primal, {options.featureAngle, options.preserveBoundary, nullptr,
                                           &options.keepPoints, &options.kiteBoundaryFaces});
    }
    in.recordOrigins = options.recordPointOrigins;
    report.featureEdges = in.cls.nFeatureEdges;
    report.featurePoints = in.cls.nFeaturePoints;
    report.splitEdges = in.cls.nSplitEdges;
    placeCentralPoints(primal, options, in, report);
    // Read by the central points only: dropped before the assembly, whose arrays then reuse its
    // memory (42 MB of the 2.2M-tet cube's peak; each fresh MB is 1.3-1.5 ms of the kernel's on
    // a machine whose host has reclaimed it, bench/MEASUREMENTS.md).
    primal.releaseCellPoints();
    in.cutFaces = &options.cutFaces;
}

} // namespace

// The first assembly, then the repair, in rounds, of the dual cells that fail the quality
// limits:
//  - at re-entrant feature points, the dual cell is split into sectors (its centre cannot lie
//    in the kernel of an L-shaped cell when the tets are unevenly spread);
//  - elsewhere, the barycentric refinement: the centres of the primal faces around the point
//    become dual points, and hybrid/circumcentre points fall back to centroids;
//  - the last resort, the corner pieces (RepairState).
PolyMesh buildDualMesh(const PolyMesh& primal, const DualOptions& options, DualReport& report)
{
    RepairState state(primal, options);
    prepareInputs(primal, options, state.in, report);
    state.splitFromTheStart(report);
    state.markConcavePoints();
    // No face centres to insert (the usual first round): an empty list spares assembleDual a
    // per-face table.
    const bool anyInsert =
        std::find(state.insert.begin(), state.insert.end(), true) != state.insert.end();
    PolyMesh dual =
        assembleDual(primal, state.in, anyInsert ? state.insert : Mask{}, state.split, report);
    if (options.recordPointOrigins) report.cellStart = state.split.cellStart;
    report.surfacePoints =
        static_cast<label>(std::count(state.multiCell.begin(), state.multiCell.end(), true));
    if (!options.repair) return dual;

    // The primal's addressing is not needed to assess the dual: dropped here, it does not add
    // to the peak; a repair round rebuilds what it uses.
    primal.releaseDerived();
    CellQuality quality = [&]
    {
        PD_PROFILE("assess cells");
        return assessCells(dual, options.limits);
    }();
    report.badCellsBeforeRepair = quality.nBad;
    for (int round = 0; round < options.maxRepairRounds && quality.nBad > 0; ++round)
    {
        if (!state.repairRound(dual, quality, round, report)) break;
        dual = assembleDual(primal, state.in, state.insert, state.split, report);
        quality = assessCells(dual, options.limits);
        ++report.repairRounds;
        if (options.stopWhenRepairDiverges && quality.nBad > report.badCellsBeforeRepair)
        {
            report.repairDiverged = true;
            break;
        }
    }
    reportRepairs(state, quality, report);
    return dual;
}

} // namespace pd
