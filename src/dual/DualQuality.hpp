#pragma once
// Per-cell validity of a (dual) mesh by the figures checkMesh counts and CFD solvers need:
// positive cell volumes and face pyramids, non-orthogonality and skewness below limits.
// Used by the dual builder to find the cells to repair; formulas as checkMesh's (see
// formats/openfoam-polymesh.md).
#include "mesh/PolyMesh.hpp"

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

} // namespace pd
