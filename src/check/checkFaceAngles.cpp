#include "check/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd::check
{

FaceAnglesReport checkFaceAngles(const PolyMesh& mesh, double maxDegrees)
{
    // primitiveMeshTools::faceConcavity: the sine of the largest turn against the face normal.
    const double maxSin = std::sin(maxDegrees * std::numbers::pi / 180.0);
    const auto& S = mesh.faceAreas();
    const auto& p = mesh.points;
    FaceAnglesReport r;
    double maxEdgeSinAll = 0;
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const auto face = mesh.faces[f];
        const std::size_t n = face.size();
        const Vec3 normal = S[f] / (mag(S[f]) + ROOTVSMALL);
        Vec3 ePrev = p[face[0]] - p[face[n - 1]];
        double magEPrev = mag(ePrev);
        ePrev /= magEPrev + ROOTVSMALL;
        double maxEdgeSin = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
            Vec3 e10 = p[face[(i + 1) % n]] - p[face[i]];
            const double magE10 = mag(e10);
            e10 /= magE10 + ROOTVSMALL;
            if (magEPrev > SMALL && magE10 > SMALL)
            {
                Vec3 edgeNormal = cross(ePrev, e10);
                const double magEdgeNormal = mag(edgeNormal);
                if (magEdgeNormal >= maxSin)
                {
                    edgeNormal /= magEdgeNormal;
                    if (dot(edgeNormal, normal) < SMALL)
                        maxEdgeSin = std::max(maxEdgeSin, magEdgeNormal);
                }
            }
            ePrev = e10;
            magEPrev = magE10;
        }
        if (maxEdgeSin > SMALL) r.faces.push_back(f);
        maxEdgeSinAll = std::max(maxEdgeSinAll, maxEdgeSin);
    }
    r.maxConcaveDegrees = std::asin(std::min(1.0, maxEdgeSinAll)) * 180.0 / std::numbers::pi;
    r.failed = !r.faces.empty();
    return r;
}

} // namespace pd::check
