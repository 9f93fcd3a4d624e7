#include "../meshes.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace pd;

// The boundary-only relations equal the boundary rows of the full ones.
TEST(BoundaryAddressing, boundaryFaceEdgesAndPointFacesMatchTheFullRelations)
{
    for (const PolyMesh& m : {test::cubeOfSixTets(), test::hexBlock(3)})
    {
        const label nInternal = m.nInternalFaces();
        const labelCompactList bfe =
            buildBoundaryFaceEdges(m.faces, nInternal, m.edges(), m.nPoints());
        ASSERT_EQ(bfe.size(), m.nBoundaryFaces());
        for (label f = nInternal; f < m.nFaces(); ++f)
        {
            const auto expected = m.faceEdges()[f];
            const auto got = bfe[f - nInternal];
            ASSERT_TRUE(std::equal(expected.begin(), expected.end(), got.begin(), got.end()))
                << "face " << f;
        }
        const labelCompactList bpf = invertCompactList(m.faces, m.nPoints(), nInternal, m.nFaces());
        for (label p = 0; p < m.nPoints(); ++p)
        {
            std::vector<label> expected;
            for (label f : m.pointFaces()[p])
                if (f >= nInternal) expected.push_back(f);
            const auto got = bpf[p];
            EXPECT_TRUE(std::equal(expected.begin(), expected.end(), got.begin(), got.end()))
                << "point " << p;
        }
    }
}

// Cells made from element shapes come with their points: the primed cache is what the faces give.
TEST(BoundaryAddressing, primedCellPointsEqualTheBuiltOnes)
{
    const PolyMesh m = test::hexBlock(2); // made from shapes: cellPoints primed
    const labelCompactList built = buildCellPoints(m.cellFaces(), m.faces, m.nPoints());
    EXPECT_EQ(m.cellPoints(), built);
}

// The same for tets (sorted by a network of compare-exchanges, not std::sort), whatever the
// order the elements list their vertices in.
TEST(BoundaryAddressing, primedCellPointsOfTetsEqualTheBuiltOnes)
{
    for (const PolyMesh& m : {test::cubeOfSixTets(), test::twoTets(), test::oneTet()})
    {
        const labelCompactList built = buildCellPoints(m.cellFaces(), m.faces, m.nPoints());
        EXPECT_EQ(m.cellPoints(), built);
    }
}

// The inversion for a few points only (the quality stage's candidates) holds the same rows as
// the whole inversion's, in the order the points were given.
TEST(BoundaryAddressing, inversionForSomePointsIsTheWholeOnesRows)
{
    const PolyMesh m = test::hexBlock(2);
    const std::vector<label> some = {13, 0, 26, 4};
    std::vector<label> rowOfPoint(m.nPoints(), NO_INDEX);
    for (std::size_t i = 0; i < some.size(); ++i) rowOfPoint[some[i]] = static_cast<label>(i);
    const labelCompactList facesOfSome =
        invertCompactListFor(m.faces, rowOfPoint, static_cast<label>(some.size()));
    ASSERT_EQ(facesOfSome.size(), static_cast<label>(some.size()));
    for (std::size_t i = 0; i < some.size(); ++i)
    {
        const auto expected = m.pointFaces()[some[i]];
        const auto got = facesOfSome[static_cast<label>(i)];
        EXPECT_FALSE(got.empty());
        EXPECT_TRUE(std::equal(expected.begin(), expected.end(), got.begin(), got.end()))
            << "point " << some[i];
    }
}
