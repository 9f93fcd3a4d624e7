// The checks of src/check on hand-made meshes, good ones and ones broken on purpose; each
// broken mesh must be caught by the right check with the right id, and by no unrelated one.
#include "../checks.hpp"
#include "../meshes.hpp"
#include "check/checks.hpp"
#include "check/meshCheckReport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

using namespace pd;
using namespace pd::check;

namespace
{

// One cell: an L-shaped prism (arms 4 x 1, height 1), concave at its re-entrant edge and, its
// centroid lying outside the kernel of the L, not star-shaped about it. Each cap is split into
// two convex faces: OpenFOAM's face centre (a fan about the vertex average) is only meaningful
// for faces star-shaped about that average, which the L itself is not.
PolyMesh lShapedPrism(double arm = 4)
{
    PolyMesh m;
    const double xy[7][2] = {{0, 0}, {arm, 0}, {arm, 1}, {1, 1}, {1, arm}, {0, arm}, {0, 1}};
    for (int z = 0; z < 2; ++z)
        for (const auto& p : xy) m.points.push_back({p[0], p[1], double(z)});
    const std::vector<std::vector<label>> caps = {{0, 1, 2, 3, 6}, {6, 3, 4, 5}};
    for (const auto& cap : caps) // bottom, clockwise seen from above: normal -z
        m.faces.appendRow(cap.rbegin(), cap.rend());
    for (const auto& cap : caps)
    {
        std::vector<label> top;
        for (label v : cap) top.push_back(v + 7);
        m.faces.appendRow(top.begin(), top.end());
    }
    for (label i = 0; i < 7; ++i)
    {
        const label j = (i + 1) % 7;
        const label side[] = {i, j, j + 7, i + 7};
        m.faces.appendRow(std::begin(side), std::end(side));
    }
    m.owner.assign(m.faces.size(), 0);
    m.patches.push_back({"walls", "wall", 0, m.faces.size(), {}, {}});
    return m;
}

// Reverses the vertex order of face f.
void flip(PolyMesh& m, label f)
{
    auto face = m.faces[f];
    std::reverse(face.begin(), face.end());
    m.clearDerived();
}

} // namespace

TEST(Checks, hexBlockPassesEverything)
{
    const PolyMesh m = test::hexBlock(3);
    const MeshCheckResult r = runMeshChecks(m, {true, true});
    EXPECT_TRUE(r.ok()) << r.text;
    EXPECT_NE(r.text.find("\nMesh OK.\n"), std::string::npos);
    EXPECT_EQ(r.shapes.nHex, 27);
    EXPECT_EQ(r.shapes.nPolyhedra, 0);
    const auto no = checkNonOrthogonality(m);
    EXPECT_NEAR(no.maxDegrees, 0, 1e-6);
    EXPECT_NEAR(no.averageDegrees, 0, 1e-6);
    EXPECT_LT(checkSkewness(m).maxSkewness, 1e-12);
    EXPECT_NEAR(checkCellVolumes(m).totalVolume, 1.0, 1e-14);
    // Interior cube: internal-face area tensor 2 I, determinant 8 -> 1; corner cube 1/8.
    const auto det = checkCellDeterminant(m);
    EXPECT_NEAR(det.minDeterminant, 0.125, 1e-12);
    const auto oq = checkOrthogonalQuality(m);
    EXPECT_NEAR(oq.minQuality, 1, 1e-12);
    const auto star = checkStarShaped(m);
    EXPECT_FALSE(star.failed);
    EXPECT_NEAR(star.minTetVolumeRatio, 1, 1e-12); // 24 equal tets per cube
    EXPECT_NEAR(checkFacePlanarity(m).maxWarpDegrees, 0, 1e-6);
}

TEST(Checks, coplanarFacesCountAsConcaveAsInCheckMesh)
{
    // checkMesh's planarCosAngle: on a cube, the centre of an opposite face is behind every
    // face plane, so a cube is convex; no two faces are coplanar.
    EXPECT_FALSE(checkConcaveCells(test::hexBlock(2)).failed);
}

TEST(Checks, tetMeshFiguresByHand)
{
    const PolyMesh m = test::cubeOfSixTets();
    EXPECT_EQ(cellShapeStatistics(m).nTet, 6);
    EXPECT_FALSE(checkCellOpenness(m).failed);
    EXPECT_FALSE(checkFacePyramids(m).failed);
    EXPECT_FALSE(checkFaceTets(m).failed);
    EXPECT_FALSE(checkStarShaped(m).failed);
    // Each of the six Kuhn tets has two internal faces: area tensor of rank 2, determinant 0.
    const auto det = checkCellDeterminant(m);
    EXPECT_TRUE(det.failed);
    EXPECT_EQ(det.cells.size(), 6u);
    EXPECT_NEAR(checkCellVolumes(m).totalVolume, 1.0, 1e-14);
}

