// Cell shape recognition: standard shapes found with right-handed Gmsh corners, polyhedra not.
#include "../meshes.hpp"
#include "dual/DualMesh.hpp"
#include "mesh/cellShapes.hpp"

#include <gtest/gtest.h>

#include <set>

namespace pd
{
namespace
{

// Signed volume of the tet (a, b, c, d) times 6.
double tet6(const PolyMesh& m, label a, label b, label c, label d)
{
    return dot(cross(m.points[b] - m.points[a], m.points[c] - m.points[a]),
               m.points[d] - m.points[a]);
}

TEST(CellShapes, TetsAreRightHanded)
{
    const PolyMesh m = test::cubeOfSixTets();
    const CellShapes s = recogniseCellShapes(m);
    ASSERT_EQ(s.count(CellType::tet), m.nCells());
    for (label c = 0; c < m.nCells(); ++c)
    {
        const auto v = s.vertices[c];
        ASSERT_EQ(v.size(), 4u);
        EXPECT_NEAR(tet6(m, v[0], v[1], v[2], v[3]) / 6, m.cellVolumes()[c], 1e-14);
        const auto points = m.cellPoints()[c];
        EXPECT_EQ(std::set<label>(v.begin(), v.end()),
                  std::set<label>(points.begin(), points.end()));
    }
}

TEST(CellShapes, HexesHaveGmshFaces)
{
    const PolyMesh m = test::hexBlock(3);
    const CellShapes s = recogniseCellShapes(m);
    ASSERT_EQ(s.count(CellType::hex), m.nCells());
    const ShapeFaces& hexFaces = shapeFaces(CellShape::hex);
    for (label c = 0; c < m.nCells(); ++c)
    {
        const auto v = s.vertices[c];
        EXPECT_GT(tet6(m, v[0], v[1], v[3], v[4]), 0); // bottom counter-clockwise seen from the top
        std::set<std::set<label>> want, have;
        for (int f = 0; f < hexFaces.nFaces; ++f)
        {
            std::set<label> face;
            for (int i = 0; i < 4; ++i) face.insert(v[hexFaces.vertex[f][i]]);
            want.insert(face);
        }
        for (label f : m.cellFaces()[c])
        {
            const auto loop = m.faces[f];
            have.insert(std::set<label>(loop.begin(), loop.end()));
        }
        EXPECT_EQ(want, have) << "cell " << c;
    }
}

TEST(CellShapes, DualOfTetsIsPolyhedral)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualReport report;
    const PolyMesh dual = buildDualMesh(primal, DualOptions{}, report);
    const CellShapes s = recogniseCellShapes(dual);
    EXPECT_GT(s.count(CellType::polyhedron), 0);
    for (label c = 0; c < dual.nCells(); ++c)
    {
        if (s.shape[c] == CellType::polyhedron)
        {
            EXPECT_EQ(s.vertices.rowSize(c), 0);
        }
    }
}

} // namespace
} // namespace pd
