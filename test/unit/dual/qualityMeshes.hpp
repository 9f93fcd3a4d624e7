#pragma once
// Hand-made meshes and figures the quality tests share (relaxFailingCells, orthogonalisePoints).
#include "../meshes.hpp"
#include "check/checks.hpp"
#include "mesh/PolyMesh.hpp"

namespace pd::test
{

// A 2x2x2 hex block (unit cube) with the point at `from` moved to `to`: the faces around it
// turn oblique and the cells around it fail a tight non-orthogonality limit, still valid.
inline PolyMesh blockWithPushedPoint(const Vec3& from, const Vec3& to)
{
    PolyMesh m = test::hexBlock(2);
    for (Vec3& x : m.points)
        if (x == from) x = to;
    m.releaseDerived();
    return m;
}

inline PolyMesh blockWithPushedCentre()
{
    return blockWithPushedPoint({0.5, 0.5, 0.5}, {0.7, 0.65, 0.6});
}

// checkMesh's average non-orthogonality.
inline double averageNonOrthogonality(const PolyMesh& m)
{
    return check::checkNonOrthogonality(m).averageDegrees;
}

// Whether a point of the unit cube's surface is still on every face of the cube it was on.
inline bool onTheSameCubeFaces(const Vec3& before, const Vec3& after)
{
    for (int k = 0; k < 3; ++k)
        if ((before[k] == 0 || before[k] == 1) && !(after[k] == before[k])) return false;
    return true;
}

} // namespace pd::test
