#include "../meshes.hpp"
#include "check/checks.hpp"
#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <omp.h>

using namespace pd;

namespace
{

// A 2x2x2 hex block (unit cube) with the point at `from` moved to `to`: the faces around it
// turn oblique and the cells around it fail a tight non-orthogonality limit, still valid.
PolyMesh blockWithPushedPoint(const Vec3& from, const Vec3& to)
{
    PolyMesh m = test::hexBlock(2);
    for (Vec3& x : m.points)
        if (x == from) x = to;
    m.releaseDerived();
    return m;
}

PolyMesh blockWithPushedCentre()
{
    return blockWithPushedPoint({0.5, 0.5, 0.5}, {0.7, 0.65, 0.6});
}

// checkMesh's average non-orthogonality.
double averageNonOrthogonality(const PolyMesh& m)
{
    return check::checkNonOrthogonality(m).averageDegrees;
}

label countOf(const PointFreedoms& freedom, PointFreedom::Kind kind)
{
    label n = 0;
    for (label p = 0; p < freedom.size(); ++p) n += freedom.kind(p) == kind ? 1 : 0;
    return n;
}

// Whether a point of the unit cube's surface is still on every face of the cube it was on.
bool onTheSameCubeFaces(const Vec3& before, const Vec3& after)
{
    for (int k = 0; k < 3; ++k)
        if ((before[k] == 0 || before[k] == 1) && !(after[k] == before[k])) return false;
    return true;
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

// The pushed centre goes back toward the point equidistant from the eight cells' centres
// (the block's centre, where every face is orthogonal): the average non-orthogonality falls,
// the worst too, and the fixed points, with them the volume, stay.
TEST(orthogonalisePoints, movesTheFreePointTowardOrthogonalFaces)
{
    PolyMesh m = blockWithPushedCentre();
    PointFreedoms freedom = pointFreedoms(m);
    for (label p = 0; p < freedom.size(); ++p)
        if (freedom.kind(p) != PointFreedom::free) freedom.fix(p);
    const std::vector<Vec3> before = m.points;
    const double averageBefore = averageNonOrthogonality(m);
    const double worstBefore = assessCells(m, {}).maxNonOrthogonality;

    const RelaxReport report = orthogonalisePoints(m, freedom, {}, 4);
    EXPECT_EQ(report.movedPoints, 1);
    EXPECT_EQ(report.movedSurfacePoints, 0);
    EXPECT_LT(averageNonOrthogonality(m), 0.5 * averageBefore);
    EXPECT_LT(assessCells(m, {}).maxNonOrthogonality, worstBefore);
    for (label p = 0; p < m.nPoints(); ++p)
        if (freedom[p].kind == PointFreedom::fixed)
        {
            EXPECT_TRUE(m.points[p] == before[p]) << "point " << p;
        }
    EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
}

// A boundary point pushed across its face comes back within it, on the same cube faces.
TEST(orthogonalisePoints, movesABoundaryPointWithinItsFace)
{
    PolyMesh m = blockWithPushedPoint({0.5, 0.5, 0}, {0.7, 0.62, 0});
    const std::vector<Vec3> before = m.points;
    const double averageBefore = averageNonOrthogonality(m);

    const RelaxReport report = orthogonalisePoints(m, pointFreedoms(m), {}, 4);
    EXPECT_GE(report.movedSurfacePoints, 1);
    EXPECT_LT(averageNonOrthogonality(m), averageBefore);
    EXPECT_EQ(assessCells(m, {}).nBad, 0);
    for (label p = 0; p < m.nPoints(); ++p)
        EXPECT_TRUE(onTheSameCubeFaces(before[p], m.points[p])) << "point " << p;
    EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
}

// Orthogonal already: nothing moves.
TEST(orthogonalisePoints, leavesAnOrthogonalMeshAlone)
{
    PolyMesh m = test::hexBlock(3);
    const std::vector<Vec3> before = m.points;
    EXPECT_EQ(orthogonalisePoints(m, pointFreedoms(m), {}, 2).movedPoints, 0);
    EXPECT_TRUE(m.points == before);
}

// A 30^3 hex block (unit cube) whose interior points are pushed by up to a tenth of the spacing,
// each its own way (a fixed hash, no random state): enough points that the sweep moves the two
// halves of the block on two threads at once, where there are two.
PolyMesh scrambledBlock()
{
    constexpr int n = 30;
    PolyMesh m = test::hexBlock(n);
    const auto wobble = [](label p, int axis)
    {
        const std::uint32_t h = static_cast<std::uint32_t>(p) * 2654435761U + 40503U * axis;
        return (static_cast<double>(h % 1000) / 999.0 - 0.5) * 0.2 / n;
    };
    for (label p = 0; p < m.nPoints(); ++p)
    {
        Vec3& x = m.points[p];
        const bool inside = x.x > 1e-9 && x.x < 1 - 1e-9 && x.y > 1e-9 && x.y < 1 - 1e-9 &&
                            x.z > 1e-9 && x.z < 1 - 1e-9;
        if (inside) x += Vec3{wobble(p, 0), wobble(p, 1), wobble(p, 2)};
    }
    m.releaseDerived();
    return m;
}

// The same points on one thread as on two (the halves' groups share no cell and no face), the
// average lower, the volume exact.
TEST(orthogonalisePoints, sameOnOneThreadAsOnTwo)
{
    const int threadsBefore = omp_get_max_threads();
    std::vector<Vec3> moved[2];
    double average[2] = {0, 0};
    const PolyMesh start = scrambledBlock();
    const double averageBefore = averageNonOrthogonality(start);
    for (int threads : {1, 2})
    {
        omp_set_num_threads(threads);
        PolyMesh m = start.copyWithoutCaches();
        const RelaxReport report = orthogonalisePoints(m, pointFreedoms(m), {60, 4}, 1);
        EXPECT_GT(report.movedPoints, 10000);
        moved[threads - 1] = m.points;
        average[threads - 1] = averageNonOrthogonality(m);
        EXPECT_NEAR(m.totalVolume(), 1, 1e-12);
    }
    omp_set_num_threads(threadsBefore);
    EXPECT_TRUE(moved[0] == moved[1]);
    EXPECT_LT(average[1], 0.8 * averageBefore);
}
