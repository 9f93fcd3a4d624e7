// The dual assembly's stages (DualAssembly.hpp) on hand-made meshes, one stage at a time.
#include "../meshes.hpp"
#include "dual/DualAssembly.hpp"

#include <gtest/gtest.h>

#include "core/Mask.hpp"
#include <algorithm>
#include <numeric>

using namespace pd;
using namespace pd::assembly;

namespace
{

// The first assembly's inputs of `primal`: classification and centroids.
DualInputs inputsOf(const PolyMesh& primal)
{
    DualInputs in;
    in.cls = classifyBoundary(primal, {});
    computeCentralPoints(primal, CentreRule::centroid, in.cellCentres, in.boundaryCentres);
    return in;
}

// Face i of a set as a loop rotated to start at its smallest vertex.
std::vector<label> canonicalLoop(const FaceSet& set, label i)
{
    const auto row = set.faces[i];
    std::vector<label> loop(row.begin(), row.end());
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    return loop;
}

// Point 0 of the cube of six tets (on all six) split into one dual cell per tet.
CellSplit splitPointZero(const PolyMesh& primal)
{
    const label nPoints = primal.nPoints();
    const label nAround = primal.pointCells().rowSize(0);
    CellSplit split;
    split.cellStart.resize(nPoints + 1);
    split.cellStart[0] = 0;
    for (label p = 0; p < nPoints; ++p)
        split.cellStart[p + 1] = split.cellStart[p] + (p ? 1 : nAround);
    split.sector.offsets.assign(nPoints + 1, nAround);
    split.sector.offsets[0] = 0;
    split.sector.values.resize(nAround);
    std::iota(split.sector.values.begin(), split.sector.values.end(), 0);
    return split;
}

} // namespace

// Cell centres first, then boundary face centres, split-edge midpoints and kept points.
TEST(DualAssembly, numberDualPointsOrdersThePoints)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualInputs in = inputsOf(primal);
    const std::vector<Vec3> cellCentres = in.cellCentres, boundaryCentres = in.boundaryCentres;
    DualReport report;
    const DualPoints points = numberDualPoints(primal, in, {}, report);
    EXPECT_TRUE(in.cellCentres.empty()); // moved into the dual's points
    EXPECT_EQ(points.boundaryFaceBase, primal.nCells());
    EXPECT_TRUE(points.faceCentrePoint.empty());
    for (label c = 0; c < primal.nCells(); ++c) EXPECT_EQ(points.points[c], cellCentres[c]);
    for (label b = 0; b < primal.nBoundaryFaces(); ++b)
        EXPECT_EQ(points.points[points.boundaryFaceBase + b], boundaryCentres[b]);
    label next = primal.nCells() + primal.nBoundaryFaces();
    const auto& edges = primal.edges();
    for (label e = 0; e < static_cast<label>(edges.size()); ++e)
    {
        if (!(in.cls.edgeFlags[e] & splitEdge))
        {
            EXPECT_EQ(points.edgeMidpoint[e], NO_INDEX);
            continue;
        }
        ASSERT_EQ(points.edgeMidpoint[e], next++);
        EXPECT_EQ(points.points[points.edgeMidpoint[e]],
                  0.5 * (primal.points[edges[e].start] + primal.points[edges[e].end]));
    }
    EXPECT_EQ(in.cls.nSplitEdges, 12); // the cube's edges
    for (label p = 0; p < primal.nPoints(); ++p)
    {
        ASSERT_EQ(points.keptPoint[p], next++); // every point is a corner
        EXPECT_EQ(points.points[points.keptPoint[p]], primal.points[p]);
    }
    EXPECT_EQ(report.keptPoints, 8);
    EXPECT_EQ(static_cast<label>(points.points.size()), next);
}

// With nothing split, the walk from the links and the walk through the faces give the same
// dual faces in the same order (a cyclic ring may start at another cell).
TEST(DualAssembly, simpleAndGeneralRingWalksAgree)
{
    for (const PolyMesh& primal : {test::cubeOfSixTets(), test::hexBlock(3)})
    {
        DualInputs in = inputsOf(primal);
        DualReport report;
        const DualPoints points = numberDualPoints(primal, in, {}, report);
        const CellSplit split = unsplit(primal.nPoints());
        std::vector<label> nonManifold(nChunks, 0);
        FaceSet simple =
            walkSimpleRings(primal, in.cls, buildEdgeLinks(primal), points, nonManifold);
        std::vector<FaceSet> sets(nChunks);
        Mask needsMidpoint(primal.edges().size(), 0);
        walkGeneralRings(primal, in.cls, DualCellOf{split, nullptr}, points, sets, needsMidpoint,
                         nonManifold);
        std::vector<FaceSet*> parts;
        for (FaceSet& s : sets) parts.push_back(&s);
        const FaceSet general = joinFaceSets(FaceSet{}, parts, points.edgeMidpoint);
        EXPECT_EQ(std::count(needsMidpoint.begin(), needsMidpoint.end(), 1), 0);
        EXPECT_EQ(std::accumulate(nonManifold.begin(), nonManifold.end(), label(0)), 0);
        ASSERT_EQ(simple.backCell.size(), general.backCell.size());
        EXPECT_GE(simple.backCell.size(), primal.edges().size());
        EXPECT_EQ(simple.backCell, general.backCell);
        EXPECT_EQ(simple.frontCell, general.frontCell);
        for (label f = 0; f < static_cast<label>(simple.backCell.size()); ++f)
            EXPECT_EQ(canonicalLoop(simple, f), canonicalLoop(general, f)) << "face " << f;
    }
}

