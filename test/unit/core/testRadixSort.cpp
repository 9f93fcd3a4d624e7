#include "core/RadixSort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

using namespace pd;

namespace
{

struct Item
{
    std::uint64_t key;
    int position;
    bool operator==(const Item&) const = default;
};

} // namespace

// Keys of every width (digits of all passes used, many repeats): the order std::stable_sort gives.
TEST(radixSortBy, sortsByKeyKeepingEqualKeysInInputOrder)
{
    for (int keyBits : {1, 11, 12, 33, 63})
    {
        std::vector<Item> items;
        std::uint64_t state = 7 + static_cast<std::uint64_t>(keyBits);
        for (int i = 0; i < 5000; ++i)
        {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            const std::uint64_t mask = (1ULL << keyBits) - 1;
            items.push_back({(state >> (i % 3 == 0 ? 40 : 1)) & mask, i});
        }
        std::vector<Item> expected = items;
        std::stable_sort(expected.begin(), expected.end(),
                         [](const Item& a, const Item& b) { return a.key < b.key; });
        radixSortBy(items, keyBits, [](const Item& x) { return x.key; });
        EXPECT_EQ(items, expected) << keyBits << " bits";
    }
    std::vector<Item> one = {{5, 0}}, none;
    radixSortBy(one, 3, [](const Item& x) { return x.key; });
    radixSortBy(none, 3, [](const Item& x) { return x.key; });
    EXPECT_EQ(one.size(), 1u);
}
