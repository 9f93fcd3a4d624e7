#include "../checks.hpp"
#include "../meshes.hpp"
#include "dual/KeptCells.hpp"
#include "dual/PartitionedDual.hpp"
#include "mesh/subsetRegion.hpp"

#include "core/Mask.hpp"
#include <gtest/gtest.h>

using namespace pd;

namespace
{

// The unit cube: two prisms on the floor (z 0 to 0.5, the square split along (0,0)-(1,1)) and
// above them the six Kuhn tets of the box z 0.5 to 1, whose floor is split along the same
// diagonal, so the two parts conform.
PolyMesh prismsUnderTets()
{
    ShapeMesh s;
    for (double z : {0.0, 0.5, 1.0})
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) s.points.push_back({double(i), double(j), z});
    const label prisms[2][6] = {{0, 1, 3, 4, 5, 7}, {0, 3, 2, 4, 7, 6}};
    for (const auto& p : prisms)
    {
        s.cellShape.push_back(CellShape::prism);
        s.cellVertices.appendRow(std::begin(p), std::end(p));
    }
    const label tets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                              {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
    for (const auto& t : tets)
    {
        s.cellShape.push_back(CellShape::tet);
        const label v[4] = {t[0] + 4, t[1] + 4, t[2] + 4, t[3] + 4};
        s.cellVertices.appendRow(std::begin(v), std::end(v));
    }
    return test::fromShapes(std::move(s));
}

label countKept(const Mask& kept)
{
    return static_cast<label>(std::count(kept.begin(), kept.end(), 1));
}

} // namespace

TEST(selectKeptCells, byShape)
{
    const PolyMesh m = prismsUnderTets();
    DualReport report;
    const Mask kept = selectKeptCells(m, {true, true, false}, report);
    ASSERT_EQ(kept.size(), static_cast<std::size_t>(m.nCells()));
    EXPECT_EQ(countKept(kept), 2);
    EXPECT_EQ(report.keptPrisms, 2);
    EXPECT_EQ(report.keptHexes, 0);
    for (label c = 0; c < m.nCells(); ++c) EXPECT_EQ(kept[c] != 0, m.cellCentres()[c].z < 0.5);
    // Nothing of the shapes asked for, or nothing asked for: empty (the usual dual).
    EXPECT_TRUE(selectKeptCells(m, {false, true, true}, report).empty());
    EXPECT_TRUE(selectKeptCells(m, {}, report).empty());
    EXPECT_TRUE(selectKeptCells(test::cubeOfSixTets(), {true, true, true}, report).empty());
    EXPECT_EQ(countKept(selectKeptCells(test::hexBlock(2), {false, true, false}, report)), 8);
}

// The last resort's cells (KeepShapes::cells) are kept whatever their shape, tets too, and
// counted apart.
TEST(selectKeptCells, cellsKeptWhateverTheirShape)
{
    const PolyMesh m = test::cubeOfSixTets();
    DualReport report;
    KeepShapes keep{true, true, false};
    keep.cells.assign(m.nCells(), 0);
    keep.cells[2] = keep.cells[4] = 1;
    const Mask kept = selectKeptCells(m, keep, report);
    ASSERT_EQ(kept.size(), static_cast<std::size_t>(m.nCells()));
    EXPECT_EQ(countKept(kept), 2);
    EXPECT_TRUE(kept[2] && kept[4]);
    EXPECT_EQ(report.keptOtherCells, 2);
    EXPECT_EQ(report.keptPrisms + report.keptHexes + report.keptPyramids, 0);
}

TEST(keptCellsMesh, interfaceFacesSplitIntoKites)
{
    const PolyMesh m = prismsUnderTets();
    std::vector<label> region(m.nCells());
    for (label c = 0; c < m.nCells(); ++c) region[c] = m.cellCentres()[c].z < 0.5 ? 1 : 0;
    const RegionSubset sub = subsetRegion(m, region, 1, {"core", "kept"});
    std::unordered_set<std::uint64_t> edges;
    for (label f = 0; f < m.nInternalFaces(); ++f)
        if (region[m.owner[f]] != region[m.neighbour[f]])
        {
            const auto v = m.faces[f];
            for (std::size_t i = 0; i < v.size(); ++i)
                edges.insert(edgeKey(v[i], v[(i + 1) % v.size()]));
        }
    EXPECT_EQ(edges.size(), 5u); // the square's sides and its diagonal
    Mask kitePatch(sub.interfaceRegion.size(), 0);
    kitePatch.back() = 1; // the patch to the core
    const KeptCellsMesh kept = keptCellsMesh(sub, kitePatch, edges);
    const PolyMesh& k = kept.mesh;
    // Points: the prisms' 8, the 5 interface edge midpoints, the 2 interface triangles' centres.
    ASSERT_EQ(k.nPoints(), 15);
    ASSERT_EQ(kept.pointOrigins.size(), 15u);
    EXPECT_EQ(kept.pointOrigins[8].kind, DualPointKind::edgeMidpoint);
    EXPECT_EQ(kept.pointOrigins[14].kind, DualPointKind::faceCentre);
    ASSERT_EQ(k.nCells(), 2);
    // Each prism: its floor, three sides (a midpoint on the top edge each), three kites.
    for (label c = 0; c < 2; ++c)
    {
        const auto faces = k.cellFaces()[c];
        EXPECT_EQ(faces.size(), 7u);
        int kites = 0, pentagons = 0;
        for (label f : faces)
        {
            kites += k.faces[f].size() == 4;
            pentagons += k.faces[f].size() == 5;
        }
        EXPECT_EQ(kites, 3);
        EXPECT_EQ(pentagons, 3);
        EXPECT_NEAR(k.cellVolumes()[c], 0.25, 1e-15);
    }
    test::expectClosedAndOriented(k);
}

TEST(buildPartitionedDual, prismsKeptUnderADualledCore)
{
    const PolyMesh m = prismsUnderTets();
    DualReport report;
    PartitionOptions partition;
    partition.keep = {true, true, false};
    const PartitionedDual out = buildPartitionedDual(m, {}, report, partition);
    const PolyMesh& dual = out.mesh;
    // The 2 prisms and one cell per point of the tets (8).
    EXPECT_EQ(dual.nCells(), 10);
    ASSERT_EQ(out.keptCells.size(), 2u);
    for (label c : out.keptCells) EXPECT_NEAR(dual.cellVolumes()[c], 0.25, 1e-15);
    EXPECT_NEAR(dual.totalVolume(), 1.0, 1e-14);
    EXPECT_TRUE(dual.cellZones.empty());
    EXPECT_TRUE(dual.faceZones.empty());
    // The floor under the prisms: the primal's two triangles.
    for (const Patch& p : dual.patches)
        if (p.name == "z0")
        {
            ASSERT_EQ(p.size, 2);
            for (label f = p.start; f < p.start + p.size; ++f)
            {
                EXPECT_EQ(dual.faces[f].size(), 3u);
                EXPECT_NEAR(mag(dual.faceAreas()[f]), 0.5, 1e-15);
            }
        }
    test::expectOpenFoamOrder(dual);
    test::expectClosedAndOriented(dual);
    // -keep none: the full dual, one cell per point.
    DualReport none;
    EXPECT_EQ(buildPartitionedDual(m, {}, none, {}).mesh.nCells(), m.nPoints());
}
