// worstNonOrthogonalFace and sharedFacesBound on a 2 x 2 x 2 hex block whose hexes are joined
// into two cells that meet on a crease, as two pieces of one point's dual cell meet on either
// side of a bent interface.
#include "../meshes.hpp"
#include "check/checks.hpp"
#include "check/meshCheckReport.hpp"
#include "mesh/orderFaces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pd;
using namespace pd::check;

namespace
{

// The block's hexes joined: hex c becomes cell cellOf[c]; the faces inside a joined cell go.
PolyMesh joined(const PolyMesh& block, const std::vector<label>& cellOf)
{
    FaceSet set;
    for (label f = 0; f < block.nFaces(); ++f)
    {
        const label back = cellOf[block.owner[f]];
        const label front = f < block.nInternalFaces() ? cellOf[block.neighbour[f]] : NO_INDEX;
        if (back == front) continue;
        const auto face = block.faces[f];
        set.faces.appendRow(face.begin(), face.end());
        set.backCell.push_back(back);
        set.frontCell.push_back(front);
        set.patch.push_back(f < block.nInternalFaces() ? 0 : block.patchOfFace(f));
    }
    std::vector<Patch> patches = block.patches;
    return orderFaces(block.points, std::move(set), std::move(patches));
}

// Cell 0: the block's hexes whose centres have x, y (and z, with `corner`) above 1/2; cell 1:
// the others.
PolyMesh creased(bool corner)
{
    const PolyMesh block = test::hexBlock(2);
    std::vector<label> cellOf(block.nCells());
    for (label c = 0; c < block.nCells(); ++c)
    {
        const Vec3& x = block.cellCentres()[c];
        cellOf[c] = x.x > 0.5 && x.y > 0.5 && (!corner || x.z > 0.5) ? 0 : 1;
    }
    return joined(block, cellOf);
}

} // namespace

TEST(WorstFace, blockIsOrthogonal)
{
    const PolyMesh m = test::hexBlock(2);
    const WorstFace worst = worstNonOrthogonalFace(m);
    ASSERT_NE(worst.face, NO_INDEX);
    EXPECT_NEAR(worst.degrees, 0, 1e-6);
    const SharedFacesBound bound = sharedFacesBound(m, worst.face);
    EXPECT_EQ(bound.faces, std::vector<label>{worst.face});
    EXPECT_EQ(bound.degrees, 0);
}

TEST(WorstFace, creaseBoundsTheFacesAtHalfItsAngle)
{
    // A column of two hexes against the L of the other six: four faces on two planes at right
    // angles, the line between the centres (3/4, 3/4) and (5/12, 5/12) at 45 deg to both.
    const PolyMesh m = creased(false);
    ASSERT_EQ(m.nCells(), 2);
    ASSERT_EQ(m.nInternalFaces(), 4);
    const WorstFace worst = worstNonOrthogonalFace(m);
    EXPECT_NEAR(worst.degrees, 45, 1e-9);
    const SharedFacesBound bound = sharedFacesBound(m, worst.face);
    EXPECT_EQ(bound.faces, (std::vector<label>{0, 1, 2, 3}));
    EXPECT_NEAR(bound.degrees, 45, 1e-9);
}

TEST(WorstFace, cornerOfThreePlanesBoundsTheFacesAt54Deg)
{
    // One hex against the other seven: three faces at right angles to each other, the centres
    // on the diagonal, every face at acos(1/sqrt 3) to it; no line between the cells does better.
    const PolyMesh m = creased(true);
    ASSERT_EQ(m.nInternalFaces(), 3);
    const double expected = std::acos(1 / std::sqrt(3.0)) * 180 / std::numbers::pi;
    const WorstFace worst = worstNonOrthogonalFace(m);
    EXPECT_NEAR(worst.degrees, expected, 1e-9);
    const SharedFacesBound bound = sharedFacesBound(m, worst.face);
    EXPECT_EQ(bound.faces.size(), 3u);
    EXPECT_NEAR(bound.degrees, expected, 1e-9);
}

TEST(WorstFace, boundaryFaceHasNoBound)
{
    const PolyMesh m = test::hexBlock(2);
    EXPECT_TRUE(sharedFacesBound(m, m.nFaces() - 1).faces.empty());
}

TEST(WorstFace, checkPolyMeshNamesTheCrease)
{
    const MeshCheckResult r = runMeshChecks(creased(true), {});
    EXPECT_NE(r.text.find("Worst non-orthogonal face"), std::string::npos) << r.text;
    EXPECT_NE(r.text.find("one of 3 faces between cells 0 and 1, at least 54.73"),
              std::string::npos)
        << r.text;
    // Informative only: the crease fails no check.
    EXPECT_EQ(r.nFailedChecks, 0);
}
