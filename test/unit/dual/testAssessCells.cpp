#include "../meshes.hpp"
#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

using namespace pd;

// assessCells on hand-made meshes: a good block passes, and a hex whose top is pushed through
// its bottom fails for its pyramids.
TEST(assessCells, goodBlockPassesAndAnInvertedCellFails)
{
    const PolyMesh block = test::hexBlock(2);
    const CellQuality good = assessCells(block, {});
    EXPECT_EQ(good.nBad, 0);
    EXPECT_EQ(good.nNegativePyramids, 0);
    EXPECT_NEAR(good.maxNonOrthogonality, 0, 1e-9);

    PolyMesh bent = test::hexBlock(2);
    // The block's centre point pushed beyond the far corner: the cell of [0.5, 1]^3 turns
    // inside out.
    for (Vec3& x : bent.points)
        if (x.x == 0.5 && x.y == 0.5 && x.z == 0.5) x = Vec3{1.4, 1.4, 1.4};
    bent.releaseDerived();
    const CellQuality bad = assessCells(bent, {});
    EXPECT_GT(bad.nBad, 0);
    EXPECT_GT(bad.nNegativePyramids, 0);
    for (label c = 0; c < bent.nCells(); ++c)
        if (bent.cellCentres()[c].x > 0.75 && bent.cellCentres()[c].y > 0.75)
        {
            EXPECT_TRUE(bad.bad[c]) << "cell " << c;
        }
}
