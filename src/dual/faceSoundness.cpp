// faceSoundness: a face's tets from its centre and its flatness, what the quality stage keeps.
#include "dual/DualQuality.hpp"

namespace pd
{

FaceSoundness faceSoundness(std::span<const label> face, const std::vector<Vec3>& points,
                            const Vec3& centre, const Vec3& area, const Vec3& towardOwner,
                            const Vec3* towardNeighbour, double flatnessEnough)
{
    FaceSoundness out;
    const std::size_t n = face.size();
    // The cross products are twice the triangles' areas; `area` is the area itself.
    Vec3 triangle[16];
    double sumOfSquares = 0;
    const bool bounded = n <= 16 && flatnessEnough <= 1;
    for (std::size_t i = 0; i < n; ++i)
    {
        const Vec3& a = points[face[i]];
        const Vec3& b = points[face[(i + 1) % n]];
        const Vec3 t = cross(a - centre, b - centre);
        if (!(dot(t, towardOwner) > 0)) out.tetsPositive = false;
        if (towardNeighbour && !(dot(t, *towardNeighbour) > 0)) out.tetsPositive = false;
        if (bounded)
        {
            triangle[i] = t;
            sumOfSquares += magSqr(t);
        }
    }
    // The sum of n roots is at most the root of n times the sum of their squares: where that
    // bounds the flatness above flatnessEnough (with 1 % to spare for round-off), no root.
    if (bounded && static_cast<double>(n) * sumOfSquares * flatnessEnough * flatnessEnough <=
                       0.99 * 4 * magSqr(area))
    {
        out.flatness = 1;
        return out;
    }
    double sumOfAreas = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (bounded)
            sumOfAreas += mag(triangle[i]);
        else
            sumOfAreas += mag(cross(points[face[i]] - centre, points[face[(i + 1) % n]] - centre));
    }
    out.flatness = sumOfAreas > 0 ? 2 * mag(area) / sumOfAreas : 0;
    return out;
}

} // namespace pd
