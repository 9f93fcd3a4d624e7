#include "../meshes.hpp"
#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

#include <omp.h>

using namespace pd;

namespace
{

// The inversion by its definition: target v's rows, ascending, one scan per target.
std::vector<std::vector<label>> invertedByDefinition(const labelCompactList& list, label nTargets,
                                                     label firstRow, label lastRow)
{
    std::vector<std::vector<label>> rows(static_cast<std::size_t>(nTargets));
    for (label r = firstRow; r < lastRow; ++r)
        for (label v : list[r]) rows[v].push_back(r);
    return rows;
}

void expectSameRows(const labelCompactList& got, const std::vector<std::vector<label>>& expected)
{
    ASSERT_EQ(got.size(), static_cast<label>(expected.size()));
    for (label v = 0; v < got.size(); ++v)
    {
        const auto row = got[v];
        ASSERT_EQ(std::vector<label>(row.begin(), row.end()), expected[v]) << "target " << v;
    }
}

} // namespace

// pointFaces of a hand-made mesh, whole and for the boundary rows only.
TEST(InvertCompactList, pointFacesOfATinyMesh)
{
    const PolyMesh m = test::cubeOfSixTets();
    expectSameRows(invertCompactList(m.faces, m.nPoints()),
                   invertedByDefinition(m.faces, m.nPoints(), 0, m.nFaces()));
    expectSameRows(invertCompactList(m.faces, m.nPoints(), m.nInternalFaces(), m.nFaces()),
                   invertedByDefinition(m.faces, m.nPoints(), m.nInternalFaces(), m.nFaces()));
}

// A list big enough for the threads (rows cut into a chunk per thread): the same rows, in the
// same order, on one thread and on several; also for a range of rows that starts mid-list.
TEST(InvertCompactList, sameOnAnyThreadCount)
{
    const PolyMesh m = test::hexBlock(24); // 24^3 hexes: 6 values a face, beyond the grain
    ASSERT_GE(static_cast<std::int64_t>(m.faces.values.size()), pd::parallelGrain);
    const auto expected = invertedByDefinition(m.faces, m.nPoints(), 0, m.nFaces());
    const label half = m.nFaces() / 2;
    const auto expectedTail = invertedByDefinition(m.faces, m.nPoints(), half, m.nFaces());
    const int threads = omp_get_max_threads();
    for (int n : {1, 2, 3})
    {
        omp_set_num_threads(n);
        expectSameRows(invertCompactList(m.faces, m.nPoints()), expected);
        expectSameRows(invertCompactList(m.faces, m.nPoints(), half, m.nFaces()), expectedTail);
    }
    omp_set_num_threads(threads);
}

// The rows for a few targets only: those of the whole inversion, renumbered, on any thread count.
TEST(InvertCompactList, forAFewTargetsSameOnAnyThreadCount)
{
    const PolyMesh m = test::hexBlock(24);
    const auto all = invertedByDefinition(m.faces, m.nPoints(), 0, m.nFaces());
    std::vector<label> rowOfPoint(static_cast<std::size_t>(m.nPoints()), NO_INDEX);
    std::vector<std::vector<label>> expected;
    for (label p = 0; p < m.nPoints(); p += 37)
    {
        rowOfPoint[p] = static_cast<label>(expected.size());
        expected.push_back(all[p]);
    }
    const int threads = omp_get_max_threads();
    for (int n : {1, 2, 3})
    {
        omp_set_num_threads(n);
        expectSameRows(
            invertCompactListFor(m.faces, rowOfPoint, static_cast<label>(expected.size())),
            expected);
    }
    omp_set_num_threads(threads);
}
