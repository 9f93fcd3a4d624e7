#include "../checks.hpp"
#include "../meshes.hpp"
#include "decompose/decomposeMesh.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{

// A 2 x 2 x 2 hex block with a cellZone (the cells with y < 0.5) and a faceZone (the internal
// faces on the plane x = 0.5, flipped where their owner has y > 0.5).
PolyMesh blockWithZones()
{
    PolyMesh block = test::hexBlock(2);
    Zone cells{"low", {}, {}}, faces{"middle", {}, {}};
    for (label c = 0; c < block.nCells(); ++c)
        if (block.cellCentres()[c].y < 0.5) cells.labels.push_back(c);
    for (label f = 0; f < block.nInternalFaces(); ++f)
        if (std::abs(block.faceCentres()[f].x - 0.5) < 1e-12)
        {
            faces.labels.push_back(f);
            faces.flipMap.push_back(block.cellCentres()[block.owner[f]].y > 0.5);
        }
    block.cellZones.push_back(cells);
    block.faceZones.push_back(faces);
    return block;
}

} // namespace

TEST(decomposeMesh, twoHalvesOfAHexBlockMatchAcrossTheirProcessorPatch)
{
    const PolyMesh block = blockWithZones();
    const MeshDecomposition decomposition(block, test::halvesInX(block), 2);
    EXPECT_EQ(decomposition.processorFaces(), 4);
    EXPECT_EQ(decomposition.processorCells(), (std::vector<label>{4, 4}));
    const ProcessorMesh left = decomposition.processor(0), right = decomposition.processor(1);
    for (const ProcessorMesh* side : {&left, &right})
    {
        const PolyMesh& m = side->mesh;
        EXPECT_EQ(m.nCells(), 4);
        EXPECT_EQ(m.nPoints(), 18);
        EXPECT_NEAR(m.totalVolume(), 0.5, 1e-15);
        test::expectOpenFoamOrder(m);
        test::expectClosedAndOriented(m);
        // The whole mesh's patches (same order), then the one processor patch.
        ASSERT_EQ(m.patches.size(), block.patches.size() + 1);
        for (std::size_t i = 0; i < block.patches.size(); ++i)
        {
            EXPECT_EQ(m.patches[i].name, block.patches[i].name);
            EXPECT_EQ(side->boundaryProcAddressing[i], static_cast<label>(i));
        }
        EXPECT_EQ(side->boundaryProcAddressing.back(), NO_INDEX);
        EXPECT_EQ(m.patches.back().type, "processor");
        EXPECT_EQ(m.patches.back().size, 4);
        // Points and faces are those of the whole mesh, by the addressing.
        for (label p = 0; p < m.nPoints(); ++p)
            EXPECT_EQ(m.points[p], block.points[side->pointProcAddressing[p]]);
        for (label f = 0; f < m.nFaces(); ++f)
        {
            const label whole = std::abs(side->faceProcAddressing[f]) - 1;
            EXPECT_NEAR(mag(m.faceCentres()[f] - block.faceCentres()[whole]), 0, 1e-15);
            const double sign = side->faceProcAddressing[f] > 0 ? 1 : -1;
            EXPECT_NEAR(mag(m.faceAreas()[f] - sign * block.faceAreas()[whole]), 0, 1e-15);
            EXPECT_EQ(m.faces[f][0],
                      std::lower_bound(side->pointProcAddressing.begin(),
                                       side->pointProcAddressing.end(), block.faces[whole][0]) -
                          side->pointProcAddressing.begin());
        }
        for (label c = 0; c < m.nCells(); ++c)
            EXPECT_NEAR(mag(m.cellCentres()[c] - block.cellCentres()[side->cellProcAddressing[c]]),
                        0, 1e-15);
        ASSERT_EQ(m.cellZones.size(), 1u);
        EXPECT_EQ(m.cellZones[0].labels.size(), 2u);
        ASSERT_EQ(m.faceZones.size(), 1u);
        EXPECT_EQ(m.faceZones[0].labels.size(), 4u); // the processor faces, on both sides
    }
    EXPECT_EQ(left.mesh.patches.back().name, "procBoundary0to1");
    EXPECT_EQ(right.mesh.patches.back().name, "procBoundary1to0");
    EXPECT_EQ(left.mesh.patches.back().entries,
              (std::vector<std::pair<std::string, std::string>>{{"matchTolerance", "0.0001"},
                                                                {"transform", "unknown"},
                                                                {"myProcNo", "0"},
                                                                {"neighbProcNo", "1"}}));
    // Face by face: the same whole-mesh face, the owner's side as it is, the other reversed.
    const Patch& a = left.mesh.patches.back();
    const Patch& b = right.mesh.patches.back();
    for (label i = 0; i < 4; ++i)
    {
        const label fa = left.faceProcAddressing[a.start + i];
        const label fb = right.faceProcAddressing[b.start + i];
        EXPECT_EQ(fa, -fb);
        EXPECT_NEAR(mag(left.mesh.faceAreas()[a.start + i] + right.mesh.faceAreas()[b.start + i]),
                    0, 1e-15);
        // The zone's flip turns with the face: the zone's orientation is the same in space.
        const label whole = std::abs(fa) - 1;
        for (const ProcessorMesh* side : {&left, &right})
        {
            const Zone& zone = side->mesh.faceZones[0];
            const Patch& patch = side->mesh.patches.back();
            const label local = patch.start + i;
            const auto it = std::find(zone.labels.begin(), zone.labels.end(), local);
            ASSERT_NE(it, zone.labels.end());
            const bool flip = zone.flipMap[it - zone.labels.begin()];
            const bool reversed = side->faceProcAddressing[local] < 0;
            EXPECT_EQ(flip != reversed, block.cellCentres()[block.owner[whole]].y > 0.5);
        }
    }
}

TEST(decomposeMesh, refusesAPartitionOfTheWrongSize)
{
    const PolyMesh block = test::hexBlock(2);
    EXPECT_THROW(MeshDecomposition(block, std::vector<label>(3, 0), 2), std::invalid_argument);
    EXPECT_THROW(MeshDecomposition(block, std::vector<label>(8, 2), 2), std::invalid_argument);
}