TEST(Checks, flippedInternalFaceIsCaughtByPyramidsAndNonOrthogonality)
{
    PolyMesh m = test::hexBlock(2);
    const label f = 3;
    ASSERT_LT(f, m.nInternalFaces());
    flip(m, f);
    const auto pyr = checkFacePyramids(m);
    EXPECT_TRUE(pyr.failed);
    EXPECT_EQ(pyr.faces, std::vector<label>{f});
    EXPECT_EQ(pyr.nErrors, 2); // both the owner and the neighbour pyramid are negative
    const auto no = checkNonOrthogonality(m);
    EXPECT_TRUE(no.failed);
    EXPECT_EQ(no.errorFaces, std::vector<label>{f});
    EXPECT_NEAR(no.maxDegrees, 180, 1e-6);
    const auto tets = checkFaceTets(m);
    EXPECT_TRUE(tets.failed);
    EXPECT_EQ(tets.faces, std::vector<label>{f});
    // The flipped area vector leaves both cells open by 2|S_f|.
    const auto open = checkCellOpenness(m);
    EXPECT_EQ(open.openCells, (std::vector<label>{m.owner[f], m.neighbour[f]}));
    EXPECT_FALSE(checkUpperTriangular(m).failed);
    EXPECT_FALSE(checkCellsZipUp(m).failed);
    const auto report = runMeshChecks(m, {true, true});
    EXPECT_FALSE(report.ok());
    EXPECT_NE(report.text.find(" ***Error in face pyramids: 2 faces are incorrectly oriented."),
              std::string::npos);
}

TEST(Checks, missingFaceOpensItsCell)
{
    PolyMesh m = test::hexBlock(2);
    // Drop the last boundary face of the last patch.
    const label f = m.nFaces() - 1;
    const label cell = m.owner[f];
    m.faces.values.resize(m.faces.offsets[f]);
    m.faces.offsets.pop_back();
    m.owner.pop_back();
    --m.patches.back().size;
    m.clearDerived();
    const auto open = checkCellOpenness(m);
    EXPECT_TRUE(open.failed);
    EXPECT_EQ(open.openCells, std::vector<label>{cell});
    EXPECT_TRUE(checkBoundaryOpenness(m).failed);
    const auto zip = checkCellsZipUp(m);
    EXPECT_TRUE(zip.failed);
    EXPECT_EQ(zip.cells, std::vector<label>{cell});
    EXPECT_EQ(zip.nOpenCells, 1);
    EXPECT_FALSE(checkIllegalCells(m).failed); // 5 faces are still >= 4
    EXPECT_FALSE(checkUnusedPoints(m).failed); // its corners belong to other faces
}

TEST(Checks, unusedPoint)
{
    PolyMesh m = test::hexBlock(2);
    m.points.push_back({5, 5, 5});
    m.clearDerived();
    const auto r = checkUnusedPoints(m);
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.points, std::vector<label>{m.nPoints() - 1});
    EXPECT_EQ(r.nUnusedByFaces, 1);
    EXPECT_EQ(r.nUnusedByCells, 1);
    EXPECT_FALSE(checkCellOpenness(m).failed);
    const auto report = runMeshChecks(m, {});
    EXPECT_EQ(report.nFailedChecks, 1);
    EXPECT_EQ(report.find("unusedPoints")->ids, std::vector<label>{m.nPoints() - 1});
}

TEST(Checks, internalFacesOutOfOrder)
{
    PolyMesh m = test::hexBlock(2);
    test::expectOpenFoamOrder(m);
    EXPECT_FALSE(checkUpperTriangular(m).failed);
    // Swap internal faces 0 and 1 (both owned by cell 0, to neighbours 1 and 2).
    ASSERT_EQ(m.owner[0], m.owner[1]);
    ASSERT_LT(m.neighbour[0], m.neighbour[1]);
    std::vector<label> f0(m.faces[0].begin(), m.faces[0].end()),
        f1(m.faces[1].begin(), m.faces[1].end());
    ASSERT_EQ(f0.size(), f1.size());
    std::copy(f1.begin(), f1.end(), m.faces[0].begin());
    std::copy(f0.begin(), f0.end(), m.faces[1].begin());
    std::swap(m.neighbour[0], m.neighbour[1]);
    m.clearDerived();
    const auto r = checkUpperTriangular(m);
    EXPECT_TRUE(r.failed);
    // In cell 0 the neighbour order (1, 2) now comes with faces (1, 0): face 0 is out of place.
    EXPECT_EQ(r.faces, std::vector<label>{0});
    EXPECT_FALSE(checkCellOpenness(m).failed); // the geometry is untouched
}

