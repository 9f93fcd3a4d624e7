#include "check/checks.hpp"

namespace pd::check
{

FacePyramidsReport checkFacePyramids(const PolyMesh& mesh, double minPyramidVolume)
{
    const auto& S = mesh.faceAreas();
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    FacePyramidsReport r;
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        bool bad = false;
        if (dot(S[f], xf[f] - C[mesh.owner[f]]) / 3.0 < minPyramidVolume)
        {
            ++r.nErrors;
            bad = true;
        }
        if (f < mesh.nInternalFaces() &&
            dot(S[f], C[mesh.neighbour[f]] - xf[f]) / 3.0 < minPyramidVolume)
        {
            ++r.nErrors;
            bad = true;
        }
        if (bad) r.faces.push_back(f);
    }
    r.failed = r.nErrors > 0;
    return r;
}

} // namespace pd::check
