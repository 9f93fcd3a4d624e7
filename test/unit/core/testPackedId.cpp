// The packed ids' codes: what each packs is what it unpacks, and the codes keep their orders.
#include "core/PackedId.hpp"

#include <gtest/gtest.h>

using namespace pd;

namespace
{
using TestCode = NegativeCode<struct TestTag>;
}

// A negative code stays clear of indices and of NO_INDEX, and comes back as its index.
TEST(PackedId, negativeCodeRoundTrips)
{
    for (label i : {0, 1, 7, 1000000})
    {
        const label code = TestCode{i}.code();
        EXPECT_LE(code, -2);
        EXPECT_TRUE(TestCode::holds(code));
        EXPECT_EQ(TestCode::of(code).index, i);
    }
    EXPECT_FALSE(TestCode::holds(NO_INDEX));
    EXPECT_FALSE(TestCode::holds(0));
    EXPECT_GT(TestCode{1}.code(), TestCode{2}.code()); // higher index, lower code
}

// Cell faces sort by cell, then local face.
TEST(PackedId, cellFaceSortsByCellThenFace)
{
    const CellFace a = CellFace::of(3, 5);
    EXPECT_EQ(a.cell(), 3);
    EXPECT_EQ(a.face(), 5);
    EXPECT_LT(CellFace::of(2, 7).code, CellFace::of(3, 0).code);
    EXPECT_LT(CellFace::of(3, 0).code, CellFace::of(3, 1).code);
}

// An oriented index keeps the index and its reversal.
TEST(PackedId, orientedIndexRoundTrips)
{
    for (label i : {0, 1, 42})
        for (bool reversed : {false, true})
        {
            const OrientedIndex x = OrientedIndex::of(i, reversed);
            EXPECT_EQ(x.index(), i);
            EXPECT_EQ(x.reversed(), reversed);
        }
}
