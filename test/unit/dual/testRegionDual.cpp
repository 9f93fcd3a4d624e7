#include "../checks.hpp"
#include "../meshes.hpp"
#include "dual/PartitionedDual.hpp"
#include "dual/RegionDual.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace pd;

TEST(buildRegionDual, twoHalvesOfAHexBlock)
{
    const PolyMesh block = test::hexBlock(2);
    DualReport report;
    const RegionDual rd =
        buildRegionDual(block, test::halvesInX(block), {"left", "right"}, {}, report, true);
    const PolyMesh& dual = rd.merged;
    // 27 points, the 9 on x = 0.5 with one dual cell per side.
    EXPECT_EQ(dual.nCells(), 36);
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    ASSERT_EQ(dual.cellZones.size(), 2u);
    ASSERT_EQ(dual.faceZones.size(), 1u);
    EXPECT_EQ(dual.faceZones[0].name, "left_to_right");
    double area = 0;
    for (std::size_t i = 0; i < dual.faceZones[0].labels.size(); ++i)
    {
        const label f = dual.faceZones[0].labels[i];
        EXPECT_NEAR(dual.faceCentres()[f].x, 0.5, 1e-15);
        // flipMap false where the normal runs left -> right (+x).
        EXPECT_EQ(dual.faceZones[0].flipMap[i], dual.faceAreas()[f].x < 0);
        area += mag(dual.faceAreas()[f]);
    }
    EXPECT_NEAR(area, 1.0, 1e-14);
    for (int side = 0; side < 2; ++side)
    {
        double volume = 0;
        for (label c : dual.cellZones[side].labels)
        {
            volume += dual.cellVolumes()[c];
            const double x = dual.cellCentres()[c].x;
            EXPECT_TRUE(side == 0 ? x < 0.5 : x > 0.5) << "cell " << c;
        }
        EXPECT_NEAR(volume, 0.5, 1e-14);
    }
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
    // The split meshes: an interface patch pair each, mappedWall naming its partner.
    ASSERT_EQ(rd.regions.size(), 2u);
    const Patch& leftIface = rd.regions[0].patches.back();
    EXPECT_EQ(leftIface.name, "left_to_right");
    EXPECT_EQ(leftIface.type, "mappedWall");
    EXPECT_EQ(rd.regions[1].patches.back().name, "right_to_left");
    EXPECT_EQ(leftIface.size, rd.regions[1].patches.back().size);
}

// A point on the interface split into corner pieces on both sides: the interface faces still
// pair up (one per primal face corner), and the pieces fill their cells' volume.
TEST(buildRegionDual, cornerPiecesOnAnInterfacePoint)
{
    const PolyMesh block = test::hexBlock(2);
    label centre = NO_INDEX;
    for (label p = 0; p < block.nPoints(); ++p)
        if (mag(block.points[p] - Vec3{0.5, 0.5, 0.5}) < 1e-14) centre = p;
    ASSERT_NE(centre, NO_INDEX);
    DualOptions options;
    options.forceSplitPoints.assign(block.nPoints(), 0);
    options.forceSplitPoints[centre] = 1;
    DualReport report;
    const RegionDual rd =
        buildRegionDual(block, test::halvesInX(block), {"left", "right"}, options, report, false);
    const PolyMesh& dual = rd.merged;
    EXPECT_EQ(dual.nCells(), 36 - 2 + 8);
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
    double area = 0;
    for (label f : dual.faceZones.at(0).labels) area += mag(dual.faceAreas()[f]);
    EXPECT_NEAR(area, 1.0, 1e-14);
    EXPECT_EQ(report.badCellsAfterRepair, 0);
}

TEST(buildPartitionedDual, plateWithFreeEdgesInsideAHexBlock)
{
    // A 2 x 2 plate of internal faces at x = 0.5 in a 4 x 4 x 4 block, its edges free inside.
    PolyMesh block = test::hexBlock(4);
    Zone plate{"plate", {}, {}};
    for (label f = 0; f < block.nInternalFaces(); ++f)
    {
        const Vec3 c = block.faceCentres()[f];
        if (std::abs(c.x - 0.5) < 1e-12 && c.y > 0.25 && c.y < 0.75 && c.z > 0.25 && c.z < 0.75)
            plate.labels.push_back(f), plate.flipMap.push_back(false);
    }
    ASSERT_EQ(plate.labels.size(), 4u);
    block.faceZones.push_back(plate);
    DualReport report;
    PartitionOptions partition;
    partition.baffles = true;
    const PartitionedDual result = buildPartitionedDual(block, {}, report, partition);
    const PolyMesh& dual = result.mesh;
    EXPECT_TRUE(result.notes.empty());
    EXPECT_EQ(report.surfacePoints, 9); // the plate's 3 x 3 points, each split in two
    EXPECT_EQ(dual.nCells(), 125 + 9);
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    const auto master = std::find_if(dual.patches.begin(), dual.patches.end(),
                                     [](const Patch& p) { return p.name == "plate_master"; });
    const auto slave = std::find_if(dual.patches.begin(), dual.patches.end(),
                                    [](const Patch& p) { return p.name == "plate_slave"; });
    ASSERT_NE(master, dual.patches.end());
    ASSERT_NE(slave, dual.patches.end());
    for (const auto* p : {&*master, &*slave})
    {
        double area = 0;
        for (label f = p->start; f < p->start + p->size; ++f)
        {
            EXPECT_NEAR(dual.faceCentres()[f].x, 0.5, 1e-15);
            area += mag(dual.faceAreas()[f]);
        }
        EXPECT_NEAR(area, 0.25, 1e-14); // the plate, 0.5 x 0.5
    }
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
}
