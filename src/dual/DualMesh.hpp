#pragma once
// The polyhedral dual of a face-addressed mesh (thesis chapter 3): one cell per primal point,
// one internal face per primal edge, boundary faces per primal boundary point and patch region.
// "thesis N.N": a section of G. Balafas, Polyhedral Mesh Generation for CFD-Analysis of Complex
// Structures (Master's thesis, 2014; ../shared/reference/).
#include "core/Mask.hpp"
#include "dual/Classification.hpp"
#include "dual/DualQuality.hpp"
#include "geometry/Simplex.hpp"
#include "mesh/PolyMesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pd
{

struct DualOptions
{
    double featureAngle = 30;
    CentreRule centre =
        CentreRule::hybrid; // best checkMesh figures on the corpus (bench/CENTRE_RULES.md)
    bool preserveBoundary = true;
    bool repair = true; // repair cells that fail `limits` (barycentric refinement)
    bool relax = true; // ... then moving the points of cells that still fail (buildPartitionedDual)
    QualityLimits limits;
    // The quality stage (buildPartitionedDual): the points of cells with a face above this
    // non-orthogonality (degrees) moved to lower it; off at 0 or at the limit and above. 40:
    // 342 of test/cad's 360 meshes at or below it, 6 with a worst face above polyDualMesh's
    // (108 at 60), for 1.6x the corpus's time and 1.05-1.12x the cubes' (bench/QUALITY.md,
    // "Session 20"). 35 leaves 2 above polyDualMesh but costs the 2.2M-tet cube 0.3 s more.
    double qualityTarget = 40;
    // ... shortening no cell through any direction by more than this fraction of its length
    // (CellShrinkGuard; below 60 only), so that no cell's Courant number rises by more than
    // 1 / (1 - it) at a given flow: at 0.05 the cylinder tutorial takes 4 % more time steps
    // than at a target of 60, where unbounded 40 took 28 % more. 1: no bound.
    double qualityShrink = 0.05;
    int qualitySweeps = 4; // its bound: sweeps over the faces above the target
    // Sweeps of the quality stage's orthogonalisation (orthogonalisePoints), before the target's:
    // every point that may move, toward orthogonal faces, for a lower average non-orthogonality.
    // 0: off (the default: one sweep costs about as much as the rest of the dual, see
    // bench/QUALITY.md).
    int orthogonalSweeps = 0;
    // Most meshes need 1-2 rounds. The rounds end by themselves: from the third on, every failing
    // cell that is not a corner piece becomes corner pieces, which stay, and a round that
    // changes nothing ends them. So this is a bound for safety, not the stop: at 10, seed 19's
    // swept_8_s3 (whose front of corner splits grows for 12 rounds, then stops at 20 failing
    // cells that relaxation mends) was cut off with 2 cells that relaxation could not mend.
    int maxRepairRounds = 40;
    // Stop the repair's rounds as soon as one leaves more failing cells than the dual as it
    // came (DualReport::repairDiverged), and the region passes with them: the caller then
    // tries relaxation alone before the whole repair (buildPartitionedDual).
    bool stopWhenRepairDiverges = false;
    // For duals built piecewise (regions, see buildRegionDual): primal points always kept as
    // dual points, and points whose dual cell is never split (empty = none). Both keep the
    // dual faces on a region interface the same from either side.
    Mask keepPoints;
    Mask noSplitPoints;
    // (nPoints or empty) points whose dual cell is built as one piece per primal cell around
    // the point from the start (the repair's last resort, see buildDualMesh): the regions of a
    // piecewise dual agree on it for their interface points.
    Mask forceSplitPoints;
    // (nBoundaryFaces or empty) boundary faces whose central point is the face's centroid
    // whatever the rule: a region interface's faces, so that both sides, and the repair on
    // either side, place their dual points alike.
    Mask centroidBoundaryFaces;
    bool recordPointOrigins = false; // fill DualReport::pointOrigins and cellStart
    // (primal nFaces or empty) internal faces the dual must not cross: internal surfaces.
    // The dual cells of the points on them are split into the two sides (multi-cell points),
    // the sides separated by the kites of the cut faces (see sectorsAlongCuts).
    Mask cutFaces;
    // (nBoundaryFaces or empty) boundary faces facing cells kept as they are (-keep): every side
    // of them splits, so with their points in keepPoints the dual faces on them are their kites,
    // the pieces the kept side splits its faces into.
    Mask kiteBoundaryFaces;
};

// Where a dual point comes from. cellCentre: a = primal cell; faceCentre: a = primal face
// (boundary faces, and internal ones inserted by repair); edgeMidpoint: a < b the edge's
// primal points; primalPoint: a = the primal point.
enum class DualPointKind : std::uint8_t
{
    cellCentre,
    faceCentre,
    edgeMidpoint,
    primalPoint
};
struct DualPointOrigin
{
    DualPointKind kind;
    label a;
    label b;
};

struct DualReport
{
    label featureEdges = 0;
    label featurePoints = 0;
    label splitEdges = 0;    // boundary edges that contribute a midpoint
    label keptPoints = 0;    // primal points that are dual points
    label liftedCapTets = 0; // flat tets on the wall whose central point was lifted off it
    label nonManifoldEdges = 0;
    label primalEdges = 0; // edges of the primal mesh (for the summary)
    // Repair (cells are dual cells = primal points):
    label badCellsBeforeRepair = 0;
    label badCellsAfterRepair = 0;
    label repairedCells = 0;       // primal points whose dual cell was repaired
    label splitCells = 0;          // of which split into several cells (re-entrant points)
    label splitPieces = 0;         // dual cells those became
    label insertedFaceCentres = 0; // primal face centres made dual points
    int repairRounds = 0;
    bool relaxationAlone = false; // the dual as it comes, its failing cells' points relaxed
    bool repairDiverged = false;  // stopped at a round with more failing cells than at first
    struct RepairSite
    {
        label point; // primal point whose dual cell was repaired
        Vec3 location;
        bool split; // split into sectors (else refined)
    };
    std::vector<RepairSite> repairSites;
    double maxNonOrthogonality = 0; // after repair, degrees
    double maxSkewness = 0;
    // The figures above (cells failing after repair, worst non-orthogonality and skewness)
    // from an assessment of the mesh as it now is.
    void setFigures(const CellQuality& quality)
    {
        badCellsAfterRepair = quality.nBad;
        maxNonOrthogonality = quality.maxNonOrthogonality;
        maxSkewness = quality.maxSkewness;
    }
    double maxNonOrthogonalityBeforeQuality = 0; // ... before the quality stage
    double maxSkewnessBeforeQuality = 0;
    label qualityMovedPoints = 0;             // points the quality stage moved
    label qualityMovedSurfacePoints = 0;      // of which on the boundary or an interface, within it
    double maxNonOrthogonalityInsideOnly = 0; // where the points inside alone left it
    bool qualityTargetMissed = false;         // the stage ran and left a face above its target
    label orthogonalisedPoints = 0;           // points its orthogonalisation moved
    double averageNonOrthogonalityBeforeQuality = 0; // with orthogonalSweeps only
    double averageNonOrthogonality = 0;              // likewise, after the quality stage
    std::vector<DualPointOrigin> pointOrigins;       // (dual nPoints) when recordPointOrigins
    std::vector<label> cellStart;   // (primal nPoints + 1) first dual cell of each point, likewise
    label unsplitCutPoints = 0;     // points on cut faces whose cell could not be split
    label surfacePoints = 0;        // points on cut faces whose cell was split into sides
    label cornerSplitCells = 0;     // points whose cell became one piece per primal cell
    label cornerPieces = 0;         // the pieces those became
    label relaxedPoints = 0;        // points moved by the final stage (relaxFailingCells),
    label relaxedSurfacePoints = 0; // of which on the boundary or a faceZone, within it
    // Cells kept as they are (-keep), by primal shape.
    label keptPrisms = 0, keptHexes = 0, keptPyramids = 0;
    label keptOtherCells = 0;   // kept whatever their shape (KeepShapes::cells)
    label keptAroundPoints = 0; // the points whose primal cells those are
    // Points that still failed after refinement but are noSplitPoints: the caller may force
    // their split on every side (DualOptions::forceSplitPoints).
    std::vector<label> unsplitBadPoints;
};

// Dual points of a primal cell and a primal boundary face by `rule` (tets and triangles; other
// shapes use OpenFOAM's centroid). cellCentres: (nCells); boundaryFaceCentres: (nBoundaryFaces).
// A cap tet (two boundary faces meeting at a shallow angle: a flat tet lying on a curved wall)
// has its central point lifted off the wall (liftCapTets). Returns the number of cap tets.
// The central point of face f (a boundary face) by `rule`: triangles by the rule, other faces
// OpenFOAM's centroid.
Vec3 boundaryFaceCentre(const PolyMesh& primal, label f, CentreRule rule);

label computeCentralPoints(const PolyMesh& primal, CentreRule rule, std::vector<Vec3>& cellCentres,
                           std::vector<Vec3>& boundaryFaceCentres);

// The dual mesh: cell i is the dual of primal point i (unless repair split a cell: then the
// cells of point i follow those of point i-1); patches carried over by name and type.
// Dual points: the central points of the primal cells (nCells), then of the primal boundary
// faces in face order (nBoundaryFaces), then edge midpoints, kept primal points, and the points
// repair adds.
PolyMesh buildDualMesh(const PolyMesh& primal, const DualOptions& options, DualReport& report);

// Throws InputError(fileName) unless every face has 3+ distinct valid vertices and every cell
// closes up (each of its edges used by exactly two of its faces): what the dual relies on.
// Meshes converted from element lists satisfy it by construction; a polyMesh read from disk
// is checked with this first.
void checkPrimalTopology(const PolyMesh& primal, const std::string& fileName);

} // namespace pd
