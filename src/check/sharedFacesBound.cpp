// sharedFacesBound: the faces two cells share, and the least non-orthogonality the worst of
// them can have whatever the cells' centres.
#include "check/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd::check
{

namespace
{

// The angular radius of the cone about `axis` (unit) that holds every unit vector of `normals`.
double coneRadius(const Vec3& axis, const std::vector<Vec3>& normals)
{
    double lowestCosine = 1;
    for (const Vec3& n : normals) lowestCosine = std::min(lowestCosine, dot(axis, n));
    return std::acos(std::clamp(lowestCosine, -1.0, 1.0));
}

// The smallest cone round unit vectors (a handful): its axis lies on one of them, midway
// between two, or equally far from three, as for the smallest circle round points in a plane.
double smallestConeRadius(const std::vector<Vec3>& normals)
{
    double best = std::numbers::pi;
    const std::size_t n = normals.size();
    auto tryAxis = [&](Vec3 axis)
    {
        if (!(mag(axis) > 1e-12)) return;
        best = std::min(best, coneRadius(axis / mag(axis), normals));
    };
    for (std::size_t i = 0; i < n; ++i)
    {
        tryAxis(normals[i]);
        for (std::size_t j = i + 1; j < n; ++j)
        {
            tryAxis(normals[i] + normals[j]);
            for (std::size_t k = j + 1; k < n; ++k)
            {
                // Equally far from three: normal to the plane through their tips, on their side.
                Vec3 axis = cross(normals[j] - normals[i], normals[k] - normals[i]);
                if (dot(axis, normals[i]) < 0) axis = -axis;
                tryAxis(axis);
            }
        }
    }
    return best;
}

} // namespace

SharedFacesBound sharedFacesBound(const PolyMesh& mesh, label f)
{
    SharedFacesBound out;
    if (f < 0 || f >= mesh.nInternalFaces()) return out;
    const label own = mesh.owner[f], nei = mesh.neighbour[f];
    const auto& S = mesh.faceAreas();
    std::vector<Vec3> normals; // from own into nei
    for (label g : mesh.cellFaces()[own])
    {
        if (g >= mesh.nInternalFaces()) continue;
        const bool same = mesh.owner[g] == own && mesh.neighbour[g] == nei;
        const bool reversed = mesh.owner[g] == nei && mesh.neighbour[g] == own;
        if (!same && !reversed) continue;
        out.faces.push_back(g);
        const double area = mag(S[g]);
        if (area > 0) normals.push_back((same ? 1.0 : -1.0) / area * S[g]);
    }
    std::sort(out.faces.begin(), out.faces.end());
    out.faces.erase(std::unique(out.faces.begin(), out.faces.end()), out.faces.end());
    if (normals.size() > 1) out.degrees = smallestConeRadius(normals) * 180 / std::numbers::pi;
    return out;
}

} // namespace pd::check
