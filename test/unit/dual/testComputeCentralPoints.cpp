#include "../meshes.hpp"
#include "dual/DualMesh.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{

// A cap tet on a gently curved wall: the ridge edge a-b (points 0, 1) and the wall points c, d
// (2, 3) slightly above it on either side, both towards b, so that the cap's centroid lies
// off the ridge's mid-plane; two tets to the apex e (4) close the cap's upper faces.
// Walls: triangles abc, abd (the cap tet's, 3 deg apart), and the apex tets' outer faces
// (60 and 34 deg apart: not caps).
PolyMesh capOnACurvedWall()
{
    ShapeMesh s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0.9, 0.8, 0.02}, {0.6, -0.8, 0.02}, {1.2, 0, 1}};
    const label tets[3][4] = {{0, 1, 2, 3}, {0, 2, 3, 4}, {1, 2, 3, 4}};
    for (const auto& t : tets)
    {
        s.cellShape.push_back(CellShape::tet);
        s.cellVertices.appendRow(std::begin(t), std::end(t));
    }
    return test::fromShapes(std::move(s));
}

label capCell(const PolyMesh& m)
{
    for (label c = 0; c < m.nCells(); ++c)
    {
        const auto v = m.cellPoints()[c];
        if (std::find(v.begin(), v.end(), 4) == v.end()) return c; // the one tet without the apex
    }
    return NO_INDEX;
}

} // namespace

TEST(computeCentralPoints, capTetIsLiftedToARegularTetsCentroidHeight)
{
    const PolyMesh primal = capOnACurvedWall();
    const label cap = capCell(primal);
    ASSERT_NE(cap, NO_INDEX);
    const auto& p = primal.points;
    // The walls' mean inward normal at the cap, from the outward areas of its two wall faces.
    Vec3 outward{0, 0, 0};
    for (label f = primal.nInternalFaces(); f < primal.nFaces(); ++f)
        if (primal.owner[f] == cap) outward = outward + normalised(primal.faceAreas()[f]);
    const Vec3 inward = -1.0 * normalised(outward);
    // A regular tet's centroid lies 0.204 of an edge above its base: the mean edge of the two
    // wall triangles abc and abd here.
    const double meanEdge = (2 * mag(p[1] - p[0]) + mag(p[2] - p[0]) + mag(p[2] - p[1]) +
                             mag(p[3] - p[0]) + mag(p[3] - p[1])) /
                            6;
    const Vec3 centroid = 0.25 * (p[0] + p[1] + p[2] + p[3]);
    for (CentreRule rule : {CentreRule::centroid, CentreRule::hybrid})
    {
        std::vector<Vec3> cellCentres, boundaryCentres;
        EXPECT_EQ(computeCentralPoints(primal, rule, cellCentres, boundaryCentres), 1);
        EXPECT_NEAR(dot(cellCentres[cap] - p[0], inward), 0.204 * meanEdge, 1e-12);
        if (rule != CentreRule::centroid) continue;
        // Moved straight off the wall from the centroid; the other cells keep theirs.
        EXPECT_NEAR(mag(cross(cellCentres[cap] - centroid, inward)), 0.0, 1e-12);
        for (label c = 0; c < primal.nCells(); ++c)
        {
            if (c == cap) continue;
            EXPECT_NEAR(mag(cellCentres[c] - primal.cellCentres()[c]), 0.0, 1e-12) << "cell " << c;
        }
    }
}

TEST(computeCentralPoints, ridgeEdgeDualFaceRunsAcrossTheEdge)
{
    // Lying in the wall, the ridge edge's dual face would be nearly parallel to the edge; lifted,
    // its normal runs along the edge a -> b.
    const PolyMesh primal = capOnACurvedWall();
    DualOptions options;
    options.repair = false;
    options.centre = CentreRule::centroid;
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, options, report);
    EXPECT_EQ(report.liftedCapTets, 1);
    const auto& areas = dual.faceAreas();
    bool found = false;
    for (label f = 0; f < dual.nInternalFaces(); ++f)
    {
        const label o = dual.owner[f], n = dual.neighbour[f];
        if (!((o == 0 && n == 1) || (o == 1 && n == 0))) continue;
        found = true;
        const Vec3 along = (o == 0 ? 1.0 : -1.0) * (primal.points[1] - primal.points[0]);
        EXPECT_GT(dot(normalised(areas[f]), normalised(along)), 0.7); // 0.08 unlifted
    }
    EXPECT_TRUE(found);
}
