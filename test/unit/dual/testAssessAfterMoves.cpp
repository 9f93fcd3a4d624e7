#include "dual/DualQuality.hpp"
#include "mesh/PolyMesh.hpp"
#include "qualityMeshes.hpp"

#include <gtest/gtest.h>

using namespace pd;
using namespace pd::test;

namespace
{

// The block with its pushed centre relaxed toward a tight limit by the quality stage's
// relaxation, watched from `angleFrom` and `skewnessFrom`.
FaceWatch relaxWatched(PolyMesh& m, double angleFrom, double skewnessFrom)
{
    const QualityLimits repair{70, 4};
    FaceWatch watch(repair, angleFrom, skewnessFrom);
    PointFreedoms freedom = interiorPointFreedoms(m);
    const RelaxReport report = relaxFailingCells(m, freedom, QualityLimits{10, 4}, 4, true,
                                                 CompassStep::firstBetter, &watch);
    EXPECT_EQ(report.movedPoints, 1);
    return watch;
}

} // namespace

// After the moves, the watch's figures with the changed faces assessed again are assessCells'
// bit for bit.
TEST(assessAfterMoves, equalsTheWholeAssessment)
{
    PolyMesh m = blockWithPushedCentre();
    const CellQuality before = assessCells(m, {});
    const FaceWatch watch = relaxWatched(m, 0, 0);
    EXPECT_TRUE(watch.allPassed);
    // Every cell of the block uses its centre: all 36 faces changed.
    EXPECT_EQ(watch.changedFaces.size(), 36u);
    const std::optional<CellQuality> after = assessAfterMoves(m, watch);
    ASSERT_TRUE(after.has_value());
    const CellQuality whole = assessCells(m, {});
    EXPECT_EQ(after->nBad, whole.nBad);
    EXPECT_EQ(after->maxNonOrthogonality, whole.maxNonOrthogonality);
    EXPECT_EQ(after->maxSkewness, whole.maxSkewness);
    EXPECT_LT(whole.maxNonOrthogonality, before.maxNonOrthogonality);
}

// Where the worst face after the moves is below what the watch kept, the watch cannot tell
// it: nothing, and the caller assesses the whole mesh.
TEST(assessAfterMoves, nothingWhereTheWorstIsNoLongerWatched)
{
    PolyMesh m = blockWithPushedCentre();
    const FaceWatch watch = relaxWatched(m, 15, 0);
    ASSERT_LT(assessCells(m, {}).maxNonOrthogonality, 15);
    EXPECT_FALSE(assessAfterMoves(m, watch).has_value());
}

// A cell that failed before the moves: the watch says so, and gives nothing.
TEST(assessAfterMoves, nothingWhereACellFailedBefore)
{
    PolyMesh m = blockWithPushedCentre();
    FaceWatch watch = relaxWatched(m, 0, 0);
    watch.noteCell(-1);
    EXPECT_FALSE(watch.allPassed);
    EXPECT_FALSE(assessAfterMoves(m, watch).has_value());
}
