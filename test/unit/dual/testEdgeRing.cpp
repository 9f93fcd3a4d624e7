// The edge-ring walk on hand-made rings of links (no mesh): closed rings, boundary chains in
// the order of their boundary faces, open fans.
#include "dual/EdgeRing.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace pd;
using namespace pd::assembly;

namespace
{

struct TestRing
{
    std::vector<EdgeLink> links;
    int size() const { return static_cast<int>(links.size()); }
    label before(int j) const { return links[j].before; }
    label after(int j) const { return links[j].after; }
};

// The cells a fan from `start` enters (outside codes included), and how it ended.
std::pair<std::vector<label>, FanEnd> fanFrom(const TestRing& ring, int start)
{
    std::vector<label> cells;
    const FanEnd end = walkFan(ring, start, [&](int j) { cells.push_back(ring.after(j)); });
    return {cells, end};
}

} // namespace

// Four cells round an internal edge, links listed out of order: the walk follows the cells.
TEST(EdgeRing, closedRingFollowsTheCells)
{
    const TestRing ring{{{2, 3}, {0, 1}, {3, 0}, {1, 2}}};
    const auto [cells, end] = fanFrom(ring, 1);
    EXPECT_EQ(end, FanEnd::closed);
    EXPECT_EQ(cells, (std::vector<label>{1, 2, 3, 0}));
}

// A boundary edge with two fans (boundary faces 0..3 as outside codes): each chain from the
// outside to the outside, the chains in the order of their entry faces.
TEST(EdgeRing, boundaryChainsInTheOrderOfTheirFaces)
{
    const TestRing ring{{{outsideCode(3), 7},
                         {7, outsideCode(2)},
                         {outsideCode(0), 5},
                         {5, 6},
                         {6, outsideCode(1)}}};
    std::vector<int> starts;
    chainStarts(ring, starts);
    EXPECT_EQ(starts, (std::vector<int>{2, 0}));
    const auto [first, firstEnd] = fanFrom(ring, starts[0]);
    EXPECT_EQ(firstEnd, FanEnd::boundary);
    EXPECT_EQ(first, (std::vector<label>{5, 6, outsideCode(1)}));
    const auto [second, secondEnd] = fanFrom(ring, starts[1]);
    EXPECT_EQ(secondEnd, FanEnd::boundary);
    EXPECT_EQ(second, (std::vector<label>{7, outsideCode(2)}));
}

// A cell with no link out of it: the fan is open; a ring that never comes back to its start
// (a cell left twice) is open too.
TEST(EdgeRing, missingLinkLeavesTheFanOpen)
{
    const TestRing ring{{{0, 1}, {1, 2}, {3, 0}}};
    EXPECT_EQ(fanFrom(ring, 0).second, FanEnd::open);
    EXPECT_EQ(leavingLink(ring, 3), 2);
    const TestRing loopsBack{{{0, 1}, {1, 2}, {2, 1}}};
    EXPECT_EQ(fanFrom(loopsBack, 0).second, FanEnd::open);
}
