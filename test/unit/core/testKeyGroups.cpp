#include "core/KeyGroups.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace pd;

namespace
{

// The items' places as KeyGroups gives them: items[i] goes to place[i].
std::vector<label> places(KeyGroups& groups, const std::vector<label>& keys)
{
    groups.count(static_cast<label>(keys.size()), [&](label i) { return keys[i]; });
    std::vector<label> place;
    for (label key : keys) place.push_back(groups.take(key));
    return place;
}

} // namespace

// Groups in ascending key order, each in the items' order: what a stable sort by key gives.
TEST(KeyGroups, groupsAscendingEachInItemOrder)
{
    KeyGroups groups(10);
    const std::vector<label> keys = {7, 2, 7, 9, 2, 2, 0};
    EXPECT_EQ(places(groups, keys), (std::vector<label>{4, 1, 5, 6, 2, 3, 0}));
    EXPECT_EQ(groups.size(), 4);
}

// Reused bucket after bucket: the markers of one run do not leak into the next.
TEST(KeyGroups, reusedAcrossRuns)
{
    KeyGroups groups(6);
    for (const std::vector<label>& keys :
         {std::vector<label>{5, 1, 5}, {1, 3}, {}, {4, 4, 0, 5, 1}, {2}})
    {
        std::vector<label> order(keys.size());
        const std::vector<label> place = places(groups, keys);
        for (std::size_t i = 0; i < keys.size(); ++i) order[place[i]] = static_cast<label>(i);
        std::vector<label> expected(keys.size());
        for (std::size_t i = 0; i < keys.size(); ++i) expected[i] = static_cast<label>(i);
        std::stable_sort(expected.begin(), expected.end(),
                         [&](label a, label b) { return keys[a] < keys[b]; });
        EXPECT_EQ(order, expected);
        std::vector<label> distinct = keys;
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        EXPECT_EQ(groups.size(), static_cast<label>(distinct.size()));
    }
}
