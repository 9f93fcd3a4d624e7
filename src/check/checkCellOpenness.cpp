#include "check/checks.hpp"

#include <algorithm>
#include <cmath>

namespace pd::check
{

CellOpennessReport checkCellOpenness(const PolyMesh& mesh)
{
    // primitiveMeshTools::cellClosedness for a 3D mesh (all directions non-empty).
    const label nCells = mesh.nCells();
    const auto& S = mesh.faceAreas();
    const auto& V = mesh.cellVolumes();
    std::vector<Vec3> sumClosed(nCells), sumMagClosed(nCells);
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        sumClosed[mesh.owner[f]] += S[f];
        sumMagClosed[mesh.owner[f]] += cmptMag(S[f]);
    }
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        sumClosed[mesh.neighbour[f]] -= S[f];
        sumMagClosed[mesh.neighbour[f]] += cmptMag(S[f]);
    }
    CellOpennessReport r;
    r.openness.resize(nCells);
    r.aspectRatio.resize(nCells);
    r.maxOpenness = nCells ? -1e300 : 0;
    r.maxAspectRatio = nCells ? -1e300 : 0;
    for (label c = 0; c < nCells; ++c)
    {
        double openness = 0;
        for (int k = 0; k < 3; ++k)
            openness =
                std::max(openness, std::abs(sumClosed[c][k]) / (sumMagClosed[c][k] + ROOTVSMALL));
        const Vec3& A = sumMagClosed[c];
        const double minA = std::min({A.x, A.y, A.z}), maxA = std::max({A.x, A.y, A.z});
        const double v = std::max(ROOTVSMALL, V[c]);
        const double aspect = std::max(maxA / (minA + ROOTVSMALL),
                                       (1.0 / 6.0) * (A.x + A.y + A.z) / std::pow(v, 2.0 / 3.0));
        r.openness[c] = openness;
        r.aspectRatio[c] = aspect;
        r.maxOpenness = std::max(r.maxOpenness, openness);
        r.maxAspectRatio = std::max(r.maxAspectRatio, aspect);
        if (openness > 1e-6) r.openCells.push_back(c);
        if (aspect > 1000) r.highAspectRatioCells.push_back(c);
    }
    r.failed = !r.openCells.empty() || !r.highAspectRatioCells.empty();
    return r;
}

} // namespace pd::check
