#include "../meshes.hpp"
#include "mesh/singleLayerAxis.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{

std::vector<Vec3> scaledInZ(std::vector<Vec3> points, double factor)
{
    for (Vec3& p : points) p.z *= factor;
    return points;
}

} // namespace

TEST(singleLayerAxis, findsTheSlabOfAThinCubeOfTets)
{
    // The unit cube's 6 tets flattened to a tenth in z: every point on z = 0 or z = 0.1.
    EXPECT_EQ(singleLayerAxis(scaledInZ(test::cubeOfSixTets().points, 0.1)), 2);
}

TEST(singleLayerAxis, noneWherePointsLieBetweenThePlanes)
{
    // 2 x 2 x 2 hexes flattened: the middle layer of points at z = 0.05.
    EXPECT_FALSE(singleLayerAxis(scaledInZ(test::hexBlock(2).points, 0.1)).has_value());
}

TEST(singleLayerAxis, noneForABlockOfOneCell)
{
    // Every point of one cube is on two planes in each direction, but it is no slab.
    EXPECT_FALSE(singleLayerAxis(test::cubeOfSixTets().points).has_value());
    EXPECT_FALSE(singleLayerAxis(test::oneTet().points).has_value());
    EXPECT_FALSE(singleLayerAxis({}).has_value());
}