TEST(Checks, ownerNotBelowNeighbour)
{
    PolyMesh m = test::hexBlock(2);
    const label f = 2;
    std::swap(m.owner[f], m.neighbour[f]);
    flip(m, f); // keep the geometry right: only the order rule is broken
    const auto r = checkUpperTriangular(m);
    EXPECT_TRUE(r.failed);
    EXPECT_TRUE(std::binary_search(r.faces.begin(), r.faces.end(), f));
    EXPECT_FALSE(checkFacePyramids(m).failed);
}

TEST(Checks, repeatedFaceVertex)
{
    PolyMesh m = test::hexBlock(1);
    auto face = m.faces[0];
    face[1] = face[0];
    m.clearDerived();
    const auto r = checkFaceVertices(m);
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.faces, std::vector<label>{0});
}

TEST(Checks, illegalCell)
{
    PolyMesh m = test::oneTet();
    // Drop one face: the tet keeps 3 faces.
    m.faces.values.resize(m.faces.offsets[3]);
    m.faces.offsets.pop_back();
    m.owner.pop_back();
    --m.patches.back().size;
    if (m.patches.back().size == 0) m.patches.pop_back();
    m.clearDerived();
    const auto r = checkIllegalCells(m);
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.cells, std::vector<label>{0});
}

TEST(Checks, boundaryDefinition)
{
    PolyMesh m = test::hexBlock(2);
    EXPECT_FALSE(checkBoundaryDefinition(m).failed);
    ASSERT_GE(m.patches.size(), 2u);
    ++m.patches[1].start;
    const auto r = checkBoundaryDefinition(m);
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.patches, (std::vector<label>{1, 2})); // patch 2 no longer follows patch 1 either
}

TEST(Checks, concaveLShapedCell)
{
    const PolyMesh m = lShapedPrism();
    EXPECT_NEAR(m.totalVolume(), 7.0, 1e-12);
    EXPECT_FALSE(checkCellOpenness(m).failed);
    // The pyramids on the two re-entrant faces (y = 1 and x = 1 in the notch) point away.
    EXPECT_EQ(checkFacePyramids(m).faces, (std::vector<label>{6, 7}));
    const auto concave = checkConcaveCells(m);
    EXPECT_TRUE(concave.failed);
    EXPECT_EQ(concave.cells, std::vector<label>{0});
    // Centroid (19/14, 19/14) lies beyond the re-entrant face x = 1 (y in [1, 4]).
    const Vec3 c = m.cellCentres()[0];
    EXPECT_NEAR(c.x, 19.0 / 14.0, 1e-12);
    const auto star = checkStarShaped(m);
    EXPECT_TRUE(star.failed);
    EXPECT_EQ(star.cells, std::vector<label>{0});
    EXPECT_LT(star.minTetVolumeRatio, 0);
    // Plane convex faces: no warp, no concave face angle (the 180 degree vertex is no turn).
    EXPECT_NEAR(checkFacePlanarity(m).maxWarpDegrees, 0, 1e-6);
    EXPECT_FALSE(checkFaceAngles(m).failed);
    EXPECT_FALSE(checkCellsZipUp(m).failed);
    EXPECT_EQ(cellShapeStatistics(m).polyhedraByFaces.at(11), 1);
}

TEST(Checks, convexLShapeCutIsStarShaped)
{
    // Shorter arms (2 x 1): the centroid (5/6, 5/6) is in the kernel; still concave by face planes.
    const PolyMesh m = lShapedPrism(2);
    EXPECT_TRUE(checkConcaveCells(m).failed);
    EXPECT_FALSE(checkStarShaped(m).failed);
    EXPECT_FALSE(checkFacePyramids(m).failed);
}

TEST(Checks, warpedFace)
{
    PolyMesh m = test::hexBlock(1);
    // Lift one corner of the top face (z = 1) far up: the quad folds along its diagonal.
    label top = NO_INDEX;
    for (label f = 0; f < m.nFaces(); ++f)
    {
        bool all = true;
        for (label v : m.faces[f]) all = all && m.points[v].z == 1;
        if (all) top = f;
    }
    ASSERT_NE(top, NO_INDEX);
    m.points[m.faces[top][0]].z = 3;
    m.clearDerived();
    const auto planar = checkFacePlanarity(m);
    EXPECT_GT(planar.maxWarpDegrees, 30);
    EXPECT_TRUE(std::binary_search(planar.faces.begin(), planar.faces.end(), top));
    const auto flat = checkFaceFlatness(m);
    EXPECT_LT(flat.minFlatness, 1);
}

