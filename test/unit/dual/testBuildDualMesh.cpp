#include "../checks.hpp"
#include "../meshes.hpp"
#include "core/Error.hpp"
#include "dual/DualMesh.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <string>

using namespace pd;

namespace
{

bool hasPoint(const PolyMesh& m, const Vec3& x)
{
    return std::any_of(m.points.begin(), m.points.end(),
                       [&](const Vec3& p) { return mag(p - x) < 1e-14; });
}

} // namespace

TEST(buildDualMesh, dualOfHexBlockIsAllHexahedra)
{
    const PolyMesh primal = test::hexBlock(3);
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, {}, report);
    EXPECT_EQ(dual.nCells(), primal.nPoints());
    EXPECT_EQ(dual.nInternalFaces(), static_cast<label>(primal.edges().size()));
    for (label c = 0; c < dual.nCells(); ++c)
    {
        ASSERT_EQ(dual.cellFaces().rowSize(c), 6) << "cell " << c;
        for (label f : dual.cellFaces()[c]) EXPECT_EQ(dual.faces.rowSize(f), 4) << "cell " << c;
    }
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-13);
    EXPECT_EQ(report.featurePoints, 8);
    EXPECT_EQ(report.featureEdges, 12 * 3);
    EXPECT_EQ(dual.patches.size(), 6u);
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
}

TEST(buildDualMesh, cubeOfSixTetsKeepsCornersAndVolume)
{
    const PolyMesh primal = test::cubeOfSixTets();
    for (CentreRule rule : {CentreRule::centroid, CentreRule::circumcentre, CentreRule::hybrid})
    {
        DualOptions options;
        options.centre = rule;
        DualReport report;
        const PolyMesh dual = buildDualMesh(primal, options, report);
        EXPECT_EQ(dual.nCells(), 8);
        EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
        for (const Vec3& corner : primal.points) EXPECT_TRUE(hasPoint(dual, corner));
        // Each feature-edge midpoint is a dual point.
        for (const Edge& e : primal.edges())
        {
            const Vec3 a = primal.points[e.start], b = primal.points[e.end];
            const int differing = (a.x != b.x) + (a.y != b.y) + (a.z != b.z);
            if (differing == 1)
            {
                EXPECT_TRUE(hasPoint(dual, 0.5 * (a + b)));
            }
        }
        test::expectOpenFoamOrder(dual);
        // All six Kuhn tets share one circumcentre (the cube centre), so pure circumcentres
        // give zero-area dual faces: the degenerate case that motivates the hybrid rule.
        if (rule != CentreRule::circumcentre) test::expectClosedAndOriented(dual);
    }
}

TEST(buildDualMesh, dualBoundaryFacesStayOnOnePatch)
{
    const PolyMesh primal = test::hexBlock(2);
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, {}, report);
    const char axisOf[6] = {0, 0, 1, 1, 2, 2};
    for (const Patch& p : dual.patches)
    {
        const int axis = axisOf[(p.name[0] - 'x') * 2 + (p.name[1] - '0')];
        const double value = p.name[1] - '0';
        for (label f = p.start; f < p.start + p.size; ++f)
            for (label v : dual.faces[f]) EXPECT_NEAR(dual.points[v][axis], value, 1e-15) << p.name;
    }
}

TEST(buildDualMesh, smoothBoundaryOmitsEdgeMidpointsOnFlatPatches)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualOptions options;
    options.preserveBoundary = false;
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, options, report);
    EXPECT_EQ(dual.nCells(), 8);
    // Flat faces: smooth and preserve give the same exact volume.
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    test::expectClosedAndOriented(dual);
}

TEST(buildDualMesh, dualOfDualCascades)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualReport report;
    const PolyMesh first = buildDualMesh(primal, {}, report);
    const PolyMesh second = buildDualMesh(first, {}, report);
    EXPECT_EQ(second.nCells(), first.nPoints());
    EXPECT_NEAR(second.totalVolume(), 1.0, 1e-13);
    test::expectOpenFoamOrder(second);
    test::expectClosedAndOriented(second);
}

// The repair's last resort: a point's dual cell as one piece per primal cell around it. Each
// piece of a tet (centroid central points) is a hexahedron with planar faces, so forcing every
// point of the cube gives 6 x 4 valid hexahedra that fill the cube exactly.
TEST(buildDualMesh, cornerPiecesOfEveryPointAreValidHexahedra)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualOptions options;
    options.forceSplitPoints.assign(primal.nPoints(), 1);
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, options, report);
    EXPECT_EQ(dual.nCells(), 24);
    EXPECT_EQ(report.cornerSplitCells, 8);
    EXPECT_EQ(report.cornerPieces, 24);
    for (label c = 0; c < dual.nCells(); ++c)
    {
        ASSERT_EQ(dual.cellFaces().rowSize(c), 6) << "cell " << c;
        for (label f : dual.cellFaces()[c]) EXPECT_EQ(dual.faces.rowSize(f), 4) << "cell " << c;
    }
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
    const CellQuality quality = assessCells(dual, options.limits);
    EXPECT_EQ(quality.nNegativePyramids, 0);
}

// One forced point among unsplit ones: its neighbours' cells meet its pieces face to face.
TEST(buildDualMesh, cornerPiecesOfOnePointFitTheirNeighbours)
{
    const PolyMesh primal = test::cubeOfSixTets();
    for (label p = 0; p < primal.nPoints(); ++p)
    {
        DualOptions options;
        options.forceSplitPoints.assign(primal.nPoints(), 0);
        options.forceSplitPoints[p] = 1;
        DualReport report;
        const PolyMesh dual = buildDualMesh(primal, options, report);
        EXPECT_EQ(dual.nCells(), 7 + static_cast<label>(primal.pointCells()[p].size()))
            << "point " << p;
        EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14) << "point " << p;
        test::expectClosedAndOriented(dual);
        EXPECT_EQ(assessCells(dual, options.limits).nNegativePyramids, 0) << "point " << p;
    }
}

// A boundary face in no patch cannot be dualled: a TopologyError (the caller names the input).
TEST(buildDualMesh, boundaryFaceInNoPatchIsATopologyError)
{
    PolyMesh primal = test::cubeOfSixTets();
    primal.patches.back().size -= 1;
    const label lastFace = primal.nFaces() - 1;
    DualReport report;
    try
    {
        buildDualMesh(primal, DualOptions{}, report);
        FAIL() << "no error";
    }
    catch (const TopologyError& e)
    {
        EXPECT_EQ(std::string(e.what()),
                  "boundary face " + std::to_string(lastFace) + " is in no patch");
    }
}
