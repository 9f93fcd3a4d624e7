#include "../meshes.hpp"
#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{

// A 2x2x2 hex block (unit cube) whose one interior point, the centre, is pushed towards a
// corner: the faces around it turn oblique, the eight cells fail a tight non-orthogonality
// limit, and the cells stay valid.
PolyMesh blockWithPushedCentre()
{
    PolyMesh m = test::hexBlock(2);
    for (Vec3& x : m.points)
        if (x.x == 0.5 && x.y == 0.5 && x.z == 0.5) x = Vec3{0.7, 0.65, 0.6};
    m.releaseDerived();
    return m;
}

} // namespace

// The free centre moves back to where the faces are orthogonal again; the boundary points,
// and with them the volume, do not move.
TEST(relaxFailingCells, movesTheFreePointUntilTheCellsPass)
{
    const QualityLimits tight{10, 4};
    PolyMesh m = blockWithPushedCentre();
    const std::vector<std::uint8_t> fixed = pointsOnBoundaryAndZones(m);
    EXPECT_EQ(std::count(fixed.begin(), fixed.end(), 0), 1); // only the centre is free
    const std::vector<Vec3> before = m.points;
    ASSERT_GT(assessCells(m, tight).nBad, 0);

    const RelaxReport report = relaxFailingCells(m, fixed, tight);
    EXPECT_EQ(report.movedPoints, 1);
    const CellQuality after = assessCells(m, tight);
    EXPECT_EQ(after.nBad, 0);
    EXPECT_LT(after.maxNonOrthogonality, 10);
    for (label p = 0; p < m.nPoints(); ++p)
    {
        if (fixed[p])
        {
            EXPECT_TRUE(m.points[p] == before[p]) << "point " << p;
        }
    }
    EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
}

// Nothing fails: nothing moves.
TEST(relaxFailingCells, leavesAPassingMeshAlone)
{
    PolyMesh m = blockWithPushedCentre();
    const std::vector<Vec3> before = m.points;
    const RelaxReport report = relaxFailingCells(m, pointsOnBoundaryAndZones(m), {});
    EXPECT_EQ(report.movedPoints, 0);
    EXPECT_TRUE(m.points == before);
}

// Points of a faceZone stay, like the boundary's.
TEST(relaxFailingCells, keepsTheFaceZonesPoints)
{
    PolyMesh m = blockWithPushedCentre();
    Zone zone;
    for (label f = 0; f < m.nInternalFaces(); ++f)
        for (label p : m.faces[f])
            if (m.points[p].x == 0.7) zone.labels.push_back(f);
    zone.labels.erase(std::unique(zone.labels.begin(), zone.labels.end()), zone.labels.end());
    zone.flipMap.assign(zone.labels.size(), false);
    m.faceZones.push_back(zone);
    const std::vector<std::uint8_t> fixed = pointsOnBoundaryAndZones(m);
    EXPECT_EQ(std::count(fixed.begin(), fixed.end(), 0), 0);
    EXPECT_EQ(relaxFailingCells(m, fixed, {10, 4}).movedPoints, 0);
}
