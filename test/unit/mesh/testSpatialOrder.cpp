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

// Thousands of scattered points (a long thin box, some repeated): the order is by Z-order key,
// ties by index, the key made here bit by bit from mortonOrder's quantisation (one scale for
// all axes, 21 bits each).
TEST(mortonOrder, sortsScatteredPointsByKeyThenIndex)
{
    std::vector<Vec3> pts;
    std::uint64_t state = 12345;
    auto uniform = [&]
    {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int i = 0; i < 6000; ++i)
        pts.push_back(i % 9 == 8 ? pts[static_cast<std::size_t>(i / 3)]
                                 : Vec3{-3 + 8 * uniform(), uniform(), 2 + 0.5 * uniform()});
    Vec3 lo = pts[0];
    double xHi = pts[0].x;
    for (const Vec3& p : pts)
    {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        xHi = std::max(xHi, p.x);
    }
    const double scale = 2097151.0 / (xHi - lo.x); // x's extent is the largest
    auto key = [&](const Vec3& p)
    {
        const double c[3] = {(p.x - lo.x) * scale, (p.y - lo.y) * scale, (p.z - lo.z) * scale};
        std::uint64_t q[3], k = 0;
        for (int a = 0; a < 3; ++a)
            q[a] = c[a] > 0 ? static_cast<std::uint64_t>(std::min(c[a], 2097151.0)) : 0;
        for (int b = 0; b < 21; ++b)
            for (int a = 0; a < 3; ++a) k |= ((q[a] >> b) & 1) << (3 * b + a);
        return k;
    };
    const std::vector<label> order = mortonOrder(pts);
    ASSERT_EQ(order.size(), pts.size());
    std::vector<label> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (label i = 0; i < static_cast<label>(sorted.size()); ++i) ASSERT_EQ(sorted[i], i);
    for (std::size_t k = 1; k < order.size(); ++k)
    {
        const std::uint64_t a = key(pts[order[k - 1]]), b = key(pts[order[k]]);
        ASSERT_TRUE(a < b || (a == b && order[k - 1] < order[k])) << "at " << k;
    }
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
