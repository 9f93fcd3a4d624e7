#include "check/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd::check
{

NonOrthogonalityReport checkNonOrthogonality(const PolyMesh& mesh, double severeDegrees)
{
    // polyMesh::checkFaceOrthogonality: boundary faces count as orthogonal (1) and statistics
    // are over internal faces only (no coupled patches here).
    const auto& S = mesh.faceAreas();
    const auto& C = mesh.cellCentres();
    const double severeCos = std::cos(severeDegrees * std::numbers::pi / 180.0);
    NonOrthogonalityReport r;
    r.cosine.assign(mesh.nFaces(), 1.0);
    double minCos = GREAT, sumCos = 0;
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const Vec3 d = C[mesh.neighbour[f]] - C[mesh.owner[f]];
        const double cosine = nonOrthogonalityCosine(d, S[f]);
        r.cosine[f] = cosine;
        if (cosine < severeCos)
        {
            if (cosine > SMALL)
                r.severeFaces.push_back(f);
            else
                r.errorFaces.push_back(f);
        }
        minCos = std::min(minCos, cosine);
        sumCos += cosine;
    }
    r.nInternalFaces = mesh.nInternalFaces();
    auto degrees = [](double c)
    { return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi; };
    if (r.nInternalFaces > 0)
    {
        r.maxDegrees = degrees(minCos);
        r.averageDegrees = degrees(sumCos / r.nInternalFaces);
    }
    r.failed = !r.errorFaces.empty();
    return r;
}

} // namespace pd::check
