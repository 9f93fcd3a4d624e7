#include "../meshes.hpp"
#include "dual/Sectors.hpp"
#include "mesh/PolyMesh.hpp"

#include "core/Mask.hpp"
#include <cmath>
#include <gtest/gtest.h>

using namespace pd;

// sectorsAlongCuts on a dividing plate: the x = 0.5 faces of a 2 x 2 x 2 hex block cut it in
// two, so each of the plate's 9 points has two sides, its cells with x < 0.5 and those beyond.
TEST(sectorsAlongCuts, dividingPlateSplitsItsPointsIntoTwoSides)
{
    const PolyMesh block = test::hexBlock(2);
    Mask cut(block.nFaces(), 0);
    for (label f = 0; f < block.nInternalFaces(); ++f)
        if (std::abs(block.faceCentres()[f].x - 0.5) < 1e-12) cut[f] = 1;
    Mask extension, onFreeEdge;
    label unsplit = 0;
    const std::vector<std::vector<label>> sides =
        sectorsAlongCuts(block, cut, extension, onFreeEdge, unsplit);
    EXPECT_EQ(unsplit, 0);
    int onPlate = 0;
    for (label p = 0; p < block.nPoints(); ++p)
    {
        const bool plate = std::abs(block.points[p].x - 0.5) < 1e-12;
        EXPECT_EQ(sides[p].empty(), !plate) << "point " << p;
        EXPECT_FALSE(onFreeEdge[p]) << "point " << p;
        if (!plate) continue;
        ++onPlate;
        const auto cells = block.pointCells()[p];
        ASSERT_EQ(sides[p].size(), cells.size());
        for (std::size_t i = 0; i < cells.size(); ++i)
            for (std::size_t j = 0; j < cells.size(); ++j)
            {
                const bool sameSide = (block.cellCentres()[cells[i]].x < 0.5) ==
                                      (block.cellCentres()[cells[j]].x < 0.5);
                EXPECT_EQ(sides[p][i] == sides[p][j], sameSide) << "point " << p;
            }
    }
    EXPECT_EQ(onPlate, 9);
}
