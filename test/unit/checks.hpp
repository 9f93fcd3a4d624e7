#pragma once
// Invariants shared by the unit tests.
#include "mesh/PolyMesh.hpp"

#include <gtest/gtest.h>

namespace pd::test
{

// OpenFOAM's ordering rules: owner < neighbour, upper-triangular, patches contiguous.
inline void expectOpenFoamOrder(const PolyMesh& m)
{
    for (label f = 0; f < m.nInternalFaces(); ++f)
    {
        EXPECT_LT(m.owner[f], m.neighbour[f]) << "face " << f;
        if (f > 0)
        {
            EXPECT_TRUE(m.owner[f - 1] < m.owner[f] ||
                        (m.owner[f - 1] == m.owner[f] && m.neighbour[f - 1] <= m.neighbour[f]))
                << "face " << f;
        }
    }
    label start = m.nInternalFaces();
    for (const Patch& p : m.patches)
    {
        EXPECT_EQ(p.start, start) << p.name;
        start += p.size;
    }
    EXPECT_EQ(start, m.nFaces());
}

// Every cell closed (sum of outward area vectors ~ 0) and every face pointing from owner to
// neighbour (positive pyramid volumes on both sides).
inline void expectClosedAndOriented(const PolyMesh& m, double tolerance = 1e-12)
{
    const auto& S = m.faceAreas();
    const auto& xf = m.faceCentres();
    const auto& C = m.cellCentres();
    std::vector<Vec3> sum(m.nCells());
    std::vector<double> area(m.nCells(), 0.0);
    for (label f = 0; f < m.nFaces(); ++f)
    {
        sum[m.owner[f]] += S[f];
        area[m.owner[f]] += mag(S[f]);
        EXPECT_GT(dot(S[f], xf[f] - C[m.owner[f]]), 0) << "face " << f << " points into its owner";
        if (f < m.nInternalFaces())
        {
            sum[m.neighbour[f]] -= S[f];
            area[m.neighbour[f]] += mag(S[f]);
            EXPECT_GT(dot(S[f], C[m.neighbour[f]] - xf[f]), 0)
                << "face " << f << " points away from its neighbour";
        }
    }
    for (label c = 0; c < m.nCells(); ++c)
        EXPECT_LT(mag(sum[c]), tolerance * area[c]) << "cell " << c << " is open";
}

} // namespace pd::test
