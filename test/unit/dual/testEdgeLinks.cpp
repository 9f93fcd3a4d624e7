#include "../meshes.hpp"
#include "dual/EdgeLinks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

using namespace pd;

namespace
{

// Each edge's links as a sorted list (rows come in no particular order).
std::vector<std::vector<std::pair<label, label>>> sortedRows(const EdgeLinks& links)
{
    std::vector<std::vector<std::pair<label, label>>> rows(links.offsets.size() - 1);
    for (std::size_t e = 0; e + 1 < links.offsets.size(); ++e)
    {
        for (label s = links.offsets[e]; s < links.offsets[e + 1]; ++s)
            rows[e].push_back({links.links[s].before, links.links[s].after});
        std::sort(rows[e].begin(), rows[e].end());
    }
    return rows;
}

// Each edge's links as they come.
std::vector<std::vector<std::pair<label, label>>> rows(const EdgeLinks& links)
{
    std::vector<std::vector<std::pair<label, label>>> out(links.offsets.size() - 1);
    for (std::size_t e = 0; e + 1 < links.offsets.size(); ++e)
        for (label s = links.offsets[e]; s < links.offsets[e + 1]; ++s)
            out[e].push_back({links.links[s].before, links.links[s].after});
    return out;
}

} // namespace

// Either way each row lists its edge's faces in face order (the edges' pass groups each
// point's sides by upper point without reordering a group).
TEST(EdgeLinks, rowsInFaceOrderEitherWay)
{
    for (int shape = 0; shape < 2; ++shape)
    {
        auto make = [&] { return shape == 0 ? test::hexBlock(3) : test::cubeOfSixTets(); };
        const PolyMesh fresh = make();
        const EdgeLinks together = buildEdgeLinks(fresh);
        const PolyMesh built = make();
        built.faceEdges();
        EXPECT_EQ(rows(together), rows(buildEdgeLinks(built))) << "shape " << shape;
    }
}

// Built with the edges (one sort) or from a built faceEdges: the same edges and links, and
// every link is the right-hand crossing of a face of that edge.
TEST(EdgeLinks, withTheEdgesOrFromFaceEdgesAgree)
{
    const PolyMesh fresh = test::hexBlock(2);
    const EdgeLinks together = buildEdgeLinks(fresh); // primes fresh's edges
    const PolyMesh built = test::hexBlock(2);
    built.faceEdges();
    const EdgeLinks apart = buildEdgeLinks(built);
    EXPECT_EQ(fresh.edges(), built.edges());
    EXPECT_EQ(together.offsets, apart.offsets);
    EXPECT_EQ(sortedRows(together), sortedRows(apart));

    const label nInternal = built.nInternalFaces();
    const auto& edges = built.edges();
    for (std::size_t e = 0; e < edges.size(); ++e)
    {
        const auto faces = built.edgeFaces()[static_cast<label>(e)];
        ASSERT_EQ(static_cast<std::size_t>(apart.offsets[e + 1] - apart.offsets[e]), faces.size());
        std::vector<std::pair<label, label>> expected;
        for (label f : faces)
        {
            const auto loop = built.faces[f];
            const std::size_t i = static_cast<std::size_t>(
                std::find(loop.begin(), loop.end(), edges[e].start) - loop.begin());
            const bool along = loop[(i + 1) % loop.size()] == edges[e].end;
            const label front = f < nInternal ? built.neighbour[f] : outsideCode(f - nInternal);
            expected.push_back(along ? std::pair{built.owner[f], front}
                                     : std::pair{front, built.owner[f]});
        }
        std::sort(expected.begin(), expected.end());
        EXPECT_EQ(sortedRows(apart)[e], expected) << "edge " << e;
    }
}
