#pragma once
// Per-cell validity of a (dual) mesh by the figures checkMesh counts and CFD solvers need:
// positive cell volumes and face pyramids, non-orthogonality and skewness below limits.
// Used by the dual builder to find the cells to repair; formulas as checkMesh's (OpenFOAM's
// primitiveMeshTools and polyMeshTools, as src/check has them).
#include "mesh/PolyMesh.hpp"

#include "core/Mask.hpp"
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace pd
{

struct QualityLimits
{
    double maxNonOrthogonality = 70; // degrees (checkMesh warns above 70, fails above 90)
    double maxSkewness = 4;          // checkMesh fails above 4
};

struct CellQuality
{
    Mask bad; // (nCells) violates a limit or has a non-positive volume/pyramid
    label nBad = 0;
    label nNegativePyramids = 0; // faces
    label nNonOrthogonal = 0;    // faces above the limit
    label nSkew = 0;             // faces above the limit
    double maxNonOrthogonality = 0;
    double maxSkewness = 0;
};

// Assesses every cell of `mesh` (geometry from its cached OpenFOAM-formula centres/areas).
CellQuality assessCells(const PolyMesh& mesh, const QualityLimits& limits);

// The limits one face fails, as assessCells judges it.
struct FaceFailures
{
    bool pyramid = false, nonOrthogonal = false, skew = false;
    bool any() const { return pyramid || nonOrthogonal || skew; }
};
// A mesh's cached geometry, its getters called once (they build the caches: not from threads,
// and not per face on a hot path).
struct CachedGeometry
{
    const std::vector<Vec3>& faceCentres;
    const std::vector<Vec3>& faceAreas;
    const std::vector<Vec3>& cellCentres;
    const std::vector<double>& cellVolumes;
    explicit CachedGeometry(const PolyMesh& mesh)
        : faceCentres(mesh.faceCentres()), faceAreas(mesh.faceAreas()),
          cellCentres(mesh.cellCentres()), cellVolumes(mesh.cellVolumes())
    {
    }
};
// Face f of `mesh` (its geometry `g`) against `limits` (`cosLimit`: the cosine of its angle),
// its figures taken into the running worst `minCos` and `maxSkew`. A face's cosine and
// skewness are worked out only where they may change those or fail a limit, so the worst comes
// out the same in any order of the faces (assessCells' threads, assessAfterMoves' changed
// faces).
FaceFailures assessFace(const PolyMesh& mesh, const CachedGeometry& g, label f,
                        const QualityLimits& limits, double cosLimit, double& minCos,
                        double& maxSkew);

struct RelaxReport
{
    label movedPoints = 0;        // of which
    label movedSurfacePoints = 0; // on the boundary or a faceZone, within its surface
    int sweeps = 0;
    std::vector<label> moved; // (movedPoints, ascending) the points, from relaxFailingCells
};

// How a point may move and leave the boundary and the faceZones' surfaces (interfaces,
// internal surfaces) exactly as they are: anywhere (inside the volume), within the one plane
// of the surface faces around it (axis: its normal), along the line where two such planes
// meet (axis: the line's direction; a feature edge, an interface's rim on the wall), or not at
// all (corners, warped or folded faces, matched patches' points, rims of internal surfaces).
struct PointFreedom
{
    enum Kind : std::uint8_t
    {
        free,
        inPlane,
        alongLine,
        fixed
    } kind = free;
    Vec3 axis;
};

// (nPoints) each point's freedom, stored as a kind per point and an axis only for the points
// whose kind has one (ascending): the quality stage's freedoms of the 2.2M-tet cube's 2.3M
// dual points take 2.3 MB, where a PointFreedom each took 73 MB of fresh pages (a tenth of the
// stage's time at -qualityTarget 35).
class PointFreedoms
{
  public:
    PointFreedoms() = default;
    explicit PointFreedoms(label nPoints) : kind_(nPoints, PointFreedom::free) {}
    label size() const { return static_cast<label>(kind_.size()); }
    PointFreedom::Kind kind(label p) const { return kind_[p]; }
    PointFreedom operator[](label p) const;
    // Points with an axis are set in ascending order (as pointFreedoms does).
    void set(label p, const PointFreedom& freedom);
    void fix(label p) { kind_[p] = PointFreedom::fixed; }

  private:
    std::vector<PointFreedom::Kind> kind_;
    std::vector<label> axisPoint_; // ascending
    std::vector<Vec3> axis_;       // (axisPoint_)
};

// Each point's freedom in `mesh`.
PointFreedoms pointFreedoms(const PolyMesh& mesh);

// What the quality stage keeps of its first look at every face (relaxFailingCells), so that the
// assessment after its moves (assessAfterMoves) need not go over every face again: the faces
// whose figures may still be the mesh's worst afterwards, with those figures, and the faces
// the moves changed. Figures bit for bit assessCells'.
struct FaceWatch
{
    QualityLimits limits;     // the repair's, which allPassed is judged by
    double cosineBelow = 1;   // internal faces whose non-orthogonality cosine is below it
    double skewnessAbove = 0; // faces whose skewness bound (check::skewnessBound) is above it
    std::vector<std::pair<label, double>> cosines; // (face, cosine)
    std::vector<std::pair<double, label>> bounds;  // (skewness bound, face)
    // No face had a pyramid not positive or a non-orthogonality above the limit, no cell a
    // volume not positive (the skewness of the faces kept is judged afterwards).
    bool allPassed = true;
    std::vector<label> changedFaces; // the faces of the cells round the points moved, ascending

    FaceWatch(const QualityLimits& repairLimits, double angleFrom, double skewnessFrom);
    // A part for one thread: the same thresholds, nothing seen yet.
    FaceWatch part() const;
    // Face f's figures, as assessCells has them: its cosine (1 on the boundary, or where the
    // caller knows it above cosineBelow) and skewness bound (0 where known below skewnessAbove).
    void note(label f, bool pyramidsPositive, double cosine, double skewnessBound);
    // A cell's volume.
    void noteCell(double volume);
    // Another part's notes, in any order.
    void merge(const FaceWatch& part);
};

// assessCells' figures for `mesh` after the points round `watch.changedFaces` moved, from the
// watch taken before (the mesh then as it was but for those faces, the geometry cached up to
// date): the changed faces assessed again and the others' figures from the watch. Nothing
// where that cannot tell the figures: the worst face is no longer one of those watched, or a
// face or cell failed before.
std::optional<CellQuality> assessAfterMoves(const PolyMesh& mesh, const FaceWatch& watch);

// Free for a point inside the volume, fixed for a point of a boundary or faceZone face:
// pointFreedoms without the surfaces' analysis.
PointFreedoms interiorPointFreedoms(const PolyMesh& mesh);

// (nFaces) 1 for boundary and faceZone faces: the surfaces pointFreedoms keeps.
Mask surfaceFaces(const PolyMesh& mesh);

// The repair's final stage, for the cells that still fail the limits: each point of such a
// cell that may move (freedom: (nPoints), from pointFreedoms) moves by compass search, within
// its freedom and never folding a surface face, to lower the faces of the cells around it
// (non-orthogonality, with failing pyramids and skewness worse than any angle), point by point
// in id order (deterministic), for at most maxSweeps sweeps over the failing cells. The
// boundary, the faceZones' surfaces and so the volume stay exact.
// With keepFacesSound, a move is also refused where it makes a face fail checkMesh
// -allGeometry's face-tet test (a triangle of the face's decomposition round its centre, with
// a cell centre, not positive) where it passed, or lowers a face's flatness (its area over the
// sum of those triangles' areas: 1 flat, near 0 folded) below the lower of 0.8 and its own
// flatness before: the quality stage, which must not trade a degree for a folded face.
// Each step of a point's search tries the compass's directions and takes the best move
// (CompassStep::best), or the first that lowers the score, trying the last one taken first
// (firstBetter: fewer trials, a sixth less time on sliced_9_s3, 37 % less on NETGEN's
// box-with-cylinder layers; but on seed 19's swept_8_s0 it left 2 cells inverted where the
// best mends them all: the caller runs the best where the first leaves cells failing).
enum class CompassStep : std::uint8_t
{
    best,
    firstBetter
};
// A cell's lengths through 13 directions (cellLengthDirections: the axes, and the face and
// body diagonals of a cube), as their inverses: through direction u, the area the cell shows
// along u (half the sum of |u . S| over its faces, for a convex cell) over its volume. A flow
// at speed U along u crosses a cell in length / U: its Courant number is U dt / length.
inline constexpr int cellLengthDirections = 13;
using CellInverseLengths = std::array<double, cellLengthDirections>;
CellInverseLengths cellInverseLengths(std::span<const label> cellFaces,
                                      const std::vector<Vec3>& faceAreas, double volume);

// The bound on how much the quality stage may shorten a cell (DualOptions::qualityShrink): a
// cell's lengths as the stage first finds them, recorded as its search reaches the cell, and
// a move allowed only where it shortens no cell through any direction by more than `shrink`
// (a fraction) of that. So the stage raises no cell's Courant number at a given flow by more
// than 1 / (1 - shrink): unbounded, it took the cylinder tutorial's time step down by a
// quarter at -qualityTarget 40, the cells at the slab's faces beside the cylinder shortened
// along the flow (bench/QUALITY_SOLVERS.md). Storage: a label a cell, 13 doubles a cell
// reached.
class CellShrinkGuard
{
  public:
    CellShrinkGuard(label nCells, double shrink);
    bool knows(label c) const { return rowOfCell_[c] != NO_INDEX; }
    // Cell c's lengths before any move of the stage changed it (once a cell).
    void record(label c, const CellInverseLengths& before);
    // Whether cell c (recorded) with its lengths `now` is within the bound.
    bool allows(label c, const CellInverseLengths& now) const;

  private:
    double maxGrowth_;             // of an inverse length: 1 / (1 - shrink)
    std::vector<label> rowOfCell_; // (nCells) NO_INDEX: not recorded
    std::vector<CellInverseLengths> before_;
};

// With `watch`, its first look at the faces is kept there (FaceWatch), and the faces its moves
// changed. With `shrinkGuard`, no move shortens a cell beyond its bound.
RelaxReport relaxFailingCells(PolyMesh& mesh, const PointFreedoms& freedom,
                              const QualityLimits& limits, int maxSweeps = 8,
                              bool keepFacesSound = false,
                              CompassStep compassStep = CompassStep::best,
                              FaceWatch* watch = nullptr, CellShrinkGuard* shrinkGuard = nullptr);

// The points `moved` (nPoints) counted into the report, those on a surface apart.
void countMoved(const Mask& moved, const PointFreedoms& freedom, RelaxReport& report);
// Whether the mesh's cached geometry is what its points give now, bit for bit (the paranoid
// check of the point movers, which hand their geometry back).
bool geometryMatchesPoints(const PolyMesh& mesh);

// A face's tets from its centre (triangle by triangle of its loop, `centre` as apex): whether
// each is positive toward the owner's centre (`towardOwner`: face centre minus owner centre)
// and, for an internal face, the neighbour's (`towardNeighbour`: neighbour centre minus face
// centre); and its flatness, checkMesh's (|area| over the sum of the triangles' areas: 1 flat,
// near 0 folded). A caller that needs the flatness only below `flatnessEnough` gets 1 where the
// triangles' squares bound it above that, without their roots (most faces).
struct FaceSoundness
{
    double flatness = 0;
    bool tetsPositive = true;
};
FaceSoundness faceSoundness(std::span<const label> face, const std::vector<Vec3>& points,
                            const Vec3& centre, const Vec3& area, const Vec3& towardOwner,
                            const Vec3* towardNeighbour,
                            double flatnessEnough = std::numeric_limits<double>::infinity());

// The quality stage's orthogonalisation, for the average non-orthogonality where the target
// stage (relaxFailingCells) lowers the worst. Each of at most `sweeps` steps moves every point
// that may move (`freedom`, (nPoints)) at once, within its freedom, to the least-squares
// meeting point of the planes through its internal faces' centres, each normal to the line
// between the face's cells' centres (capped at 0.3 of its shortest edge): were the centres to
// stay, every face through it would be orthogonal. Then, face by face, where a face got worse
// than allowed (non-orthogonality above the larger of half the limit and its own plus 3 deg,
// the 3 deg only up to 10 below the limit and the mesh's worst before; skewness above the
// larger of half the limit and its own; a pyramid or face tet no longer positive; flatness
// below the lower of 0.8 and its own; a convex corner turned concave or a concave one further
// back) the moves of its points (or of its cells' points) are halved, three times, then taken
// back, until no face is. Each point's move reads only the geometry before the step: the
// output is the same on any thread count.
RelaxReport orthogonalisePoints(PolyMesh& mesh, const PointFreedoms& freedom,
                                const QualityLimits& limits, int sweeps);

} // namespace pd
