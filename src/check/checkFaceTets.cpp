#include "check/checks.hpp"

#include <algorithm>

namespace pd::check
{

namespace
{

// polyMeshTetDecomposition::minQuality: the fan of `face` from vertex `base` closed by the
// cell centre `cc`, vertices reversed on the neighbour side.
double minFanQuality(std::span<const label> face, const std::vector<Vec3>& p, const Vec3& cc,
                     bool isOwner, std::size_t base)
{
    const std::size_t n = face.size();
    double q = 1e300;
    for (std::size_t k = 1; k + 1 < n; ++k)
    {
        const std::size_t i = (k + base) % n, j = (i + 1) % n;
        const Vec3& a = p[isOwner ? face[i] : face[j]];
        const Vec3& b = p[isOwner ? face[j] : face[i]];
        q = std::min(q, tetQuality(cc, p[face[base]], a, b));
    }
    return q;
}

} // namespace

FaceTetsReport checkFaceTets(const PolyMesh& mesh, double tol)
{
    // checkFaceTets counts a face once for a bad owner fan about x_f, once for a bad neighbour
    // fan, and once when no vertex gives a good decomposition of both sides (findSharedBasePoint)
    // or, on the boundary, of the owner side (findBasePoint).
    const auto& p = mesh.points;
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    FaceTetsReport r;
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const auto face = mesh.faces[f];
        const std::size_t n = face.size();
        const Vec3& co = C[mesh.owner[f]];
        bool bad = false;
        for (std::size_t i = 0; i < n; ++i)
            if (tetQuality(p[face[i]], p[face[(i + 1) % n]], xf[f], co) > -tol)
            {
                ++r.nErrors;
                bad = true;
                break;
            }
        const bool internal = f < mesh.nInternalFaces();
        if (internal)
        {
            const Vec3& cn = C[mesh.neighbour[f]];
            for (std::size_t i = 0; i < n; ++i)
                if (tetQuality(p[face[i]], p[face[(i + 1) % n]], xf[f], cn) < tol)
                {
                    ++r.nErrors;
                    bad = true;
                    break;
                }
        }
        bool baseFound = false;
        for (std::size_t base = 0; base < n && !baseFound; ++base)
        {
            double q = minFanQuality(face, p, co, true, base);
            if (internal)
                q = std::min(q, minFanQuality(face, p, C[mesh.neighbour[f]], false, base));
            baseFound = q > tol;
        }
        if (!baseFound)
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