// Each corner of the cube has one dual boundary face per patch around it, a wedge from the
// corner itself.
TEST(DualAssembly, boundaryDualFacesAreWedgesAtCorners)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualInputs in = inputsOf(primal);
    DualReport report;
    const DualPoints points = numberDualPoints(primal, in, {}, report);
    const CellSplit split = unsplit(primal.nPoints());
    std::vector<FaceSet> sets(nChunks);
    boundaryDualFaces(primal, in.cls, DualCellOf{split, nullptr}, points,
                      primal.boundaryFacePatch(), sets);
    std::vector<FaceSet*> parts;
    for (FaceSet& s : sets) parts.push_back(&s);
    const FaceSet set = joinFaceSets(FaceSet{}, parts, points.edgeMidpoint);
    ASSERT_EQ(set.backCell.size(), 24u);
    for (label f = 0; f < 24; ++f)
    {
        const label p = f / 3;
        EXPECT_EQ(set.backCell[f], p);
        EXPECT_EQ(set.frontCell[f], NO_INDEX);
        EXPECT_EQ(set.faces[f][0], points.keptPoint[p]);
        EXPECT_GE(set.faces.rowSize(f), 4); // p, two midpoints, 1+ face centres
        if (f % 3 == 2)
        {
            std::vector<label> patches(set.patch.begin() + f - 2, set.patch.begin() + f + 1);
            std::sort(patches.begin(), patches.end());
            EXPECT_EQ(std::unique(patches.begin(), patches.end()), patches.end()) << "point " << p;
        }
    }
}

// A point split into one dual cell per tet: one kite [p, mid, face centre, mid] per internal
// face at it, from the lower of its two pieces to the higher; the midpoint of the internal
// edge they share is appended.
TEST(DualAssembly, kiteFacesSeparateThePiecesOfASplitPoint)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualInputs in = inputsOf(primal);
    const Mask insert(primal.nInternalFaces(), true);
    DualReport report;
    DualPoints points = numberDualPoints(primal, in, insert, report);
    const std::size_t before = points.points.size();
    const CellSplit split = splitPointZero(primal);
    const FaceSet kites =
        kiteFaces(primal, DualCellOf{split, &primal.pointCells()}, points, nullptr);
    ASSERT_EQ(primal.nInternalFaces(), 6); // around the diagonal 0-7
    ASSERT_EQ(kites.backCell.size(), 6u);
    EXPECT_EQ(points.points.size(), before + 4); // midpoints of 0-7 and of three face diagonals
    std::vector<label> centres;
    for (label f = 0; f < 6; ++f)
    {
        ASSERT_EQ(kites.faces.rowSize(f), 4);
        EXPECT_EQ(kites.faces[f][0], points.keptPoint[0]);
        EXPECT_LT(kites.backCell[f], kites.frontCell[f]);
        EXPECT_LT(kites.frontCell[f], 6); // both pieces of point 0
        centres.push_back(kites.faces[f][2]);
    }
    std::sort(centres.begin(), centres.end());
    std::vector<label> expected(points.faceCentrePoint.begin(), points.faceCentrePoint.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(centres, expected);
}

// The sets joined in order after the first, placeholders -2 - e replaced by e's midpoint.
TEST(DualAssembly, joinFaceSetsKeepsOrderAndResolvesPlaceholders)
{
    FaceSet first, a, b;
    const std::vector<label> loop0{0, 1, 2}, loop1{3, -2 - 1, 4}, loop2{5, 6, 7, -2 - 0};
    appendFace(first, loop0, 0, 1, NO_INDEX);
    appendFace(a, loop1, 1, 2, NO_INDEX);
    appendFace(b, loop2, 2, NO_INDEX, 3);
    const std::vector<label> edgeMidpoint{10, 11};
    const FaceSet set = joinFaceSets(std::move(first), {&a, &b}, edgeMidpoint);
    ASSERT_EQ(set.faces.size(), 3);
    EXPECT_EQ(std::vector<label>(set.faces[0].begin(), set.faces[0].end()), loop0);
    EXPECT_EQ(std::vector<label>(set.faces[1].begin(), set.faces[1].end()),
              (std::vector<label>{3, 11, 4}));
    EXPECT_EQ(std::vector<label>(set.faces[2].begin(), set.faces[2].end()),
              (std::vector<label>{5, 6, 7, 10}));
    EXPECT_EQ(set.backCell, (std::vector<label>{0, 1, 2}));
    EXPECT_EQ(set.frontCell, (std::vector<label>{1, 2, NO_INDEX}));
    EXPECT_EQ(set.patch[2], 3);
    EXPECT_TRUE(a.backCell.empty() && b.faces.values.empty()); // emptied
}