TEST(Checks, tetQualityOfRegularTetIsOne)
{
    const double s = std::sqrt(2.0);
    const Vec3 a{1, 0, -1 / s}, b{-1, 0, -1 / s}, c{0, 1, 1 / s}, d{0, -1, 1 / s};
    const double q = tetQuality(a, b, c, d);
    EXPECT_NEAR(std::abs(q), 1, 1e-12);
    EXPECT_NEAR(tetQuality(a, b, d, c), -q, 1e-12); // swapping two vertices flips the sign
}

TEST(Checks, jsonAndVtuAreWritten)
{
    PolyMesh m = test::hexBlock(2);
    flip(m, 3);
    const MeshCheckResult r = runMeshChecks(m, {true, true});
    const std::string dir = ::testing::TempDir();
    writeCheckJson(r, dir + "/check.json");
    const label n = writeOffendingCellsVtu(m, r, dir + "/cells.vtu");
    EXPECT_EQ(n, 2); // owner and neighbour of the flipped face
    std::ifstream json(dir + "/check.json");
    const std::string text((std::istreambuf_iterator<char>(json)),
                           std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"facePyramids\": {\"failed\": true, \"counted\": true"),
              std::string::npos);
    EXPECT_NE(text.find("\"ok\": false"), std::string::npos);
}

// faceSkewnessAbove: the exact figure where it may be above the bound asked for, else a value
// between the exact figure and that bound; on a skewed mesh (a hex block's points displaced).
TEST(Checks, faceSkewnessAboveBoundsTheFigureOrGivesIt)
{
    for (PolyMesh (*make)() :
         {test::cubeOfSixTets, test::twoTets, +[] { return test::hexBlock(3); }})
    {
        PolyMesh m = make();
        for (std::size_t p = 0; p < m.points.size(); ++p)
            m.points[p] += Vec3{0.03 * std::sin(7.0 * p), 0.02 * std::cos(5.0 * p), 0.01 * p};
        m.clearDerived();
        (void)m.cellCentres();
        for (label f = 0; f < m.nFaces(); ++f)
        {
            const double exact = faceSkewness(m, f);
            EXPECT_EQ(faceSkewnessAbove(m, f, -1), exact) << "face " << f;
            for (double atMost : {0.0, 0.5 * exact, exact, 2 * exact, 1e300})
            {
                const double got = faceSkewnessAbove(m, f, atMost);
                EXPECT_GE(got, exact) << "face " << f;
                if (got != exact)
                {
                    EXPECT_LE(got, atMost) << "face " << f;
                }
            }
        }
    }
}

// The root-free screens: where they claim a figure is beyond a threshold it is (and on the
// right side by more than their margin they claim it), on vectors of every direction and size.
TEST(Checks, rootFreeScreensNeverClaimWrongly)
{
    label claimedCosines = 0, claimedBounds = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const double scale = std::pow(10.0, (i % 13) - 6);
        const Vec3 d{std::sin(1.1 * i), std::cos(0.7 * i), std::sin(0.3 * i + 1)};
        const Vec3 S = scale * Vec3{std::sin(1.3 * i + 2), std::cos(0.9 * i), 0.5};
        const Vec3 Cpf = 0.5 * d + 0.1 * Vec3{std::cos(2.1 * i), std::sin(1.7 * i), 0.2};
        const double cosine = nonOrthogonalityCosine(d, S);
        const double bound = skewnessBound(S, Cpf, d, 0.2);
        for (double threshold : {-0.5, 0.0, 0.2, 0.5, 0.9, 0.999, 1.0, 2.0})
        {
            if (cosineSurelyAbove(d, S, threshold))
            {
                EXPECT_GT(cosine, threshold) << i;
                ++claimedCosines;
            }
            else if (threshold > 0)
            {
                EXPECT_LE(cosine, threshold * (1 + 1e-4)) << i;
            }
            if (skewnessBoundSurelyBelow(skewnessVector(S, Cpf, d), d, 0.2, threshold))
            {
                EXPECT_LT(bound, threshold) << i;
                ++claimedBounds;
            }
            else if (threshold > 0)
            {
                EXPECT_GE(bound, threshold * (1 - 1e-4)) << i;
            }
        }
    }
    EXPECT_GT(claimedCosines, 10000);
    EXPECT_GT(claimedBounds, 10000);
}
