#include "../checks.hpp"
#include "core/Error.hpp"
#include "mesh/ShapeMesh.hpp"
#include "mesh/SpatialOrder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

using namespace pd;

// The corners of a cube, shuffled: the Z-order visits x fastest, then y, then z.
TEST(mortonOrder, visitsBoxCornersInZOrder)
{
    const std::vector<Vec3> pts = {{1, 1, 1}, {0, 0, 0}, {0, 1, 0}, {1, 0, 1},
                                   {1, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 1}};
    const std::vector<label> order = mortonOrder(pts);
    EXPECT_EQ(order, (std::vector<label>{1, 6, 2, 4, 5, 3, 7, 0}));
}

TEST(mortonOrder, equalPointsKeepTheirIndexOrder)
{
    const std::vector<Vec3> pts = {{1, 1, 1}, {0, 0, 0}, {1, 1, 1}, {0, 0, 0}};
    EXPECT_EQ(mortonOrder(pts), (std::vector<label>{1, 3, 0, 2}));
    EXPECT_TRUE(mortonOrder(std::vector<Vec3>{}).empty());
}

namespace
{

// A 3 x 3 x 3 hex block whose nodes and cells are listed in a scrambled order, as a mesh
// generator might write them.
ShapeMesh scrambledHexBlock()
{
    const int n = 3;
    const label nNodes = (n + 1) * (n + 1) * (n + 1);
    std::vector<label> slotOf(nNodes); // structured id -> position in the file
    std::iota(slotOf.begin(), slotOf.end(), 0);
    for (label i = 0; i < nNodes; ++i) std::swap(slotOf[i], slotOf[(i * 37 + 11) % nNodes]);
    ShapeMesh s;
    s.points.resize(nNodes);
    auto id = [&](int i, int j, int k) { return slotOf[i + (n + 1) * (j + (n + 1) * k)]; };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) s.points[id(i, j, k)] = {double(i), double(j), double(k)};
    for (int c = 0; c < n * n * n; ++c)
    {
        const int cell = (c * 7 + 5) % (n * n * n); // 7 is prime to 27: a permutation
        const int i = cell % n, j = cell / n % n, k = cell / (n * n);
        const label v[] = {
            id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        s.cellShape.push_back(CellShape::hex);
        s.cellVertices.appendRow(std::begin(v), std::end(v));
        s.cellRegion.push_back(i < 1 ? 0 : 1);
    }
    s.regionNames = {"left", "right"};
    return s;
}

} // namespace

TEST(polyMeshFromShapes, spatialOrderSortsPointsAlongTheCurveAndCellsByLowestPoint)
{
    ConversionReport inputReport, spatialReport;
    const PolyMesh asRead =
        polyMeshFromShapes(scrambledHexBlock(), "test", inputReport, MeshOrder::input);
    const PolyMesh m =
        polyMeshFromShapes(scrambledHexBlock(), "test", spatialReport, MeshOrder::spatial);
    test::expectOpenFoamOrder(m);
    ASSERT_EQ(m.nPoints(), asRead.nPoints());
    ASSERT_EQ(m.nCells(), asRead.nCells());
    ASSERT_EQ(m.nFaces(), asRead.nFaces());
    ASSERT_EQ(m.nInternalFaces(), asRead.nInternalFaces());
    // Points: exactly the curve order of the same coordinates.
    const std::vector<label> curve = mortonOrder(asRead.points);
    for (label k = 0; k < m.nPoints(); ++k) EXPECT_EQ(m.points[k], asRead.points[curve[k]]) << k;
    EXPECT_EQ(mortonOrder(m.points),
              [&]
              {
                  std::vector<label> id(m.nPoints());
                  std::iota(id.begin(), id.end(), 0);
                  return id;
              }());
    // Cells: lowest point non-decreasing, the same cells (by centre) and the same zones.
    label lastLowest = -1;
    double volume = 0;
    for (label c = 0; c < m.nCells(); ++c)
    {
        const auto points = m.cellPoints()[c];
        const label lowest = *std::min_element(points.begin(), points.end());
        EXPECT_LE(lastLowest, lowest) << c;
        lastLowest = lowest;
        volume += m.cellVolumes()[c];
        EXPECT_NEAR(m.cellVolumes()[c], 1.0, 1e-12);
    }
    EXPECT_NEAR(volume, 27.0, 1e-10);
    ASSERT_EQ(m.cellZones.size(), 2u);
    for (const auto& zone : m.cellZones)
    {
        ASSERT_EQ(zone.labels.size(), zone.name == "left" ? 9u : 18u);
        for (label c : zone.labels)
            EXPECT_EQ(m.cellCentres()[c].x < 1, zone.name == "left") << zone.name << " " << c;
    }
}

TEST(polyMeshFromShapes, spatialOrderNamesElementsByTheirInputNumber)
{
    // The file's element 1 (at (2.5 1.5 0.5)) repeated as element 28: whatever the numbering,
    // the message names one of the two by the file's number, and where it is.
    for (MeshOrder order : {MeshOrder::input, MeshOrder::spatial})
    {
        ShapeMesh s = scrambledHexBlock();
        const auto first = s.cellVertices[0];
        const std::vector<label> copy(first.begin(), first.end());
        s.cellVertices.appendRow(copy.begin(), copy.end());
        s.cellShape.push_back(CellShape::hex);
        s.cellRegion.push_back(s.cellRegion[0]);
        ConversionReport report;
        try
        {
            polyMeshFromShapes(std::move(s), "dup.msh", report, order);
            ADD_FAILURE() << "a duplicated element was accepted";
        }
        catch (const InputError& e)
        {
            const std::string what = e.what();
            EXPECT_TRUE(what.find("element 1 (hexahedron)") != std::string::npos ||
                        what.find("element 28 (hexahedron)") != std::string::npos)
                << what;
            EXPECT_NE(what.find("centred at (2.5 1.5 0.5)"), std::string::npos) << what;
            EXPECT_EQ(what.find("element 2 "), std::string::npos) << what;
        }
    }
}
