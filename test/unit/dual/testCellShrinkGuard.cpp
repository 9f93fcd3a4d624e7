#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"
#include "qualityMeshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pd;
using namespace pd::test;

namespace
{

CellInverseLengths inverseLengthsOf(const PolyMesh& m, label c)
{
    return cellInverseLengths(m.cellFaces()[c], m.faceAreas(), m.cellVolumes()[c]);
}

// The least ratio, over the cells and the directions, of a cell's length after to before.
double leastLengthRatio(const std::vector<CellInverseLengths>& before, const PolyMesh& after)
{
    double least = 1e300;
    for (label c = 0; c < after.nCells(); ++c)
    {
        const CellInverseLengths now = inverseLengthsOf(after, c);
        for (int k = 0; k < cellLengthDirections; ++k)
            least = std::min(least, before[c][k] / now[k]);
    }
    return least;
}

std::vector<CellInverseLengths> inverseLengthsOfAll(const PolyMesh& m)
{
    std::vector<CellInverseLengths> all;
    for (label c = 0; c < m.nCells(); ++c) all.push_back(inverseLengthsOf(m, c));
    return all;
}

} // namespace

// A unit cube is 1 long through its axes, 1/sqrt(2) through its faces' diagonals (the area it
// shows along one: sqrt(2)), 1/sqrt(3) through its body's (sqrt(3)).
TEST(cellInverseLengths, ofAUnitCube)
{
    const PolyMesh m = hexBlock(1);
    CellInverseLengths inverse = inverseLengthsOf(m, 0);
    std::sort(inverse.begin(), inverse.end());
    for (int k = 0; k < cellLengthDirections; ++k)
    {
        const double expected = k < 3 ? 1 : k < 9 ? std::sqrt(2.0) : std::sqrt(3.0);
        EXPECT_NEAR(inverse[k], expected, 1e-12) << "direction " << k;
    }
}

// A cube squeezed along x to 0.96 of its length passes a bound of 5 %, at 0.9 it does not;
// stretched, it passes any.
TEST(CellShrinkGuard, allowsOnlyUpToItsFraction)
{
    PolyMesh m = hexBlock(1);
    CellShrinkGuard guard(m.nCells(), 0.05);
    EXPECT_FALSE(guard.knows(0));
    guard.record(0, inverseLengthsOf(m, 0));
    EXPECT_TRUE(guard.knows(0));
    const std::vector<Vec3> unit = m.points;
    for (double scale : {0.96, 0.9, 1.5})
    {
        m.points = unit;
        for (Vec3& x : m.points) x.x *= scale;
        m.releaseDerived();
        EXPECT_EQ(guard.allows(0, inverseLengthsOf(m, 0)), scale != 0.9) << "scale " << scale;
    }
}

// The block's centre pushed off: moved back unbounded, it shortens the cells the push had
// lengthened by about a tenth; with a bound of 5 % it still moves and mends part of the
// faces, and no cell is shorter through any direction than 0.95 of its length.
TEST(relaxFailingCells, shortensNoCellBeyondTheGuard)
{
    const QualityLimits tight{10, 4};
    const PolyMesh pushed = blockWithPushedCentre();
    PointFreedoms freedom = pointFreedoms(pushed);
    for (label p = 0; p < freedom.size(); ++p)
        if (freedom.kind(p) != PointFreedom::free) freedom.fix(p);
    const std::vector<CellInverseLengths> before = inverseLengthsOfAll(pushed);
    const double worstBefore = assessCells(pushed, tight).maxNonOrthogonality;

    PolyMesh unbounded = blockWithPushedCentre();
    relaxFailingCells(unbounded, freedom, tight, 8, true, CompassStep::firstBetter);
    EXPECT_LT(leastLengthRatio(before, unbounded), 0.92);

    PolyMesh bounded = blockWithPushedCentre();
    CellShrinkGuard guard(bounded.nCells(), 0.05);
    const RelaxReport report = relaxFailingCells(bounded, freedom, tight, 8, true,
                                                 CompassStep::firstBetter, nullptr, &guard);
    EXPECT_EQ(report.movedPoints, 1);
    EXPECT_GE(leastLengthRatio(before, bounded), 0.95 * (1 - 1e-12));
    const double worstBounded = assessCells(bounded, tight).maxNonOrthogonality;
    EXPECT_LT(worstBounded, worstBefore - 1);
    EXPECT_GT(worstBounded, assessCells(unbounded, tight).maxNonOrthogonality);
    EXPECT_NEAR(bounded.totalVolume(), 1, 1e-12);
}
