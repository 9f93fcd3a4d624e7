#include "../checks.hpp"
#include "../meshes.hpp"
#include "mesh/subsetRegion.hpp"

#include <gtest/gtest.h>

using namespace pd;

TEST(subsetRegion, halfOfAHexBlockWithItsInterfacePatch)
{
    const PolyMesh block = test::hexBlock(2); // 8 cells, the plane x = 0.5 between the halves
    const RegionSubset sub = subsetRegion(block, test::halvesInX(block), 0, {"left", "right"});
    EXPECT_EQ(sub.mesh.nCells(), 4);
    EXPECT_EQ(sub.cellMap.size(), 4u);
    EXPECT_EQ(sub.mesh.nPoints(), 18); // 3 x 3 x 2 points
    EXPECT_NEAR(sub.mesh.totalVolume(), 0.5, 1e-15);
    // The block's patches all come first (empty ones too), then the interface.
    ASSERT_EQ(sub.mesh.patches.size(), block.patches.size() + 1);
    const Patch& iface = sub.mesh.patches.back();
    EXPECT_EQ(iface.name, "left_to_right");
    EXPECT_EQ(iface.size, 4);
    EXPECT_EQ(sub.interfaceRegion.back(), 1);
    for (label f = iface.start; f < iface.start + iface.size; ++f)
    {
        EXPECT_NEAR(sub.mesh.faceCentres()[f].x, 0.5, 1e-15);
        EXPECT_GT(sub.mesh.faceAreas()[f].x, 0); // outward from the region
    }
    for (std::size_t p = 0; p < sub.pointMap.size(); ++p)
        EXPECT_EQ(mag(sub.mesh.points[p] - block.points[sub.pointMap[p]]), 0.0);
    test::expectOpenFoamOrder(sub.mesh);
    test::expectClosedAndOriented(sub.mesh);
}
