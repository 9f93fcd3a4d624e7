#include "check/checks.hpp"

#include <algorithm>

namespace pd::check
{

OrthogonalQualityReport checkOrthogonalQuality(const PolyMesh& mesh, double threshold)
{
    // Fluent's definition: per cell, min over its faces of cos(A_f, f_i) and (internal faces)
    // cos(A_f, c_i), A_f the outward area vector, f_i cell centre -> face centre, c_i cell centre
    // -> neighbour cell centre. 1 is best, 0 worst.
    const auto& S = mesh.faceAreas();
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    const label nCells = mesh.nCells();
    OrthogonalQualityReport r;
    r.quality.assign(nCells, 1.0);
    auto cosine = [](const Vec3& a, const Vec3& b)
    { return dot(a, b) / (mag(a) * mag(b) + ROOTVSMALL); };
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const label own = mesh.owner[f];
        double& qo = r.quality[own];
        qo = std::min(qo, cosine(S[f], xf[f] - C[own]));
        if (f < mesh.nInternalFaces())
        {
            const label nei = mesh.neighbour[f];
            const double cc = cosine(S[f], C[nei] - C[own]);
            qo = std::min(qo, cc);
            double& qn = r.quality[nei];
            qn = std::min({qn, cc, cosine(-S[f], xf[f] - C[nei])});
        }
    }
    double sum = 0;
    r.minQuality = nCells ? 1e300 : 1;
    for (label c = 0; c < nCells; ++c)
    {
        r.minQuality = std::min(r.minQuality, r.quality[c]);
        sum += r.quality[c];
        if (r.quality[c] < threshold) r.cells.push_back(c);
    }
    if (nCells) r.averageQuality = sum / nCells;
    r.failed = !r.cells.empty();
    return r;
}

} // namespace pd::check
