// faceSoundness: a face's tets from its centre and its flatness, what the quality stage keeps.
#include "dual/DualQuality.hpp"

namespace pd
{

FaceSoundness faceSoundness(std::span<const label> face, const std::vector<Vec3>& points,
                            const Vec3& centre, const Vec3& area, const Vec3& towardOwner,
                            const Vec3* towardNeighbour)
{
    FaceSoundness out;
    double sumOfAreas = 0;
    for (std::size_t i = 0; i < face.size(); ++i)
    {
        const Vec3& a = points[face[i]];
        const Vec3& b = points[face[(i + 1) % face.size()]];
        const Vec3 triangle = cross(a - centre, b - centre);
        sumOfAreas += mag(triangle);
        if (!(dot(triangle, towardOwner) > 0)) out.tetsPositive = false;
        if (towardNeighbour && !(dot(triangle, *towardNeighbour) > 0)) out.tetsPositive = false;
    }
    // The cross products are twice the triangles' areas; `area` is the area itself.
    out.flatness = sumOfAreas > 0 ? 2 * mag(area) / sumOfAreas : 0;
    return out;
}

} // namespace pd
