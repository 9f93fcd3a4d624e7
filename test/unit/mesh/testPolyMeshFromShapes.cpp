// polyMeshFromShapes on a hand-made ShapeMesh: two tets sharing a face, each numbering order;
// an inverted element turned the right way out; surface elements on the outer faces only.
#include "core/Error.hpp"
#include "mesh/ShapeMesh.hpp"

#include <gtest/gtest.h>

namespace pd
{
namespace
{

// Points 0 1 2 span the shared face, 3 lies below it and 4 above; both tets in Gmsh's
// positive orientation (unless `invertSecond`); the six outer triangles in patch "walls".
ShapeMesh twoTets(bool invertSecond = false)
{
    ShapeMesh s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1}};
    s.cellShape = {CellShape::tet, CellShape::tet};
    s.cellVertices.offsets = {0, 4, 8};
    s.cellVertices.values = {0, 1, 2, 4, 0, 2, 1, 3};
    if (invertSecond) std::swap(s.cellVertices.values[5], s.cellVertices.values[6]);
    s.boundaryFaces.offsets = {0, 3, 6, 9, 12, 15, 18};
    s.boundaryFaces.values = {0, 1, 3, 1, 2, 3, 2, 0, 3, 0, 1, 4, 1, 2, 4, 2, 0, 4};
    s.boundaryPatch.assign(6, 0);
    s.patchNames = {"walls"};
    return s;
}

Vec3 cellCentre(const PolyMesh& mesh, label c)
{
    Vec3 sum;
    int n = 0;
    for (label f = 0; f < mesh.nFaces(); ++f)
        if (mesh.owner[f] == c || (f < mesh.nInternalFaces() && mesh.neighbour[f] == c))
            for (label p : mesh.faces[f])
            {
                sum += mesh.points[p];
                ++n;
            }
    return sum / static_cast<double>(n);
}

void expectTwoTetMesh(const PolyMesh& mesh)
{
    EXPECT_EQ(mesh.nPoints(), 5);
    EXPECT_EQ(mesh.nCells(), 2);
    ASSERT_EQ(mesh.nFaces(), 7);
    ASSERT_EQ(mesh.owner.size(), 7u);
    ASSERT_EQ(mesh.neighbour.size(), 1u);
    for (label f = 0; f < mesh.nFaces(); ++f) EXPECT_EQ(mesh.faces.rowSize(f), 3u);
    // Upper-triangular order: internal faces by owner, then neighbour; owner < neighbour.
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        EXPECT_LT(mesh.owner[f], mesh.neighbour[f]);
        if (f > 0)
        {
            EXPECT_LE(std::pair(mesh.owner[f - 1], mesh.neighbour[f - 1]),
                      std::pair(mesh.owner[f], mesh.neighbour[f]));
        }
    }
    // The internal face is the shared one, its normal pointing from owner to neighbour.
    const auto loop = mesh.faces[0];
    for (label p : loop) EXPECT_EQ(mesh.points[p].z, 0.0); // (any numbering)
    const Vec3& a = mesh.points[loop[0]];
    const Vec3 normal = cross(mesh.points[loop[1]] - a, mesh.points[loop[2]] - a);
    EXPECT_GT(dot(normal, cellCentre(mesh, mesh.neighbour[0]) - cellCentre(mesh, mesh.owner[0])),
              0);
    // Every boundary face points away from its owner.
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
    {
        const auto b = mesh.faces[f];
        const Vec3& p = mesh.points[b[0]];
        const Vec3 n = cross(mesh.points[b[1]] - p, mesh.points[b[2]] - p);
        EXPECT_GT(dot(n, p - cellCentre(mesh, mesh.owner[f])), 0) << "face " << f;
    }
    ASSERT_EQ(mesh.patches.size(), 1u); // no defaultFaces: every outer face is tagged
    EXPECT_EQ(mesh.patches[0].name, "walls");
    EXPECT_EQ(mesh.patches[0].start, 1);
    EXPECT_EQ(mesh.patches[0].size, 6);
    EXPECT_TRUE(mesh.faceZones.empty());
    EXPECT_TRUE(mesh.cellZones.empty());
}

TEST(PolyMeshFromShapes, TwoTetsInputOrder)
{
    ConversionReport report;
    const PolyMesh mesh = polyMeshFromShapes(twoTets(), "two.msh", report, MeshOrder::input);
    expectTwoTetMesh(mesh);
    EXPECT_EQ(mesh.owner[0], 0);
    EXPECT_EQ(mesh.neighbour[0], 1);
    EXPECT_EQ(report.invertedCellsFixed, 0);
    EXPECT_EQ(report.defaultFaces, 0);
    EXPECT_EQ(report.unusedPointsDropped, 0);
    EXPECT_EQ(report.unmatchedBoundaryElements, 0);
    EXPECT_EQ(report.internalBoundaryElements, 0);
}

TEST(PolyMeshFromShapes, TwoTetsSpatialOrder)
{
    ConversionReport report;
    expectTwoTetMesh(polyMeshFromShapes(twoTets(), "two.msh", report, MeshOrder::spatial));
    EXPECT_EQ(report.invertedCellsFixed, 0);
}

TEST(PolyMeshFromShapes, InvertedTetTurnedRightWayOut)
{
    ConversionReport report;
    expectTwoTetMesh(polyMeshFromShapes(twoTets(true), "two.msh", report));
    EXPECT_EQ(report.invertedCellsFixed, 1);
}

TEST(PolyMeshFromShapes, UntaggedFacesGoToDefaultFaces)
{
    ShapeMesh shapes = twoTets();
    shapes.boundaryFaces.offsets.resize(4); // only the three faces below
    shapes.boundaryFaces.values.resize(9);
    shapes.boundaryPatch.resize(3);
    ConversionReport report;
    const PolyMesh mesh = polyMeshFromShapes(std::move(shapes), "two.msh", report);
    EXPECT_EQ(report.defaultFaces, 3);
    ASSERT_EQ(mesh.patches.size(), 2u);
    EXPECT_EQ(mesh.patches[1].name, "defaultFaces");
    EXPECT_EQ(mesh.patches[1].size, 3);
}

TEST(PolyMeshFromShapes, DuplicatedTetRefused)
{
    ShapeMesh shapes = twoTets();
    shapes.cellShape.push_back(CellShape::tet);
    shapes.cellVertices.offsets.push_back(12);
    for (label v : {0, 1, 2, 4}) shapes.cellVertices.values.push_back(v);
    ConversionReport report;
    EXPECT_THROW(polyMeshFromShapes(std::move(shapes), "three.msh", report), InputError);
}

} // namespace
} // namespace pd
