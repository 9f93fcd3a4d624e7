#include "check/checks.hpp"
#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"
#include "qualityMeshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <omp.h>

using namespace pd;
using namespace pd::test;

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

namespace
{

// A 30^3 hex block (unit cube) whose interior points are pushed by up to `amplitude` / 2 of the
// spacing, each its own way (a fixed hash, no random state): enough points for parallel passes.
PolyMesh scrambledBlock(double amplitude = 0.2)
{
    constexpr int n = 30;
    PolyMesh m = test::hexBlock(n);
    const auto wobble = [amplitude](label p, int axis)
    {
        const std::uint32_t h = static_cast<std::uint32_t>(p) * 2654435761U + 40503U * axis;
        return (static_cast<double>(h % 1000) / 999.0 - 0.5) * amplitude / n;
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

// Each corner of each face: whether it turns the face's way (convex).
std::vector<bool> convexCorners(const PolyMesh& m)
{
    std::vector<bool> convex;
    for (label f = 0; f < m.nFaces(); ++f)
    {
        const auto face = m.faces[f];
        const std::size_t n = face.size();
        for (std::size_t i = 0; i < n; ++i)
        {
            const Vec3& at = m.points[face[i]];
            const Vec3 in = at - m.points[face[(i + n - 1) % n]];
            const Vec3 out = m.points[face[(i + 1) % n]] - at;
            convex.push_back(dot(cross(in, out), m.faceAreas()[f]) > 0);
        }
    }
    return convex;
}

} // namespace

// Every point moves at once and the moves round a face that got worse are taken back: after a
// step no face is above the larger of half the limit (30 deg) and its angle before plus 3 deg
// (nor above the block's worst before); no corner turns concave, every pyramid stays positive.
// The block's points pushed by up to 0.6 of the spacing, some moves cross that: without the
// taking back, face 451 ends at 39.1 deg where 37.6 are allowed.
TEST(orthogonalisePoints, makesNoFaceWorseThanAllowed)
{
    PolyMesh m = scrambledBlock(1.2);
    const std::vector<double> before = check::checkNonOrthogonality(m).cosine;
    const std::vector<bool> convexBefore = convexCorners(m);
    const RelaxReport report = orthogonalisePoints(m, pointFreedoms(m), {60, 4}, 1);
    EXPECT_GT(report.movedPoints, 10000);
    const std::vector<double> after = check::checkNonOrthogonality(m).cosine;
    const double degree = std::numbers::pi / 180;
    const double worstBefore = *std::min_element(before.begin(), before.end());
    double worstAfter = 1;
    for (label f = 0; f < m.nInternalFaces(); ++f)
    {
        const double raised = std::cos(std::acos(std::clamp(before[f], -1.0, 1.0)) + 3 * degree);
        const double allowed = std::min(std::cos(30 * degree), std::max(raised, worstBefore));
        EXPECT_GE(after[f], allowed - 1e-12) << "face " << f;
        worstAfter = std::min(worstAfter, after[f]);
    }
    EXPECT_GE(worstAfter, worstBefore - 1e-12);
    const std::vector<bool> convexAfter = convexCorners(m);
    ASSERT_EQ(convexAfter.size(), convexBefore.size());
    for (std::size_t k = 0; k < convexBefore.size(); ++k)
        EXPECT_TRUE(!convexBefore[k] || convexAfter[k]) << "corner " << k;
    EXPECT_EQ(check::checkFacePyramids(m).nErrors, 0);
}

// The same points on one thread as on two (each point's move reads only the geometry before
// the step, and the moves taken back are chosen in face order), the average lower, the volume
// exact.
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
