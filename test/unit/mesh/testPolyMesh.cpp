#include "../checks.hpp"
#include "../meshes.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/PolyMesh.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace pd;

TEST(PolyMesh, oneTetAddressingAndGeometry)
{
    const PolyMesh m = test::oneTet();
    EXPECT_EQ(m.nPoints(), 4);
    EXPECT_EQ(m.nCells(), 1);
    EXPECT_EQ(m.nFaces(), 4);
    EXPECT_EQ(m.nInternalFaces(), 0);
    EXPECT_EQ(m.edges().size(), 6u);
    for (label p = 0; p < 4; ++p)
    {
        EXPECT_EQ(m.pointCells().rowSize(p), 1);
        EXPECT_EQ(m.pointFaces().rowSize(p), 3);
        EXPECT_EQ(m.pointEdges().rowSize(p), 3);
    }
    for (label e = 0; e < 6; ++e) EXPECT_EQ(m.edgeFaces().rowSize(e), 2);
    EXPECT_EQ(m.cellFaces().rowSize(0), 4);
    EXPECT_EQ(m.cellPoints().rowSize(0), 4);
    EXPECT_NEAR(m.totalVolume(), 1.0 / 6.0, 1e-15);
    const Vec3 c = m.cellCentres()[0];
    EXPECT_NEAR(c.x, 0.25, 1e-15);
    EXPECT_NEAR(c.y, 0.25, 1e-15);
    EXPECT_NEAR(c.z, 0.25, 1e-15);
    // Three faces on coordinate planes, the slanted one untagged: defaultFaces.
    ASSERT_EQ(m.patches.size(), 4u);
    EXPECT_EQ(m.patches.back().name, "defaultFaces");
    EXPECT_EQ(m.patches.back().size, 1);
    test::expectOpenFoamOrder(m);
    test::expectClosedAndOriented(m);
}

TEST(PolyMesh, twoTetsShareOneOrientedFace)
{
    const PolyMesh m = test::twoTets();
    EXPECT_EQ(m.nCells(), 2);
    EXPECT_EQ(m.nInternalFaces(), 1);
    EXPECT_EQ(m.owner[0], 0);
    EXPECT_EQ(m.neighbour[0], 1);
    EXPECT_EQ(m.nFaces(), 7);
    EXPECT_EQ(m.edges().size(), 9u);
    EXPECT_NEAR(m.totalVolume(), 1.0 / 6.0 + 1.0 / 3.0, 1e-15);
    test::expectOpenFoamOrder(m);
    test::expectClosedAndOriented(m);
}

TEST(PolyMesh, hexBlockAddressing)
{
    const PolyMesh m = test::hexBlock(2);
    EXPECT_EQ(m.nCells(), 8);
    EXPECT_EQ(m.nPoints(), 27);
    EXPECT_EQ(m.nInternalFaces(), 12);
    EXPECT_EQ(m.nBoundaryFaces(), 24);
    EXPECT_EQ(m.edges().size(), 54u);
    EXPECT_EQ(m.patches.size(), 6u);
    for (const Patch& p : m.patches) EXPECT_EQ(p.size, 4) << p.name;
    // The centre point is in all 8 cells, a corner in one.
    EXPECT_EQ(m.pointCells().rowSize(13), 8);
    EXPECT_EQ(m.pointCells().rowSize(0), 1);
    for (label c = 0; c < 8; ++c) EXPECT_EQ(m.cellFaces().rowSize(c), 6);
    EXPECT_NEAR(m.totalVolume(), 1.0, 1e-14);
    for (double v : m.cellVolumes()) EXPECT_NEAR(v, 0.125, 1e-15);
    // Edges come sorted and every face side maps to its edge.
    const auto& edges = m.edges();
    for (std::size_t e = 1; e < edges.size(); ++e) EXPECT_LT(edges[e - 1], edges[e]);
    for (label f = 0; f < m.nFaces(); ++f)
    {
        const auto face = m.faces[f];
        const auto fe = m.faceEdges()[f];
        for (std::size_t i = 0; i < face.size(); ++i)
        {
            const Edge& e = edges[fe[i]];
            const label a = face[i], b = face[(i + 1) % face.size()];
            EXPECT_EQ(e, (Edge{std::min(a, b), std::max(a, b)}));
        }
    }
    test::expectOpenFoamOrder(m);
    test::expectClosedAndOriented(m);
}

TEST(PolyMesh, countEdgesAgreesWithEdges)
{
    for (int n : {1, 2, 3})
    {
        const PolyMesh m = test::hexBlock(n);
        EXPECT_EQ(countEdges(m.faces, m.nPoints()), static_cast<label>(m.edges().size()));
    }
    const PolyMesh t = test::cubeOfSixTets();
    EXPECT_EQ(countEdges(t.faces, t.nPoints()), static_cast<label>(t.edges().size()));
}

TEST(PolyMesh, patchOfFace)
{
    const PolyMesh m = test::hexBlock(2);
    EXPECT_EQ(m.patchOfFace(0), NO_INDEX);
    for (label pi = 0; pi < static_cast<label>(m.patches.size()); ++pi)
        for (label f = m.patches[pi].start; f < m.patches[pi].start + m.patches[pi].size; ++f)
            EXPECT_EQ(m.patchOfFace(f), pi);
}

// A caller that moves points keeps the geometry it took up to date and hands it back: the
// getters return it as it was given, and the topology's caches stay built.
TEST(PolyMesh, restoreGeometryKeepsTopologyCaches)
{
    PolyMesh m = test::hexBlock(2);
    const labelCompactList* pointFacesBefore = &m.pointFaces();
    PolyMesh::Geometry g = m.takeGeometry();
    const auto middle = std::find(m.points.begin(), m.points.end(), Vec3{0.5, 0.5, 0.5});
    ASSERT_NE(middle, m.points.end());
    *middle += Vec3{0.1, -0.05, 0.02};
    const PolyMesh moved = m.copyWithoutCaches();
    EXPECT_EQ(moved.patches, m.patches);
    g.faceCentres = moved.faceCentres();
    g.faceAreas = moved.faceAreas();
    g.cellCentres = moved.cellCentres();
    g.cellVolumes = moved.cellVolumes();
    m.restoreGeometry(std::move(g));
    EXPECT_EQ(&m.pointFaces(), pointFacesBefore);
    EXPECT_EQ(m.faceCentres(), moved.faceCentres());
    EXPECT_EQ(m.cellVolumes(), moved.cellVolumes());
    EXPECT_NE(m.cellCentres()[0], test::hexBlock(2).cellCentres()[0]);
    EXPECT_NEAR(m.totalVolume(), 1.0, 1e-14);
}
