// worstNonOrthogonalFace: the internal face of highest non-orthogonality, where the quality
// stage stopped short of its target.
#include "check/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd::check
{

WorstFace worstNonOrthogonalFace(const PolyMesh& mesh)
{
    const auto& S = mesh.faceAreas();
    const auto& C = mesh.cellCentres();
    WorstFace worst;
    double lowestCosine = 2;
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const double cosine = nonOrthogonalityCosine(C[mesh.neighbour[f]] - C[mesh.owner[f]], S[f]);
        if (cosine < lowestCosine) lowestCosine = cosine, worst.face = f;
    }
    if (worst.face != NO_INDEX)
        worst.degrees = std::acos(std::clamp(lowestCosine, -1.0, 1.0)) * 180 / std::numbers::pi;
    return worst;
}

} // namespace pd::check
