#pragma once
// The stages of the dual's assembly (buildDualMesh.cpp's assembleDual drives them, in this
// order): numberDualPoints, the internal faces around the primal edges (walkSimpleRings or
// walkGeneralRings), kiteFaces, boundaryDualFaces, joinFaceSets and recordPointOrigins. Each
// stage reads and writes the structs below, passed explicitly: no stage sees another's locals.
// Internal to src/dual.
#include "core/Assert.hpp"
#include "core/Chunks.hpp"
#include "core/Error.hpp"
#include "core/Mask.hpp"
#include "core/PackedId.hpp"
#include "core/Profile.hpp"
#include "dual/Classification.hpp"
#include "dual/DualMesh.hpp"
#include "dual/EdgeLinks.hpp"
#include "mesh/orderFaces.hpp"

#include <algorithm>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace pd::assembly
{

// The primal data every assembly round shares.
struct DualInputs
{
    Classification cls;
    bool recordOrigins = false;
    const Mask* cutFaces = nullptr;    // internal surfaces (DualOptions::cutFaces)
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

// One dual cell per primal point.
CellSplit unsplit(label nPoints);

// The dual cell of (primal point p, primal cell c around p): a CellSplit read through the
// primal's point-cell addressing, which is only needed (and only given) when some cell is split.
struct DualCellOf
{
    const CellSplit& split;
    const labelCompactList* pointCells; // primal pointCells, or null when no cell is split

    label operator()(label p, label c) const
    {
        const auto row = split.sector[p];
        if (row.empty()) return split.cellStart[p];
        const auto cells = (*pointCells)[p];
        const auto it = std::lower_bound(cells.begin(), cells.end(), c);
        PD_DEBUG_ASSERT(it != cells.end() && *it == c);
        return split.cellStart[p] + row[it - cells.begin()];
    }
};

// The dual points and where each primal entity's point is: cell centres (nCells), boundary
// face centres (nBoundaryFaces), split-edge midpoints, kept points, inserted face centres, then
// the midpoints of internal edges whose dual face is cut (appended by midpointOf).
struct DualPoints
{
    std::vector<Vec3> points;
    label boundaryFaceBase = 0;         // dual point of boundary face b: boundaryFaceBase + b
    std::vector<label> edgeMidpoint;    // (nEdges) dual point of the edge's midpoint, or NO_INDEX
    std::vector<label> keptPoint;       // (nPoints) dual point of the primal point, or NO_INDEX
    std::vector<label> faceCentrePoint; // (nInternalFaces, or empty) inserted face centres

    // The midpoint of edge e, appended to the points when it has none yet.
    label midpointOf(const PolyMesh& primal, label e)
    {
        if (edgeMidpoint[e] == NO_INDEX)
        {
            const auto& edges = primal.edges();
            edgeMidpoint[e] = static_cast<label>(points.size());
            points.push_back(0.5 * (primal.points[edges[e].start] + primal.points[edges[e].end]));
        }
        return edgeMidpoint[e];
    }
};

// Edges, points (and the face sets they fill) are assembled in a fixed number of chunks, in
// parallel, each into its own face set; the sets are joined in chunk order, so the result does
// not depend on the number of threads.
constexpr int nChunks = 64;

// First item of chunk k of n items.
inline label chunkBegin(label n, int k)
{
    return pd::chunkBegin(n, k, nChunks);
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

// A dual face's vertex that is edge e's midpoint, not numbered yet (cut rings are walked in
// parallel; their midpoints are numbered after the walk, in edge order, then joinFaceSets puts
// them in).
using PendingMidpoint = NegativeCode<struct PendingMidpointTag>;

inline void appendFace(FaceSet& out, const std::vector<label>& loop, label back, label front,
                       label patch)
{
    out.faces.appendRow(loop.begin(), loop.end());
    out.backCell.push_back(back);
    out.frontCell.push_back(front);
    out.patch.push_back(patch);
}

// Throws the error of a primal mesh that is no manifold volume mesh around edge e = (a, b).
[[noreturn]] void nonManifold(const std::string& what, label e, label a, label b);

// Stage 1: the dual points (see DualPoints) from the central points in `in` (the cell centres
// move into the dual's points: in.cellCentres is empty afterwards). insertFaceCentre:
// (nInternalFaces, or empty) internal faces whose centre becomes a dual point.
DualPoints numberDualPoints(const PolyMesh& primal, DualInputs& in, const Mask& insertFaceCentre,
                            DualReport& report);

// Stage 2, when no dual cell is split and no face centre inserted: every edge's ring is one
// dual face between the dual cells of its two points, walked from the edge links alone. The
// faces go straight to their place in one set, in edge order, with room reserved for the
// boundary faces joined after them. nonManifold: (nChunks) boundary edges with several fans.
FaceSet walkSimpleRings(const PolyMesh& primal, const Classification& cls, const EdgeLinks& links,
                        const DualPoints& points, std::vector<label>& nonManifold);

// Stage 2 otherwise: the ring of cells around each edge, walked through the faces, split into
// one dual face per pair of dual cells it separates. sets: (nChunks) the faces of each chunk
// of edges; a cut midpoint not yet numbered is the placeholder PendingMidpoint{e}, flagged in
// needsMidpoint (nEdges). nonManifold: (nChunks) boundary edges with several fans.
void walkGeneralRings(const PolyMesh& primal, const Classification& cls, const DualCellOf& dualCell,
                      const DualPoints& points, std::vector<FaceSet>& sets, Mask& needsMidpoint,
                      std::vector<label>& nonManifold);

// Stage 3: the faces between the dual cells of a multi-cell point (the chained kites of the
// primal faces between its sectors). Appends the midpoints they need to `points`.
FaceSet kiteFaces(const PolyMesh& primal, const DualCellOf& dualCell, DualPoints& points,
                  const Mask* cutFaces);

// Stage 4: the dual boundary faces around each boundary point, split into wedges at split
// edges. facePatch: (nBoundaryFaces) patch of each primal boundary face; sets: (nChunks) the
// faces of each chunk of points.
void boundaryDualFaces(const PolyMesh& primal, const Classification& cls,
                       const DualCellOf& dualCell, const DualPoints& points,
                       const std::vector<label>& facePatch, std::vector<FaceSet>& sets);

// Stage 5: `first` (the simple rings, in place) followed by every set of `parts` in order, the
// placeholders PendingMidpoint{e} replaced by edgeMidpoint[e]. The parts are emptied.
FaceSet joinFaceSets(FaceSet&& first, const std::vector<FaceSet*>& parts,
                     const std::vector<label>& edgeMidpoint);

// Stage 6: report.pointOrigins, where each dual point comes from. edges: the primal's.
void recordPointOrigins(const DualPoints& points, const std::vector<Edge>& edges, label nCells,
                        label nInternalFaces, label nBoundaryFaces, DualReport& report);

} // namespace pd::assembly
