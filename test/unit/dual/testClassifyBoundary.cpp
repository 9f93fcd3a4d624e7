#include "../meshes.hpp"
#include "dual/Classification.hpp"
#include "mesh/PolyMesh.hpp"

#include "core/Mask.hpp"
#include <gtest/gtest.h>

using namespace pd;

namespace
{

// Three hexes of a 2 x 2 x 1 block of side 0.5 (all but the +x +y one): an L in plan with one
// re-entrant vertical edge, at x = y = 0.5.
PolyMesh lShape()
{
    ShapeMesh s;
    auto id = [](int i, int j, int k) { return static_cast<label>(i + 3 * (j + 3 * k)); };
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i) s.points.push_back({0.5 * i, 0.5 * j, 0.5 * k});
    for (auto [i, j] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}})
    {
        const label v[] = {id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0),
                           id(i, j, 1), id(i + 1, j, 1), id(i + 1, j + 1, 1), id(i, j + 1, 1)};
        s.cellShape.push_back(CellShape::hex);
        s.cellVertices.appendRow(std::begin(v), std::end(v));
    }
    return test::fromShapes(std::move(s));
}

} // namespace

TEST(classifyBoundary, lShapeFeaturesCornersAndItsReEntrantEdge)
{
    const PolyMesh mesh = lShape();
    const Classification cls = classifyBoundary(mesh, {});
    // The outline of the L at the bottom and the top (8 edges each) and its 6 vertical corner
    // edges; the flat faces' other edges are no features.
    EXPECT_EQ(cls.nFeatureEdges, 22);
    // The L's 6 corners, at both levels.
    EXPECT_EQ(cls.nFeaturePoints, 12);
    const auto& edges = mesh.edges();
    int concave = 0;
    for (std::size_t e = 0; e < edges.size(); ++e)
    {
        if (!cls.concaveEdge[e]) continue;
        ++concave;
        const Vec3 a = mesh.points[edges[e].start], b = mesh.points[edges[e].end];
        EXPECT_DOUBLE_EQ(a.x, 0.5);
        EXPECT_DOUBLE_EQ(a.y, 0.5);
        EXPECT_DOUBLE_EQ(b.x, 0.5);
        EXPECT_DOUBLE_EQ(b.y, 0.5);
        EXPECT_TRUE(cls.edgeFlags[e] & featureEdge);
    }
    EXPECT_EQ(concave, 1);
    // Every feature edge splits the dual's boundary faces; corners are kept as dual points.
    for (std::size_t e = 0; e < edges.size(); ++e)
        if (cls.edgeFlags[e] & featureEdge)
        {
            EXPECT_TRUE(cls.edgeFlags[e] & splitEdge) << "edge " << e;
        }
    for (label p = 0; p < mesh.nPoints(); ++p)
        if (cls.featurePoint[p])
        {
            EXPECT_TRUE(cls.keepPoint[p]) << "point " << p;
        }
}

TEST(classifyBoundary, multiCellPointsSplitEveryBoundaryEdgeAtThem)
{
    const PolyMesh mesh = lShape();
    // A point in the middle of the bottom face's long side: no feature there of its own.
    label p = NO_INDEX;
    for (label q = 0; q < mesh.nPoints(); ++q)
        if (mesh.points[q].x == 0.5 && mesh.points[q].y == 0 && mesh.points[q].z == 0) p = q;
    ASSERT_NE(p, NO_INDEX);
    Mask multiCell(mesh.nPoints(), false);
    const Classification plain = classifyBoundary(mesh, {});
    EXPECT_FALSE(plain.featurePoint[p]);
    multiCell[p] = true;
    const Classification split = classifyBoundary(mesh, {30, true, &multiCell, nullptr});
    EXPECT_TRUE(split.keepPoint[p]);
    const auto& edges = mesh.edges();
    for (std::size_t e = 0; e < edges.size(); ++e)
        if ((edges[e].start == p || edges[e].end == p) && (split.edgeFlags[e] & boundaryEdge))
        {
            EXPECT_TRUE(split.edgeFlags[e] & splitEdge) << "edge " << e;
        }
}

// Kite faces (the faces to kept cells): every side of them splits, even inside a flat patch.
TEST(classifyBoundary, kiteFacesSplitEverySide)
{
    const PolyMesh mesh = test::hexBlock(2);
    const label nInternal = mesh.nInternalFaces();
    Mask kite(mesh.nBoundaryFaces(), 0), keep(mesh.nPoints(), 0);
    for (label f = nInternal; f < mesh.nFaces(); ++f)
        if (mesh.patches[mesh.patchOfFace(f)].name == "z1")
        {
            kite[f - nInternal] = 1;
            for (label p : mesh.faces[f]) keep[p] = 1;
        }
    const Classification plain = classifyBoundary(mesh, {});
    const Classification kites = classifyBoundary(mesh, {30, true, nullptr, &keep, &kite});
    const auto& edges = mesh.edges();
    int insideTop = 0;
    for (std::size_t e = 0; e < edges.size(); ++e)
    {
        const bool onTop = mesh.points[edges[e].start].z == 1 && mesh.points[edges[e].end].z == 1;
        if (onTop)
        {
            EXPECT_TRUE(kites.edgeFlags[e] & splitEdge) << "edge " << e;
        }
        // The 4 edges inside the flat top do not split without kites.
        if (onTop && !(plain.edgeFlags[e] & splitEdge)) ++insideTop;
    }
    EXPECT_EQ(insideTop, 4);
    EXPECT_EQ(kites.nSplitEdges, plain.nSplitEdges + 4);
    for (label p = 0; p < mesh.nPoints(); ++p)
        if (keep[p])
        {
            EXPECT_TRUE(kites.keepPoint[p]) << "point " << p;
        }
}
