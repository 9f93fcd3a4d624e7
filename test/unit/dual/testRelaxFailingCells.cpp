#include "check/checks.hpp"
#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"
#include "qualityMeshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <omp.h>

using namespace pd;
using namespace pd::test;

namespace
{

label countOf(const PointFreedoms& freedom, PointFreedom::Kind kind)
{
    label n = 0;
    for (label p = 0; p < freedom.size(); ++p) n += freedom.kind(p) == kind ? 1 : 0;
    return n;
}

} // namespace

// The block's interior point is free, its face centres move in their face, its edge
// midpoints along their edge, its corners not at all.
TEST(pointFreedoms, ofAHexBlock)
{
    const PolyMesh m = test::hexBlock(2);
    const PointFreedoms freedom = pointFreedoms(m);
    EXPECT_EQ(countOf(freedom, PointFreedom::free), 1);
    EXPECT_EQ(countOf(freedom, PointFreedom::inPlane), 6);
    EXPECT_EQ(countOf(freedom, PointFreedom::alongLine), 12);
    EXPECT_EQ(countOf(freedom, PointFreedom::fixed), 8);
    for (label p = 0; p < m.nPoints(); ++p)
    {
        const Vec3& x = m.points[p];
        const int onFaces = (x.x != 0.5) + (x.y != 0.5) + (x.z != 0.5);
        if (onFaces == 1 || onFaces == 2)
        {
            // The plane's normal, or the line's direction: along the one axis where the point is
            // off (normal) or on (line) the cube's mid-plane.
            const int k = onFaces == 1 ? (x.x != 0.5   ? 0
                                          : x.y != 0.5 ? 1
                                                       : 2)
                                       : (x.x == 0.5   ? 0
                                          : x.y == 0.5 ? 1
                                                       : 2);
            EXPECT_NEAR(std::abs(freedom[p].axis[k]), 1, 1e-12) << "point " << p;
        }
    }
}

// Without the surfaces' analysis: the block's interior point is free, every point of a
// boundary face fixed.
TEST(interiorPointFreedoms, ofAHexBlock)
{
    const PolyMesh m = test::hexBlock(2);
    const PointFreedoms freedom = interiorPointFreedoms(m);
    EXPECT_EQ(countOf(freedom, PointFreedom::free), 1);
    EXPECT_EQ(countOf(freedom, PointFreedom::fixed), 26);
}

// A faceZone's points on it keep to it as the boundary's do; the points of its rim inside the
// volume (a free edge) stay, or the surface would change.
TEST(pointFreedoms, pinsTheRimOfAnInternalSurface)
{
    PolyMesh m = test::hexBlock(3);
    Zone zone;
    for (label f = 0; f < m.nInternalFaces(); ++f)
    {
        const auto face = m.faces[f];
        const bool inside = std::all_of(face.begin(), face.end(),
                                        [&](label p)
                                        {
                                            const Vec3& x = m.points[p];
                                            return x.x > 0.1 && x.x < 0.9 && x.y > 0.1 &&
                                                   x.y < 0.9 && x.z > 0.1 && x.z < 0.9;
                                        });
        if (inside && zone.labels.empty()) zone.labels.push_back(f);
    }
    ASSERT_EQ(zone.labels.size(), 1u);
    zone.flipMap.assign(1, false);
    m.faceZones.push_back(zone);
    const PointFreedoms freedom = pointFreedoms(m);
    for (label p : m.faces[zone.labels[0]])
        EXPECT_EQ(freedom[p].kind, PointFreedom::fixed) << "point " << p;
    EXPECT_EQ(countOf(freedom, PointFreedom::free), 8 - 4);
}

// The free centre moves back to where the faces are orthogonal again; the points kept fixed,
// and with them the volume, do not move.
TEST(relaxFailingCells, movesTheFreePointUntilTheCellsPass)
{
    const QualityLimits tight{10, 4};
    PolyMesh m = blockWithPushedCentre();
    PointFreedoms freedom = pointFreedoms(m);
    for (label p = 0; p < freedom.size(); ++p)
        if (freedom.kind(p) != PointFreedom::free) freedom.fix(p);
    const std::vector<Vec3> before = m.points;
    ASSERT_GT(assessCells(m, tight).nBad, 0);

    const RelaxReport report = relaxFailingCells(m, freedom, tight);
    EXPECT_EQ(report.movedPoints, 1);
    EXPECT_EQ(report.movedSurfacePoints, 0);
    const CellQuality after = assessCells(m, tight);
    EXPECT_EQ(after.nBad, 0);
    EXPECT_LT(after.maxNonOrthogonality, 10);
    for (label p = 0; p < m.nPoints(); ++p)
        if (freedom[p].kind == PointFreedom::fixed)
        {
            EXPECT_TRUE(m.points[p] == before[p]) << "point " << p;
        }
    EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
}

// A boundary point pushed across its face moves back within it: every surface point stays on
// the cube's faces it was on, and the volume stays exact.
TEST(relaxFailingCells, movesABoundaryPointWithinItsFace)
{
    const QualityLimits tight{10, 4};
    PolyMesh m = blockWithPushedPoint({0.5, 0.5, 0}, {0.7, 0.62, 0});
    const PointFreedoms freedom = pointFreedoms(m);
    ASSERT_GT(assessCells(m, tight).nBad, 0);
    const std::vector<Vec3> before = m.points;

    const RelaxReport report = relaxFailingCells(m, freedom, tight);
    EXPECT_GE(report.movedSurfacePoints, 1);
    EXPECT_EQ(assessCells(m, tight).nBad, 0);
    for (label p = 0; p < m.nPoints(); ++p)
        EXPECT_TRUE(onTheSameCubeFaces(before[p], m.points[p])) << "point " << p;
    EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
}

// Nothing fails: nothing moves.
TEST(relaxFailingCells, leavesAPassingMeshAlone)
{
    PolyMesh m = blockWithPushedCentre();
    const std::vector<Vec3> before = m.points;
    const RelaxReport report = relaxFailingCells(m, pointFreedoms(m), {});
    EXPECT_EQ(report.movedPoints, 0);
    EXPECT_TRUE(m.points == before);
}

// A faceZone through the centre in three planes pins it, and with the boundary every point of
// the block: nothing can move.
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
    const PointFreedoms freedom = pointFreedoms(m);
    EXPECT_EQ(countOf(freedom, PointFreedom::fixed), m.nPoints());
    EXPECT_EQ(relaxFailingCells(m, freedom, {10, 4}).movedPoints, 0);
}
