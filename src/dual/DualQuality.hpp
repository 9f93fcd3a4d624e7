#pragma once
// Per-cell validity of a (dual) mesh by the figures checkMesh counts and CFD solvers need:
// positive cell volumes and face pyramids, non-orthogonality and skewness below limits.
// Used by the dual builder to find the cells to repair; formulas as checkMesh's (OpenFOAM's
// primitiveMeshTools and polyMeshTools, as src/check has them).
#include "mesh/PolyMesh.hpp"

#include <cstdint>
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
    std::vector<bool> bad; // (nCells) violates a limit or has a non-positive volume/pyramid
    label nBad = 0;
    label nNegativePyramids = 0; // faces
    label nNonOrthogonal = 0;    // faces above the limit
    label nSkew = 0;             // faces above the limit
    double maxNonOrthogonality = 0;
    double maxSkewness = 0;
};

// Assesses every cell of `mesh` (geometry from its cached OpenFOAM-formula centres/areas).
CellQuality assessCells(const PolyMesh& mesh, const QualityLimits& limits);

struct RelaxReport
{
    label movedPoints = 0;
    int sweeps = 0;
};

// The repair's final stage, for the cells that still fail the limits: each free point of such
// a cell (fixedPoint: (nPoints) mask of points that stay) moves by compass search to lower the
// worst face of the cells around it (non-orthogonality, with failing pyramids and skewness
// worse than any angle), point by point in id order (deterministic), for at most maxSweeps
// sweeps over the failing cells. Only interior points move, so the boundary and the volume
// stay exact.
RelaxReport relaxFailingCells(PolyMesh& mesh, const std::vector<std::uint8_t>& fixedPoint,
                              const QualityLimits& limits, int maxSweeps = 8);

// (nPoints) the points of boundary faces and of faceZone faces (interfaces and internal
// surfaces): what relaxFailingCells must not move.
std::vector<std::uint8_t> pointsOnBoundaryAndZones(const PolyMesh& mesh);

} // namespace pd
