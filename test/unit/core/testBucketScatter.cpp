#include "core/BucketScatter.hpp"

#include <gtest/gtest.h>

using namespace pd;

// Items land in their buckets, in source order within each bucket, for any number of sources
// (fewer than the chunks, or many).
TEST(BucketScatter, bucketsInSourceOrder)
{
    for (label nSources : {0, 3, 1000})
    {
        const label nBuckets = 7;
        std::vector<label> start;
        RawVector<std::pair<label, label>> items; // (source, k)
        bucketScatter<std::pair<label, label>>(
            nBuckets, nSources,
            [&](label s, auto&& emit)
            {
                for (label k = 0; k < s % 3; ++k) emit((s * 5 + k) % nBuckets, std::pair{s, k});
            },
            start, items);
        ASSERT_EQ(start.size(), static_cast<std::size_t>(nBuckets + 1));
        label expected = 0;
        for (label s = 0; s < nSources; ++s) expected += s % 3;
        ASSERT_EQ(start.back(), expected);
        ASSERT_EQ(items.size(), static_cast<std::size_t>(expected));
        for (label b = 0; b < nBuckets; ++b)
            for (label i = start[b]; i < start[b + 1]; ++i)
            {
                const auto [s, k] = items[i];
                EXPECT_EQ((s * 5 + k) % nBuckets, b);
                if (i > start[b])
                {
                    EXPECT_LT(items[i - 1], items[i]); // source order, then emit order
                }
            }
    }
}
