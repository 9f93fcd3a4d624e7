#include "../meshes.hpp"
#include "decompose/decomposeMesh.hpp"
#include "decompose/partitionCells.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{

std::vector<label> partSizes(const std::vector<label>& part, label nParts)
{
    std::vector<label> sizes(nParts, 0);
    for (label p : part) ++sizes[p];
    return sizes;
}

} // namespace

TEST(partitionCells, mortonCutsTheBlockIntoEqualConnectedRuns)
{
    const PolyMesh block = test::hexBlock(4); // 64 cells
    const std::vector<label> part = partitionCells(block, 8, PartitionMethod::morton);
    EXPECT_EQ(partSizes(part, 8), std::vector<label>(8, 8));
    // On a 4 x 4 x 4 block the Z-order's runs of 8 are the 2 x 2 x 2 octants: 3 planes of 16.
    EXPECT_EQ(MeshDecomposition(block, part, 8).processorFaces(), 3 * 16);
}

TEST(partitionCells, metisBalancesAndCutsFewFaces)
{
    const PolyMesh block = test::hexBlock(4);
    const std::vector<label> part = partitionCells(block, 2, PartitionMethod::graph);
    for (label size : partSizes(part, 2)) EXPECT_NEAR(size, 32, 1);
    // The best cut of a 4 x 4 x 4 block into halves is a plane of 16 faces.
    EXPECT_LE(MeshDecomposition(block, part, 2).processorFaces(), 20);
    EXPECT_EQ(part, partitionCells(block, 2, PartitionMethod::graph)); // deterministic
}

TEST(partitionCells, onePartAndBadCounts)
{
    const PolyMesh block = test::hexBlock(2);
    EXPECT_EQ(partitionCells(block, 1, PartitionMethod::graph), std::vector<label>(8, 0));
    EXPECT_THROW(partitionCells(block, 0, PartitionMethod::morton), std::invalid_argument);
}
