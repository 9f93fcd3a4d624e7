#include "../checks.hpp"
#include "mesh/orderFaces.hpp"

#include <gtest/gtest.h>

using namespace pd;

// Two unit cubes side by side given as shuffled, wrongly oriented faces.
TEST(orderFaces, ordersAndOrientsAnyFaceSet)
{
    std::vector<Vec3> pts;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) pts.push_back({double(i), double(j), double(k)});
    auto id = [](int i, int j, int k) { return static_cast<label>(i + 3 * (j + 2 * k)); };
    FaceSet set;
    auto add = [&](std::vector<label> loop, label back, label front, label patch)
    {
        set.faces.appendRow(loop.begin(), loop.end());
        set.backCell.push_back(back);
        set.frontCell.push_back(front);
        set.patch.push_back(patch);
    };
    // Patch 1 (x = 2) first, then the shared face given from cell 1 to cell 0, then the rest.
    add({id(2, 0, 0), id(2, 1, 0), id(2, 1, 1), id(2, 0, 1)}, 1, NO_INDEX, 1);
    add({id(1, 0, 0), id(1, 0, 1), id(1, 1, 1), id(1, 1, 0)}, 1, 0, NO_INDEX);
    add({id(0, 0, 0), id(0, 0, 1), id(0, 1, 1), id(0, 1, 0)}, 0, NO_INDEX, 0);
    for (int c = 0; c < 2; ++c)
    {
        add({id(c, 0, 0), id(c + 1, 0, 0), id(c + 1, 0, 1), id(c, 0, 1)}, c, NO_INDEX, 2); // y = 0
        add({id(c, 1, 0), id(c, 1, 1), id(c + 1, 1, 1), id(c + 1, 1, 0)}, c, NO_INDEX, 2); // y = 1
        add({id(c, 0, 0), id(c, 1, 0), id(c + 1, 1, 0), id(c + 1, 0, 0)}, c, NO_INDEX, 2); // z = 0
        add({id(c, 0, 1), id(c + 1, 0, 1), id(c + 1, 1, 1), id(c, 1, 1)}, c, NO_INDEX, 2); // z = 1
    }
    std::vector<Patch> patches(3);
    patches[0].name = "xmin";
    patches[1].name = "xmax";
    patches[2].name = "sides";
    const PolyMesh m = orderFaces(pts, std::move(set), patches);
    EXPECT_EQ(m.nInternalFaces(), 1);
    EXPECT_EQ(m.owner[0], 0);
    EXPECT_EQ(m.neighbour[0], 1);
    EXPECT_GT(m.faceAreas()[0].x, 0);      // now points from cell 0 to cell 1
    EXPECT_EQ(m.faces[0][0], id(1, 0, 0)); // the first vertex is kept when flipping
    ASSERT_EQ(m.patches.size(), 3u);
    EXPECT_EQ(m.patches[0].size, 1);
    EXPECT_EQ(m.patches[1].size, 1);
    EXPECT_EQ(m.patches[2].size, 8);
    EXPECT_NEAR(m.totalVolume(), 2.0, 1e-14);
    test::expectOpenFoamOrder(m);
    test::expectClosedAndOriented(m);
}
